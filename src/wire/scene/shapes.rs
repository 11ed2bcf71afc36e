//! The glyphs of a scene, as geometry in the frame they are given in: markers, arrows,
//! friction cones, boxes and triads.

use super::glb::Geometry;
use crate::force::Vec3;

fn f32s(v: &Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Flat-shaded triangles `tris` (three corners each): every triangle gets its own
/// vertices and its face normal.
pub(super) fn flat(tris: &[[Vec3; 3]]) -> Geometry {
    let mut g = Geometry::default();
    for t in tris {
        let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
        let n = if n.norm() > 0.0 {
            n.normalize()
        } else {
            Vec3::z()
        };
        for p in t {
            g.indices.push(g.positions.len() as u32);
            g.positions.push(f32s(p));
            g.normals.push(f32s(&n));
        }
    }
    g
}

/// An indexed surface: `faces` of `vertices`, smooth-shaded with `normal(vertex)`.
/// Only the vertices the faces use are written, in their original order, so a whole
/// mesh keeps its own numbering.
pub fn surface(vertices: &[Vec3], faces: &[[u32; 3]], normal: impl Fn(u32) -> Vec3) -> Geometry {
    let mut used = vec![false; vertices.len()];
    for &i in faces.iter().flatten() {
        if let Some(u) = used.get_mut(i as usize) {
            *u = true;
        }
    }
    let mut renumber = vec![u32::MAX; vertices.len()];
    let mut g = Geometry::default();
    for (i, v) in vertices.iter().enumerate() {
        if used[i] {
            renumber[i] = g.positions.len() as u32;
            g.positions.push(f32s(v));
            g.normals.push(f32s(&normal(i as u32)));
        }
    }
    g.indices = faces
        .iter()
        .flatten()
        .filter_map(|&i| renumber.get(i as usize).copied())
        .collect();
    g
}

/// A point marker: an octahedron of circumradius `radius` around `centre`.
pub fn marker(centre: &Vec3, radius: f64) -> Geometry {
    let axes = [Vec3::x(), Vec3::y(), Vec3::z()];
    let mut tris = Vec::with_capacity(8);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let a = centre + axes[0] * (sx * radius);
                let b = centre + axes[1] * (sy * radius);
                let c = centre + axes[2] * (sz * radius);
                // Counter-clockwise seen from outside.
                if sx * sy * sz > 0.0 {
                    tris.push([a, b, c]);
                } else {
                    tris.push([a, c, b]);
                }
            }
        }
    }
    flat(&tris)
}

/// Line segments between the pairs `segments`.
pub fn lines(segments: &[(Vec3, Vec3)]) -> Geometry {
    let mut g = Geometry::default();
    for (a, b) in segments {
        g.indices.push(g.positions.len() as u32);
        g.positions.push(f32s(a));
        g.indices.push(g.positions.len() as u32);
        g.positions.push(f32s(b));
    }
    g
}

/// Two unit vectors perpendicular to unit `axis` and to each other.
fn basis(axis: &Vec3) -> (Vec3, Vec3) {
    let helper = if axis.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = axis.cross(&helper).normalize();
    (u, axis.cross(&u))
}

/// An arrow from `from` along `vector` (line segments: the shaft and a four-barbed
/// head a fifth of its length); nothing for a zero vector.
pub fn arrow(from: &Vec3, vector: &Vec3) -> Geometry {
    let length = vector.norm();
    if !(length > 0.0) {
        return Geometry::default();
    }
    let dir = vector / length;
    let tip = from + vector;
    let (u, v) = basis(&dir);
    let back = tip - dir * (0.2 * length);
    let barb = 0.08 * length;
    let mut segments = vec![(*from, tip)];
    for side in [u, -u, v, -v] {
        segments.push((tip, back + side * barb));
    }
    lines(&segments)
}

/// Segments around a cone's rim and along its side.
const CONE_SEGMENTS: usize = 16;

/// A friction cone at `apex` opening along unit `axis` (the outward normal: the
/// side a finger pushes from) with half-angle `atan(mu)` and height `height`: its
/// side as triangles.
pub fn cone(apex: &Vec3, axis: &Vec3, mu: f64, height: f64) -> Geometry {
    let (u, v) = basis(axis);
    let radius = height * mu;
    let rim: Vec<Vec3> = (0..CONE_SEGMENTS)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / CONE_SEGMENTS as f64;
            apex + axis * height + (u * t.cos() + v * t.sin()) * radius
        })
        .collect();
    let tris: Vec<[Vec3; 3]> = (0..CONE_SEGMENTS)
        .map(|k| [*apex, rim[k], rim[(k + 1) % CONE_SEGMENTS]])
        .collect();
    flat(&tris)
}

/// A box given by its corners (corner k has bit 0 set for its +X side, bit 1 for +Y,
/// bit 2 for +Z, as `HandBox::corners` gives them): its twelve triangles.
pub fn cuboid(corners: &[Vec3; 8]) -> Geometry {
    // Each face counter-clockwise seen from outside.
    const FACES: [[usize; 4]; 6] = [
        [0, 4, 6, 2], // -X
        [1, 3, 7, 5], // +X
        [0, 1, 5, 4], // -Y
        [2, 6, 7, 3], // +Y
        [0, 2, 3, 1], // -Z
        [4, 5, 7, 6], // +Z
    ];
    let mut tris = Vec::with_capacity(12);
    for f in FACES {
        let [a, b, c, d] = f.map(|k| corners[k]);
        tris.push([a, b, c]);
        tris.push([a, c, d]);
    }
    flat(&tris)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marker_normals_point_away_from_its_centre() {
        let c = Vec3::new(0.1, -0.2, 0.3);
        let g = marker(&c, 0.01);
        assert_eq!(g.indices.len(), 24);
        for (p, n) in g.positions.iter().zip(&g.normals) {
            let out = Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64) - c;
            let n = Vec3::new(n[0] as f64, n[1] as f64, n[2] as f64);
            assert!(out.dot(&n) > 0.0, "{out:?} · {n:?}");
        }
    }

    #[test]
    fn cuboid_faces_point_outwards() {
        let corners: [Vec3; 8] = std::array::from_fn(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            Vec3::new(s(0) * 0.1, s(1) * 0.2, s(2) * 0.3)
        });
        let g = cuboid(&corners);
        assert_eq!(g.indices.len(), 36);
        for t in g.positions.chunks(3).zip(g.normals.chunks(3)) {
            let centre: Vec3 =
                t.0.iter()
                    .map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
                    .sum::<Vec3>()
                    / 3.0;
            let n = Vec3::new(t.1[0][0] as f64, t.1[0][1] as f64, t.1[0][2] as f64);
            assert!(centre.dot(&n) > 0.0);
        }
    }

    #[test]
    fn cone_opens_along_its_axis_at_the_friction_angle() {
        let apex = Vec3::zeros();
        let g = cone(&apex, &Vec3::z(), 0.5, 0.02);
        for p in &g.positions {
            let p = Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            if p.norm() > 1e-9 {
                let radial = (p.x * p.x + p.y * p.y).sqrt();
                assert!((radial / p.z - 0.5).abs() < 1e-5 && p.z > 0.0, "{p:?}");
            }
        }
    }

    #[test]
    fn arrow_ends_at_its_tip() {
        let g = arrow(&Vec3::new(1.0, 0.0, 0.0), &Vec3::new(0.0, 2.0, 0.0));
        assert_eq!(g.positions[1], [1.0, 2.0, 0.0]);
        assert!(arrow(&Vec3::zeros(), &Vec3::zeros()).positions.is_empty());
    }
}
