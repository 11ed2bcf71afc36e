//! Per-face, per-vertex and per-corner normals, and the mesh's creases.
//!
//! An edge is smooth when exactly two faces share it and their normals differ by less
//! than the crease angle; every other edge (sharper, a hole's rim, non-manifold) is a
//! crease. A corner's normal averages the faces around its vertex that its own face
//! reaches by crossing smooth edges only (its smoothing fan), so nothing is blended
//! across a crease: a tessellated sphere gets nearly radial normals, while a box or a
//! thin sharp-edged plate keeps its exact face normals up to its edges.

use crate::force::Vec3;

/// The default crease angle (degrees): faces further apart are on two sides of a crease.
pub const DEFAULT_CREASE_ANGLE_DEG: f64 = 30.0;
/// Fans with more faces than this keep plain face normals (bounded work).
const MAX_SMOOTH_DEGREE: usize = 64;
/// No neighbour across an edge (a crease).
const NONE: u32 = u32::MAX;

/// Normals of a mesh.
pub struct Normals {
    /// Unit normal of each face (zero only for a degenerate face, which cleaning removed).
    pub face: Vec<Vec3>,
    /// Area-weighted unit normal of each vertex, creases ignored.
    pub vertex: Vec<Vec3>,
    /// Crease-aware unit normal at each corner of each face.
    pub corner: Vec<[Vec3; 3]>,
    /// Area of each face.
    pub area: Vec<f64>,
    /// Bit `k` of face `f`: its edge `k` (corners `k`, `k + 1`) is a crease.
    pub crease_edges: Vec<u8>,
    /// Whether each vertex lies on a crease edge.
    pub crease_vertex: Vec<bool>,
    /// For each face and edge `k`, the consistently oriented face across it (`u32::MAX`:
    /// none, a hole's rim or a non-manifold edge), whatever the angle.
    pub neighbour: Vec<[u32; 3]>,
    /// Angle-weighted unit normal of each vertex: the pseudo-normal that signs the
    /// distance to a closed mesh correctly at a vertex (Bærentzen & Aanæs, 2005).
    pub vertex_pseudo: Vec<Vec3>,
}

impl Normals {
    /// Computes all normals of `vertices`/`triangles` (oriented outward) for a crease
    /// angle of `crease_deg` degrees (`0`: every edge is a crease, `180`: only holes'
    /// rims and non-manifold edges are).
    pub fn new(vertices: &[Vec3], triangles: &[[u32; 3]], crease_deg: f64) -> Self {
        let crease_cos = crease_deg.to_radians().cos();
        let mut face = Vec::with_capacity(triangles.len());
        let mut area = Vec::with_capacity(triangles.len());
        let mut vertex = vec![Vec3::zeros(); vertices.len()];
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let n2 = (b - a).cross(&(c - a));
            let len = n2.norm();
            face.push(if len > 0.0 { n2 / len } else { Vec3::zeros() });
            area.push(0.5 * len);
            for &i in t {
                vertex[i as usize] += n2;
            }
        }
        for v in &mut vertex {
            *v = v.try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        }
        let mut vertex_pseudo = vec![Vec3::zeros(); vertices.len()];
        for (f, t) in triangles.iter().enumerate() {
            let p = t.map(|i| vertices[i as usize]);
            for k in 0..3 {
                let (u, w) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                let angle = u.angle(&w);
                if angle.is_finite() {
                    vertex_pseudo[t[k] as usize] += face[f] * angle;
                }
            }
        }
        for v in &mut vertex_pseudo {
            *v = v.try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        }
        let neighbour = neighbours(vertices.len(), triangles);
        let across: Vec<[u32; 3]> = (0..triangles.len())
            .map(|f| {
                // Smooth: strictly below the crease angle.
                neighbour[f].map(|g| match g {
                    NONE => NONE,
                    g if face[f].dot(&face[g as usize]) > crease_cos => g,
                    _ => NONE,
                })
            })
            .collect();
        let mut crease_edges = vec![0u8; triangles.len()];
        let mut crease_vertex = vec![false; vertices.len()];
        for (f, t) in triangles.iter().enumerate() {
            for k in 0..3 {
                if across[f][k] == NONE {
                    crease_edges[f] |= 1 << k;
                    crease_vertex[t[k] as usize] = true;
                    crease_vertex[t[(k + 1) % 3] as usize] = true;
                }
            }
        }
        // Every corner of a fan gets the fan's normal: walk each fan once.
        let mut corner = vec![[Vec3::zeros(); 3]; triangles.len()];
        let mut done = vec![[false; 3]; triangles.len()];
        let mut members = Vec::new();
        for f in 0..triangles.len() {
            for k in 0..3 {
                if done[f][k] {
                    continue;
                }
                let n = fan_normal(triangles, &across, &face, &area, f, k, &mut members);
                for &(g, j) in &members {
                    let (g, j) = (g as usize, j as usize);
                    corner[g][j] = n.unwrap_or(face[g]);
                    done[g][j] = true;
                }
            }
        }
        Normals {
            face,
            vertex,
            corner,
            area,
            crease_edges,
            crease_vertex,
            neighbour,
            vertex_pseudo,
        }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.face.capacity() * 24
            + self.vertex.capacity() * 24
            + self.corner.capacity() * 72
            + self.area.capacity() * 8
            + self.crease_edges.capacity()
            + self.crease_vertex.capacity()
            + self.neighbour.capacity() * 12
            + self.vertex_pseudo.capacity() * 24
    }
}

/// For each face and edge `k` (corners `k`, `k + 1`), the face across it when exactly
/// two consistently oriented faces share the edge, else `NONE`. Linear time: the faces
/// around each vertex (CSR), searched for the edge's other end.
fn neighbours(vertex_count: usize, triangles: &[[u32; 3]]) -> Vec<[u32; 3]> {
    let mut start = vec![0u32; vertex_count + 1];
    for t in triangles {
        for &i in t {
            start[i as usize + 1] += 1;
        }
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; 3 * triangles.len()];
    for (f, t) in triangles.iter().enumerate() {
        for &i in t {
            around[fill[i as usize] as usize] = f as u32;
            fill[i as usize] += 1;
        }
    }
    let mut across = vec![[NONE; 3]; triangles.len()];
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let ring = &around[start[a as usize] as usize..start[a as usize + 1] as usize];
            let mut sharing = ring
                .iter()
                .filter(|&&g| g as usize != f && triangles[g as usize].contains(&b));
            // Exactly one other face, running the edge the other way (b -> a).
            if let (Some(&g), None) = (sharing.next(), sharing.next()) {
                let tg = triangles[g as usize];
                if (0..3).any(|j| tg[j] == b && tg[(j + 1) % 3] == a) {
                    across[f][k] = g;
                }
            }
        }
    }
    across
}

/// The area-weighted normal of the faces that face `f` reaches around its corner `k`
/// across smooth edges only, with those faces' corners at that vertex in `members`;
/// `None` if it vanishes or the fan is too large (then `members` is `f`'s corner alone).
fn fan_normal(
    triangles: &[[u32; 3]],
    across: &[[u32; 3]],
    face: &[Vec3],
    area: &[f64],
    f: usize,
    k: usize,
    members: &mut Vec<(u32, u8)>,
) -> Option<Vec3> {
    members.clear();
    members.push((f as u32, k as u8));
    let v = triangles[f][k];
    let mut sum = face[f] * area[f];
    // Both ways round the vertex: across edge k (v, next) and edge k + 2 (prev, v).
    for first in [k, (k + 2) % 3] {
        let (mut at, mut edge) = (f, first);
        loop {
            let g = across[at][edge];
            if g == NONE || g as usize == f {
                break;
            }
            let g = g as usize;
            // The shared edge's far end, seen from `at`; g's other edge at `v` avoids it.
            let t = triangles[at];
            let far = if t[edge] == v {
                t[(edge + 1) % 3]
            } else {
                t[edge]
            };
            let tg = triangles[g];
            let Some(next) = (0..3).find(|&e| {
                let (a, b) = (tg[e], tg[(e + 1) % 3]);
                (a == v || b == v) && a != far && b != far
            }) else {
                break;
            };
            let Some(j) = tg.iter().position(|&c| c == v) else {
                break;
            };
            sum += face[g] * area[g];
            members.push((g as u32, j as u8));
            if members.len() > MAX_SMOOTH_DEGREE {
                members.truncate(1);
                return None;
            }
            (at, edge) = (g, next);
        }
        // A closed fan was walked whole the first way round.
        if across[at][edge] as usize == f {
            break;
        }
    }
    sum.try_normalize(0.0)
}
