//! STL through `stl_io`. Binary and ASCII are told apart by content: a file
//! whose size is exactly 84 + 50 × (its triangle count) is binary even when its
//! header starts with "solid" (many CAD exporters write that).

use super::super::Limits;
use super::super::error::{LoadError, LoadErrorKind};
use super::super::mesh::RawMesh;
use std::borrow::Cow;
use std::io::Cursor;

const HEADER: usize = 84;
const RECORD: usize = 50;

/// Parses STL bytes into an unindexed mesh (three vertices per facet; cleaning merges them).
pub fn parse(bytes: &[u8], limits: &Limits) -> Result<(RawMesh, Vec<String>), LoadError> {
    let mut warnings = Vec::new();
    let announced = (bytes.len() >= HEADER)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize);
    let exact_binary =
        announced.is_some_and(|n| HEADER as u64 + RECORD as u64 * n as u64 == bytes.len() as u64);
    let looks_ascii = trim_start(bytes).starts_with(b"solid");

    let input: Cow<[u8]> = if exact_binary || !looks_ascii {
        let Some(n) = announced else {
            return Err(LoadError::new(
                LoadErrorKind::Truncated,
                format!(
                    "a binary STL starts with an 84-byte header; the file has {} bytes",
                    bytes.len()
                ),
            )
            .at("header"));
        };
        limits.check_triangles(n)?;
        let have = (bytes.len() - HEADER) / RECORD;
        if n > have {
            return Err(LoadError::new(
                LoadErrorKind::Truncated,
                format!(
                    "the header announces {n} triangles ({} bytes) but the file has {} bytes, room for {have}",
                    HEADER + RECORD * n,
                    bytes.len()
                ),
            )
            .at(format!("triangle {have}")));
        }
        if !exact_binary {
            warnings.push(format!(
                "binary STL has {} bytes after its {n} announced triangles; they were ignored",
                bytes.len() - HEADER - RECORD * n
            ));
        }
        if bytes.starts_with(b"solid ") {
            // stl_io would take the "solid " header for ASCII.
            let mut owned = bytes.to_vec();
            owned[..6].copy_from_slice(b"binary");
            Cow::Owned(owned)
        } else {
            Cow::Borrowed(bytes)
        }
    } else {
        ascii_input(bytes)
    };
    let binary = exact_binary || !looks_ascii;

    let mut cursor = Cursor::new(input.as_ref());
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| {
        LoadError::new(LoadErrorKind::Syntax, format!("not a readable STL: {e}")).at("line 1")
    })?;
    let mut mesh = RawMesh {
        vertices: Vec::with_capacity(announced.filter(|_| binary).unwrap_or(0).saturating_mul(3)),
        triangles: Vec::with_capacity(announced.filter(|_| binary).unwrap_or(0)),
    };
    for (i, tri) in reader.enumerate() {
        let tri = tri.map_err(|e| {
            let kind = if binary { LoadErrorKind::Truncated } else { LoadErrorKind::Syntax };
            let also = if !binary && bytes.contains(&0) {
                "; the file has binary bytes: if it is a binary STL, its triangle count does not match its size"
            } else {
                ""
            };
            // The parser says "expected finite f32, got NaN which is Nan": say it plainly.
            let said = e.to_string();
            let said = if said.contains("finite f32") {
                "a coordinate is not a finite number (NaN or infinity)".to_owned()
            } else {
                said.replace("f32", "number")
            };
            LoadError::new(kind, format!("{said} (after {i} good facets){also}")).at(format!("facet {}", i + 1))
        })?;
        if mesh.triangles.len() >= limits.max_triangles {
            limits.check_triangles(i + 1)?;
        }
        for (k, v) in tri.vertices.iter().enumerate() {
            if let Some(axis) = v.0.iter().position(|c| !c.is_finite()) {
                return Err(LoadError::new(
                    LoadErrorKind::NonFinite,
                    format!("coordinate {} is {}", ["x", "y", "z"][axis], v.0[axis]),
                )
                .at(format!("facet {} vertex {}", i + 1, k + 1)));
            }
        }
        let base = mesh.vertices.len() as u32;
        mesh.vertices
            .extend(tri.vertices.iter().map(|v| v.0.map(f64::from)));
        mesh.triangles.push([base, base + 1, base + 2]);
    }
    if mesh.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            "the STL has no facets",
        ));
    }
    Ok((mesh, warnings))
}

fn trim_start(b: &[u8]) -> &[u8] {
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    &b[start..]
}

/// stl_io wants the file to begin with "solid " (with a space): give it that.
fn ascii_input(bytes: &[u8]) -> Cow<'_, [u8]> {
    let body = trim_start(bytes);
    if body.starts_with(b"solid ") && body.len() == bytes.len() {
        return Cow::Borrowed(bytes);
    }
    let mut owned = b"solid ".to_vec();
    owned.extend_from_slice(&body[5..]);
    Cow::Owned(owned)
}
