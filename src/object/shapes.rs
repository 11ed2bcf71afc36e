//! Mesh generators: the built-ins, URDF primitives and benchmark meshes.
//! Every generator returns a closed mesh, counter-clockwise seen from outside.

use super::mesh::RawMesh;
use std::f64::consts::PI;

/// An axis-aligned box of sides `size`, centred at the origin (12 triangles).
pub fn cuboid(size: [f64; 3]) -> RawMesh {
    let h = size.map(|s| s / 2.0);
    let vertices = (0..8)
        .map(|i: usize| [0, 1, 2].map(|k| if (i >> k) & 1 == 1 { h[k] } else { -h[k] }))
        .collect();
    let triangles = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    RawMesh {
        vertices,
        triangles,
    }
}

/// A surface of revolution about z. `profile` is a list of `(r, z)` from one
/// pole (r = 0) to the other, with the solid on its left when walked; `ripple`
/// scales the radius at profile point `i` and angle `theta` (1.0 for a plain lathe).
pub fn lathe(
    profile: &[(f64, f64)],
    segments: usize,
    ripple: impl Fn(usize, f64) -> f64,
) -> RawMesh {
    let mut m = RawMesh::default();
    // ring[i][j]: vertex of profile point i at angle j (poles have one vertex).
    let mut ring: Vec<Vec<u32>> = Vec::with_capacity(profile.len());
    for (i, &(r, z)) in profile.iter().enumerate() {
        if r == 0.0 {
            m.vertices.push([0.0, 0.0, z]);
            ring.push(vec![(m.vertices.len() - 1) as u32; segments]);
            continue;
        }
        let ids = (0..segments)
            .map(|j| {
                let th = 2.0 * PI * j as f64 / segments as f64;
                let rr = r * ripple(i, th);
                m.vertices.push([rr * th.cos(), rr * th.sin(), z]);
                (m.vertices.len() - 1) as u32
            })
            .collect();
        ring.push(ids);
    }
    for i in 0..profile.len() - 1 {
        for j in 0..segments {
            let j1 = (j + 1) % segments;
            let (a, b, c, d) = (ring[i][j], ring[i][j1], ring[i + 1][j1], ring[i + 1][j]);
            if a != b {
                m.triangles.push([a, b, c]);
            }
            if c != d {
                m.triangles.push([a, c, d]);
            }
        }
    }
    m
}

/// A closed cylinder about z, centred at the origin.
pub fn cylinder(radius: f64, length: f64, segments: usize) -> RawMesh {
    let h = length / 2.0;
    lathe(
        &[(0.0, -h), (radius, -h), (radius, h), (0.0, h)],
        segments,
        |_, _| 1.0,
    )
}

/// A capsule about z: a cylinder of `length` with hemispherical ends.
pub fn capsule(radius: f64, length: f64, segments: usize) -> RawMesh {
    let h = length / 2.0;
    let q = segments / 4;
    let mut p: Vec<(f64, f64)> = (0..=q)
        .map(|k| {
            let a = PI / 2.0 * k as f64 / q as f64;
            (radius * a.sin(), -h - radius * a.cos())
        })
        .collect();
    p.extend((0..=q).rev().map(|k| {
        let a = PI / 2.0 * k as f64 / q as f64;
        (radius * a.sin(), h + radius * a.cos())
    }));
    lathe(&p, segments, |_, _| 1.0)
}

/// A UV sphere: `2 * segments * (rings - 1)` triangles (rings of latitude bands).
pub fn uv_sphere(radius: f64, rings: usize, segments: usize) -> RawMesh {
    let p: Vec<(f64, f64)> = (0..=rings)
        .map(|k| {
            let phi = PI * k as f64 / rings as f64;
            if k == 0 || k == rings {
                (0.0, -radius * phi.cos())
            } else {
                (radius * phi.sin(), -radius * phi.cos())
            }
        })
        .collect();
    lathe(&p, segments, |_, _| 1.0)
}

/// A sphere from the octahedron, each face split into `n²` triangles (`8 n²` in all).
/// Its vertices include the six axis points (±r, 0, 0), ...
pub fn octasphere(radius: f64, n: usize) -> RawMesh {
    let mut m = RawMesh::default();
    for sx in [1.0, -1.0] {
        for sy in [1.0, -1.0] {
            for sz in [1.0, -1.0] {
                let (a, b, c) = ([sx, 0.0, 0.0], [0.0, sy, 0.0], [0.0, 0.0, sz]);
                // Counter-clockwise from outside iff sx*sy*sz > 0.
                let (b, c) = if sx * sy * sz > 0.0 { (b, c) } else { (c, b) };
                grid_face(&mut m, a, b, c, n, radius);
            }
        }
    }
    m
}

/// Triangulates face (a, b, c) in an n-grid, pushing points projected onto the sphere.
fn grid_face(m: &mut RawMesh, a: [f64; 3], b: [f64; 3], c: [f64; 3], n: usize, radius: f64) {
    let base = m.vertices.len() as u32;
    let id = |i: usize, j: usize| base + (i * (i + 1) / 2 + j) as u32; // row i has i + 1 points
    for i in 0..=n {
        for j in 0..=i {
            // Integer weights keep shared-edge points bit-identical across faces.
            let (wa, wb, wc) = ((n - i) as f64, (i - j) as f64, j as f64);
            let p = [0, 1, 2].map(|k| a[k] * wa + b[k] * wb + c[k] * wc);
            let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            m.vertices.push(p.map(|x| radius * x / l));
        }
    }
    for i in 0..n {
        for j in 0..=i {
            m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            if j < i {
                m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
}

/// A unit-radius icosphere subdivided `subdivisions` times (`20 * 4^s` triangles),
/// as plain arrays for benchmarks and tests.
pub fn icosphere(subdivisions: u32) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<[f64; 3]> = vec![
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let unit = |p: [f64; 3]| {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        p.map(|x| x / l)
    };
    v = v.into_iter().map(unit).collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<[f64; 3]>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (v[a as usize], v[b as usize]);
                v.push(unit([0, 1, 2].map(|k| p[k] + q[k])));
                (v.len() - 1) as u32
            })
        };
        let mut next = Vec::with_capacity(f.len() * 4);
        for [a, b, c] in f {
            let ab = midpoint(a, b, &mut v);
            let bc = midpoint(b, c, &mut v);
            let ca = midpoint(c, a, &mut v);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    (v, f)
}

/// A regular hexagonal prism of corner radius `r` and thickness `t` (z from
/// -t/2 to t/2) with a round hole of radius `hole`. Corners at 30° + k·60°, so
/// (±r√3/2, -r/2) and (0, r) are corners, exactly as in Kumar & Waldron's Example (a).
pub fn hex_nut(r: f64, t: f64, hole: f64, per_side: usize) -> RawMesh {
    let s3 = 3f64.sqrt() / 2.0;
    let corners = [
        [s3 * r, 0.5 * r],
        [0.0, r],
        [-s3 * r, 0.5 * r],
        [-s3 * r, -0.5 * r],
        [0.0, -r],
        [s3 * r, -0.5 * r],
    ];
    let mut outer = Vec::new();
    for k in 0..6 {
        let (p, q) = (corners[k], corners[(k + 1) % 6]);
        for j in 0..per_side {
            let w = j as f64 / per_side as f64;
            outer.push(if j == 0 {
                p
            } else {
                [p[0] + (q[0] - p[0]) * w, p[1] + (q[1] - p[1]) * w]
            });
        }
    }
    let n = outer.len();
    let inner: Vec<[f64; 2]> = outer
        .iter()
        .map(|p| {
            let a = p[1].atan2(p[0]);
            [hole * a.cos(), hole * a.sin()]
        })
        .collect();
    let mut m = RawMesh::default();
    // Vertex blocks: outer bottom, outer top, inner bottom, inner top.
    for ring in [&outer, &inner] {
        for z in [-t / 2.0, t / 2.0] {
            m.vertices.extend(ring.iter().map(|p| [p[0], p[1], z]));
        }
    }
    let (ob, ot, ib, it) = (0, n, 2 * n, 3 * n);
    for j in 0..n {
        let j1 = (j + 1) % n;
        let v = |block: usize, k: usize| (block + k) as u32;
        m.triangles.extend([
            [v(ot, j), v(ot, j1), v(it, j1)],
            [v(ot, j), v(it, j1), v(it, j)],
            [v(ob, j), v(ib, j1), v(ob, j1)],
            [v(ob, j), v(ib, j), v(ib, j1)],
            [v(ob, j), v(ob, j1), v(ot, j1)],
            [v(ob, j), v(ot, j1), v(ot, j)],
            [v(ib, j), v(it, j1), v(ib, j1)],
            [v(ib, j), v(it, j), v(it, j1)],
        ]);
    }
    m
}

/// A closed tube of radius `rt` swept along a semicircle of radius `ra` about
/// `centre` in the x-z plane, bulging towards +x, with flat end caps.
pub fn handle(centre: [f64; 3], ra: f64, rt: f64, along: usize, around: usize) -> RawMesh {
    let mut m = RawMesh::default();
    for i in 0..=along {
        let u = -PI / 2.0 + PI * i as f64 / along as f64;
        let (c, d) = (
            [centre[0] + ra * u.cos(), centre[2] + ra * u.sin()],
            [u.cos(), u.sin()],
        );
        for j in 0..around {
            let v = 2.0 * PI * j as f64 / around as f64;
            // Circle in the plane spanned by the radial direction d (x-z) and y.
            m.vertices.push([
                c[0] + rt * v.cos() * d[0],
                centre[1] + rt * v.sin(),
                c[1] + rt * v.cos() * d[1],
            ]);
        }
    }
    let id = |i: usize, j: usize| (i * around + j % around) as u32;
    for i in 0..along {
        for j in 0..around {
            m.triangles.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.triangles.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    for (i, inward) in [(0, false), (along, true)] {
        let c = m.vertices.len() as u32;
        let ring: Vec<[f64; 3]> = (0..around).map(|j| m.vertices[id(i, j) as usize]).collect();
        let mid = [0, 1, 2].map(|k| ring.iter().map(|p| p[k]).sum::<f64>() / around as f64);
        m.vertices.push(mid);
        for j in 0..around {
            let (a, b) = (id(i, j), id(i, j + 1));
            m.triangles.push(if inward { [c, a, b] } else { [c, b, a] });
        }
    }
    m
}
