//! Per-face, per-vertex and per-corner normals. Corner normals average the
//! faces around a vertex that lie within a crease angle of the corner's own
//! face, so a tessellated sphere gets nearly radial normals while a box keeps
//! its exact face normals at edges and corners.

use crate::force::Vec3;

/// Faces more than this apart (cosine of 30°) are on two sides of a crease.
const CREASE_COS: f64 = 0.866_025_403_784_438_6;
/// Vertices with more faces than this keep plain face normals (bounded work).
const MAX_SMOOTH_DEGREE: usize = 64;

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
}

impl Normals {
    /// Computes all normals of `vertices`/`triangles`.
    pub fn new(vertices: &[Vec3], triangles: &[[u32; 3]]) -> Self {
        let mut face = Vec::with_capacity(triangles.len());
        let mut area = Vec::with_capacity(triangles.len());
        let mut vertex = vec![Vec3::zeros(); vertices.len()];
        let mut degree = vec![0u32; vertices.len() + 1];
        for t in triangles {
            let [a, b, c] = t.map(|i| vertices[i as usize]);
            let n2 = (b - a).cross(&(c - a));
            let len = n2.norm();
            face.push(if len > 0.0 { n2 / len } else { Vec3::zeros() });
            area.push(0.5 * len);
            for &i in t {
                vertex[i as usize] += n2;
                degree[i as usize + 1] += 1;
            }
        }
        for v in &mut vertex {
            *v = v.try_normalize(0.0).unwrap_or_else(Vec3::zeros);
        }
        // Incidence lists (CSR): faces around each vertex.
        for i in 1..degree.len() {
            degree[i] += degree[i - 1];
        }
        let start = degree;
        let mut fill = start.clone();
        let mut around = vec![0u32; 3 * triangles.len()];
        for (f, t) in triangles.iter().enumerate() {
            for &i in t {
                around[fill[i as usize] as usize] = f as u32;
                fill[i as usize] += 1;
            }
        }
        let corner = triangles
            .iter()
            .enumerate()
            .map(|(f, t)| {
                t.map(|v| {
                    let ring = &around[start[v as usize] as usize..start[v as usize + 1] as usize];
                    if ring.len() > MAX_SMOOTH_DEGREE {
                        return face[f];
                    }
                    let mut sum = Vec3::zeros();
                    for &g in ring {
                        if face[g as usize].dot(&face[f]) >= CREASE_COS {
                            sum += face[g as usize] * area[g as usize];
                        }
                    }
                    sum.try_normalize(0.0).unwrap_or(face[f])
                })
            })
            .collect();
        Normals {
            face,
            vertex,
            corner,
            area,
        }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.face.capacity() * 24
            + self.vertex.capacity() * 24
            + self.corner.capacity() * 72
            + self.area.capacity() * 8
    }
}
