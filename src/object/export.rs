//! The prepared surface written out (`GET /v1/objects/{id}/mesh`): the triangles graspd
//! uses, in metres, in the object frame, as binary STL or Wavefront OBJ.

use super::PreparedObject;
use std::fmt::Write;

/// Binary STL: an 80-byte header naming the object, the triangle count, then each
/// triangle's face normal and three corners (little-endian f32).
pub fn to_stl(object: &PreparedObject) -> Vec<u8> {
    let (vertices, triangles) = object.mesh();
    let mut out = Vec::with_capacity(84 + 50 * triangles.len());
    let mut header = format!("graspd {}: {} (m)", object.id, object.name).into_bytes();
    header.resize(80, b' ');
    out.extend_from_slice(&header);
    out.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for (face, t) in triangles.iter().enumerate() {
        let n = object
            .face_normal(face as u32)
            .unwrap_or_else(crate::force::Vec3::zeros);
        for v in std::iter::once(n).chain(t.iter().map(|&i| vertices[i as usize])) {
            for x in [v.x, v.y, v.z] {
                out.extend_from_slice(&(x as f32).to_le_bytes());
            }
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

/// Wavefront OBJ: a comment naming the object, `v` lines (metres) and `f` lines
/// (1-based), the vertices shared as graspd shares them.
pub fn to_obj(object: &PreparedObject) -> String {
    let (vertices, triangles) = object.mesh();
    let mut out = format!(
        "# graspd {}: {} (metres, object frame)\n",
        object.id, object.name
    );
    for v in vertices {
        let _ = writeln!(out, "v {} {} {}", v.x, v.y, v.z);
    }
    for t in triangles {
        let _ = writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    out
}
