//! PLY (ASCII and binary) through `ply-rs-bw`: the `vertex` element's x, y, z
//! and the `face` element's `vertex_indices` (or `vertex_index`) lists,
//! polygons triangulated as fans.

use super::super::error::{LoadError, LoadErrorKind};
use super::super::mesh::RawMesh;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Ply, Property};

/// Reads PLY bytes with `ply-rs-bw`: a cut-short file is `truncated`, any other
/// failure `syntax`, with the line when the parser names one. Meshes and clouds alike.
pub(crate) fn read_ply(bytes: &[u8]) -> Result<Ply<DefaultElement>, LoadError> {
    let parser = Parser::<DefaultElement>::new();
    parser.read_ply(&mut &bytes[..]).map_err(|e| {
        let kind = if e.kind() == std::io::ErrorKind::UnexpectedEof {
            LoadErrorKind::Truncated
        } else {
            LoadErrorKind::Syntax
        };
        let err = LoadError::new(kind, format!("PLY parser: {e}"));
        match e.line() {
            Some(l) => err.at(format!("line {l}")),
            None => err,
        }
    })
}

/// Parses PLY bytes into a mesh.
pub fn parse(bytes: &[u8]) -> Result<RawMesh, LoadError> {
    let ply = read_ply(bytes)?;
    let empty = Vec::new();
    let verts = ply.payload.get("vertex").unwrap_or(&empty);
    let faces = ply.payload.get("face").unwrap_or(&empty);
    if verts.is_empty() || faces.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            format!(
                "the PLY has {} vertices and {} faces; it needs both",
                verts.len(),
                faces.len()
            ),
        ));
    }
    let mut mesh = RawMesh {
        vertices: Vec::with_capacity(verts.len()),
        triangles: Vec::with_capacity(faces.len()),
    };
    for (i, v) in verts.iter().enumerate() {
        let mut p = [0.0; 3];
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            p[k] = v.get(*name).and_then(scalar).ok_or_else(|| {
                LoadError::new(
                    LoadErrorKind::Syntax,
                    format!("vertex has no numeric property {name:?}"),
                )
                .at(format!("vertex {i}"))
            })?;
        }
        mesh.vertices.push(p);
    }
    let n = verts.len();
    for (f, face) in faces.iter().enumerate() {
        let list = face
            .get("vertex_indices")
            .or_else(|| face.get("vertex_index"))
            .ok_or_else(|| {
                LoadError::new(LoadErrorKind::Syntax, "face has no vertex_indices list")
                    .at(format!("face {f}"))
            })?;
        let idx = index_list(list).ok_or_else(|| {
            LoadError::new(
                LoadErrorKind::Syntax,
                "vertex_indices is not an integer list",
            )
            .at(format!("face {f}"))
        })?;
        if let Some(&bad) = idx.iter().find(|&&i| i < 0 || i as usize >= n) {
            return Err(LoadError::new(
                LoadErrorKind::BadIndex,
                format!("vertex index {bad} but the file has {n} vertices (PLY counts from 0)"),
            )
            .at(format!("face {f}")));
        }
        for k in 1..idx.len().saturating_sub(1) {
            mesh.triangles
                .push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
        }
    }
    Ok(mesh)
}

/// A PLY scalar property as f64 (lists are `None`).
pub(crate) fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

fn index_list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}
