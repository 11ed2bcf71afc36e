//! Wavefront OBJ through `tobj` (polygons triangulated as fans, every object
//! and group merged). A pre-scan checks every face index first: `tobj` reports
//! neither a line number nor, for index 0 or a far negative index, a clean error.

use super::super::error::{LoadError, LoadErrorKind};
use super::super::mesh::RawMesh;
use std::io::Cursor;

/// Parses OBJ text into a mesh.
pub fn parse(bytes: &[u8]) -> Result<RawMesh, LoadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        LoadError::new(
            LoadErrorKind::Syntax,
            "OBJ is text, but the file has bytes that are not UTF-8",
        )
        .at(format!("line {line}"))
    })?;
    prescan(text)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) = tobj::load_obj_buf(&mut Cursor::new(bytes), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| LoadError::new(LoadErrorKind::Syntax, format!("OBJ parser: {e}")))?;
    let mut mesh = RawMesh::default();
    for m in &models {
        let pos = &m.mesh.positions;
        let base = mesh.vertices.len() as u32;
        mesh.vertices
            .extend(pos.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
        mesh.triangles.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    if mesh.triangles.is_empty() {
        return Err(LoadError::new(
            LoadErrorKind::Empty,
            "the OBJ has no faces (`f` lines)",
        ));
    }
    Ok(mesh)
}

/// Checks coordinates and face indices line by line, naming the first bad line.
fn prescan(text: &str) -> Result<(), LoadError> {
    let totals = count_elements(text);
    let mut seen = [0usize; 3]; // v, vt, vn defined so far (for negative indices)
    for (n, line) in text.lines().enumerate() {
        let at = || format!("line {}", n + 1);
        let mut tok = line.split_whitespace();
        match tok.next() {
            Some("v") => {
                seen[0] += 1;
                let coords: Vec<&str> = tok.take(3).collect();
                if coords.len() < 3 {
                    return Err(
                        LoadError::new(LoadErrorKind::Syntax, "a vertex needs x y z").at(at()),
                    );
                }
                for (axis, t) in coords.into_iter().enumerate() {
                    let x: f64 = t.parse().map_err(|_| {
                        LoadError::new(
                            LoadErrorKind::Syntax,
                            format!("vertex coordinate {t:?} is not a number"),
                        )
                        .at(at())
                    })?;
                    if !x.is_finite() {
                        return Err(LoadError::new(
                            LoadErrorKind::NonFinite,
                            format!(
                                "vertex {} coordinate {} is {x}",
                                seen[0],
                                ["x", "y", "z"][axis]
                            ),
                        )
                        .at(at()));
                    }
                }
            }
            Some("vt") => seen[1] += 1,
            Some("vn") => seen[2] += 1,
            Some("f") | Some("l") | Some("p") => {
                for corner in tok {
                    for (slot, part) in corner.split('/').enumerate() {
                        if part.is_empty() && slot > 0 {
                            continue;
                        }
                        let what = ["vertex", "texture", "normal"]
                            .get(slot)
                            .copied()
                            .ok_or_else(|| {
                                LoadError::new(
                                    LoadErrorKind::Syntax,
                                    format!("face corner {corner:?} has more than 3 parts"),
                                )
                                .at(at())
                            })?;
                        let i: isize = part.parse().map_err(|_| {
                            LoadError::new(
                                LoadErrorKind::Syntax,
                                format!("face corner {corner:?} is not v[/vt][/vn]"),
                            )
                            .at(at())
                        })?;
                        let ok = match i {
                            0 => false,
                            i if i > 0 => i as usize <= totals[slot],
                            i => i.unsigned_abs() <= seen[slot],
                        };
                        if !ok {
                            let why = if i == 0 {
                                "is 0, but OBJ indices start at 1".to_string()
                            } else {
                                format!(
                                    "is out of range: the file has {} {what} entries",
                                    totals[slot]
                                )
                            };
                            return Err(LoadError::new(
                                LoadErrorKind::BadIndex,
                                format!("{what} index {i} {why}"),
                            )
                            .at(at()));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn count_elements(text: &str) -> [usize; 3] {
    let mut c = [0; 3];
    for line in text.lines() {
        match line.split_whitespace().next() {
            Some("v") => c[0] += 1,
            Some("vt") => c[1] += 1,
            Some("vn") => c[2] += 1,
            _ => {}
        }
    }
    c
}
