//! The contact surface of overlapping closed pieces is their union's boundary:
//! a face lying inside another closed piece (a buried face of a convex
//! decomposition) is dropped, and a face crossing a piece's boundary is split
//! so that the part outside is kept. The inside test is parry's pseudo-normal
//! point projection on each closed, outward-oriented piece.

use super::error::LoadError;
use super::mesh::{RawMesh, dot, sub};
use parry3d_f64::math::Vector as DVec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};
use std::collections::HashMap;

/// A face is split until its longest edge is below this (m), so what is kept
/// of a crossing face ends this close to the other piece's surface.
const SPLIT_EDGE: f64 = 0.5e-3;
/// At most this many halvings of one crossing face (4^5 = 1024 pieces).
const MAX_SPLIT_DEPTH: u32 = 5;
/// A point this far (m) or less from a piece's surface is on it, not inside.
const ON_SURFACE: f64 = 1e-7;
/// Points are tested this far (m) out along their face's normal, so a face pressed
/// against another piece (the shared wall of two decomposition pieces that touch)
/// counts as inside it, while a face lying flush with another's outer side does not.
const LOOK_OUT: f64 = 2e-5;

/// What [`boundary`] found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UnionStats {
    /// Edge-connected pieces.
    pub components: usize,
    /// Pieces that are closed (every edge shared by exactly two of their faces)
    /// and enclose a positive volume.
    pub closed_components: usize,
    /// Input faces dropped (wholly or partly) because they lie inside another closed piece.
    pub interior_faces_dropped: usize,
}

/// Edge-connected pieces of a cleaned, oriented mesh (see `RawMesh::orient_labelled`):
/// the piece of each face, and which pieces are closed solids (closed and outward,
/// so not a cavity).
pub struct Pieces {
    /// Piece index of each face.
    pub of_face: Vec<u32>,
    /// Per piece: closed and outward (a solid).
    pub solid: Vec<bool>,
    /// Per piece: closed (a solid or a cavity).
    pub closed: Vec<bool>,
}

impl Pieces {
    /// Number of pieces.
    pub fn count(&self) -> usize {
        self.solid.len()
    }
}

/// One closed piece as a point-query shape.
struct Solid {
    piece: u32,
    lo: [f64; 3],
    hi: [f64; 3],
    shape: TriMesh,
}

impl Solid {
    /// Strictly inside (beyond [`ON_SURFACE`]).
    fn contains(&self, p: [f64; 3]) -> bool {
        if (0..3).any(|k| p[k] < self.lo[k] || p[k] > self.hi[k]) {
            return false;
        }
        let q = DVec3::new(p[0], p[1], p[2]);
        let proj = self.shape.project_local_point(q, false);
        proj.is_inside && (proj.point - q).length() > ON_SURFACE
    }
}

/// What [`boundary`] would do to `raw` (any mesh in metres), without keeping the result.
pub fn analyse(raw: RawMesh) -> Result<UnionStats, LoadError> {
    let (mut mesh, mut stats) = raw.clean_geometry()?;
    let pieces = mesh.orient_labelled(&mut stats);
    Ok(boundary(mesh, &pieces).1)
}

/// The union's boundary of `mesh` (cleaned and oriented, metres, with its `pieces`):
/// faces of solids and open pieces that lie inside another solid are dropped, crossing
/// faces split; cavities keep their faces. Unchanged when fewer than two pieces are solids.
pub fn boundary(mesh: RawMesh, pieces: &Pieces) -> (RawMesh, UnionStats) {
    let mut stats = UnionStats {
        components: pieces.count(),
        closed_components: pieces.solid.iter().filter(|s| **s).count(),
        interior_faces_dropped: 0,
    };
    if stats.closed_components < 2 {
        return (mesh, stats);
    }
    let solids = solids(&mesh, pieces);
    let inside_other =
        |p: [f64; 3], own: u32| solids.iter().any(|s| s.piece != own && s.contains(p));
    let mut out = RawMesh {
        vertices: mesh.vertices.clone(),
        triangles: Vec::with_capacity(mesh.triangles.len()),
    };
    for (f, t) in mesh.triangles.iter().enumerate() {
        let own = pieces.of_face[f];
        // A cavity's faces face into the hollow: never reachable, never dropped.
        let cavity = pieces.closed[own as usize] && !pieces.solid[own as usize];
        let corners = t.map(|i| mesh.vertices[i as usize]);
        let out_by = look_out(corners);
        let inside_other = |p: [f64; 3], own: u32| inside_other(add(p, out_by), own);
        let centre = centroid(corners);
        let flags = corners.map(|c| inside_other(c, own));
        let centre_in = inside_other(centre, own);
        if cavity || (!centre_in && flags.iter().all(|x| !x)) {
            out.triangles.push(*t);
            continue;
        }
        stats.interior_faces_dropped += 1;
        if centre_in && flags.iter().all(|x| *x) {
            continue;
        }
        split_keep_outside(corners, 0, &inside_other, own, &mut out);
    }
    (out, stats)
}

/// Halves `tri` until small, keeping the pieces whose centre is outside every other solid.
fn split_keep_outside(
    tri: [[f64; 3]; 3],
    depth: u32,
    inside_other: &dyn Fn([f64; 3], u32) -> bool,
    own: u32,
    out: &mut RawMesh,
) {
    let longest = (0..3)
        .map(|k| {
            let e = sub(tri[(k + 1) % 3], tri[k]);
            dot(e, e).sqrt()
        })
        .fold(0.0, f64::max);
    if depth >= MAX_SPLIT_DEPTH || longest <= SPLIT_EDGE {
        if !inside_other(centroid(tri), own) {
            let base = out.vertices.len() as u32;
            out.vertices.extend_from_slice(&tri);
            out.triangles.push([base, base + 1, base + 2]);
        }
        return;
    }
    let mid = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| 0.5 * (a[k] + b[k]));
    let [a, b, c] = tri;
    let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
    for t in [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]] {
        let flags = t.map(|p| inside_other(p, own));
        let centre_in = inside_other(centroid(t), own);
        if centre_in && flags.iter().all(|x| *x) {
            continue;
        }
        if !centre_in && flags.iter().all(|x| !x) {
            let base = out.vertices.len() as u32;
            out.vertices.extend_from_slice(&t);
            out.triangles.push([base, base + 1, base + 2]);
            continue;
        }
        split_keep_outside(t, depth + 1, inside_other, own, out);
    }
}

/// The face's unit normal times [`LOOK_OUT`].
fn look_out([a, b, c]: [[f64; 3]; 3]) -> [f64; 3] {
    let n = super::mesh::cross(sub(b, a), sub(c, a));
    let len = dot(n, n).sqrt();
    if len > 0.0 {
        n.map(|x| x * LOOK_OUT / len)
    } else {
        [0.0; 3]
    }
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn centroid([a, b, c]: [[f64; 3]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|k| (a[k] + b[k] + c[k]) / 3.0)
}

fn solids(mesh: &RawMesh, pieces: &Pieces) -> Vec<Solid> {
    let mut faces: Vec<Vec<[u32; 3]>> = vec![Vec::new(); pieces.count()];
    for (f, t) in mesh.triangles.iter().enumerate() {
        let p = pieces.of_face[f] as usize;
        if pieces.solid[p] {
            faces[p].push(*t);
        }
    }
    faces
        .into_iter()
        .enumerate()
        .filter(|(_, f)| !f.is_empty())
        .filter_map(|(p, tris)| {
            // Each piece gets its own compact vertex list.
            let mut remap: HashMap<u32, u32> = HashMap::new();
            let mut verts = Vec::new();
            let idx: Vec<[u32; 3]> = tris
                .iter()
                .map(|t| {
                    t.map(|i| {
                        *remap.entry(i).or_insert_with(|| {
                            verts.push(mesh.vertices[i as usize]);
                            (verts.len() - 1) as u32
                        })
                    })
                })
                .collect();
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for v in &verts {
                for k in 0..3 {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            let dverts = verts.iter().map(|v| DVec3::new(v[0], v[1], v[2])).collect();
            let shape = TriMesh::with_flags(dverts, idx, TriMeshFlags::ORIENTED).ok()?;
            Some(Solid {
                piece: p as u32,
                lo,
                hi,
                shape,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::object::mesh::cross;

    fn cube(at: [f64; 3], side: f64) -> RawMesh {
        let mut m = crate::object::builtin::cuboid([side; 3]);
        for v in &mut m.vertices {
            *v = [0, 1, 2].map(|k| v[k] + at[k]);
        }
        m
    }

    fn run(m: RawMesh) -> (RawMesh, UnionStats) {
        let (mut m, mut stats) = m.clean_geometry().unwrap();
        let pieces = m.orient_labelled(&mut stats);
        boundary(m, &pieces)
    }

    #[test]
    fn disjoint_cubes_keep_every_face() {
        let mut m = cube([0.0; 3], 0.01);
        m.append(&cube([0.05, 0.0, 0.0], 0.01));
        let (out, s) = run(m.clone());
        assert_eq!(
            (s.components, s.closed_components, s.interior_faces_dropped),
            (2, 2, 0)
        );
        assert_eq!(out.triangles.len(), m.triangles.len());
    }

    #[test]
    fn overlapping_cubes_lose_the_buried_area() {
        // 10 mm cubes A = [-5, 5]^3 mm and B = A + (5, 3, 2) mm. Each buries 7x8 + 5x8 + 5x7
        // = 131 mm² of the other's surface, so the union has 2 x 600 - 2 x 131 = 938 mm².
        let mut m = cube([0.0; 3], 0.01);
        m.append(&cube([0.005, 0.003, 0.002], 0.01));
        let (out, s) = run(m);
        assert_eq!(s.closed_components, 2);
        assert!(s.interior_faces_dropped > 0);
        let area: f64 = out
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| out.vertices[i as usize]);
                let n = cross(sub(b, a), sub(c, a));
                0.5 * dot(n, n).sqrt()
            })
            .sum();
        let want = 938e-6;
        // Crossing faces are cut back on a 0.5 mm grid: within a few percent.
        assert!((area - want).abs() < 0.03 * want, "{area} vs {want}");
    }
}
