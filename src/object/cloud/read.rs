//! Reading point clouds: PCL's PCD (`ascii`, `binary`, `binary_compressed`, through
//! `pcd-rs`), a PLY with vertices and no faces, and `.xyz` text. Each gives points in
//! the file's units, normals when the file has them, how many points it held and how
//! many were not finite, and the viewpoint a PCD names.

use super::super::error::{LoadError, LoadErrorKind};
use super::super::formats::ply::{read_ply, scalar};
use crate::force::Vec3;
use pcd_rs::{DynReader, Field};

/// A cloud's file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CloudFormat {
    /// PCL's Point Cloud Data.
    Pcd,
    /// PLY with a `vertex` element and no faces.
    Ply,
    /// Text: three (x y z) or six (x y z nx ny nz) numbers a line.
    Xyz,
}

impl CloudFormat {
    /// The lowercase name.
    pub fn as_str(self) -> &'static str {
        match self {
            CloudFormat::Pcd => "pcd",
            CloudFormat::Ply => "ply",
            CloudFormat::Xyz => "xyz",
        }
    }
}

/// Points as a file gave them, before any filtering.
#[derive(Clone, Debug, Default)]
pub struct Read {
    /// The finite points, in file units.
    pub points: Vec<Vec3>,
    /// Their normals, when the file gave a finite one for every kept point.
    pub normals: Option<Vec<Vec3>>,
    /// Points in the file.
    pub total: usize,
    /// Points dropped because a coordinate was NaN or infinite.
    pub non_finite: usize,
    /// The PCD's `VIEWPOINT` translation, when not the origin it defaults to.
    pub viewpoint: Option<Vec3>,
}

impl Read {
    fn push(&mut self, p: [f64; 3], n: Option<[f64; 3]>, normals: &mut Vec<Option<Vec3>>) {
        self.total += 1;
        if p.iter().any(|v| !v.is_finite()) {
            self.non_finite += 1;
            return;
        }
        self.points.push(Vec3::from(p));
        normals.push(
            n.filter(|n| n.iter().all(|v| v.is_finite()))
                .map(Vec3::from)
                .and_then(|n| n.try_normalize(1e-12)),
        );
    }

    fn finish(mut self, normals: Vec<Option<Vec3>>) -> Read {
        if !normals.is_empty() && normals.iter().all(Option::is_some) {
            self.normals = Some(normals.into_iter().flatten().collect());
        }
        self
    }
}

/// Reads `bytes` as `format`.
pub fn read(format: CloudFormat, bytes: &[u8]) -> Result<Read, LoadError> {
    if bytes.is_empty() {
        return Err(LoadError::new(LoadErrorKind::Empty, "the file has 0 bytes"));
    }
    match format {
        CloudFormat::Pcd => pcd(bytes),
        CloudFormat::Ply => ply(bytes),
        CloudFormat::Xyz => xyz(bytes),
    }
}

/// The most points a PCD may declare, and the most bytes its rows may take once read:
/// a header's count is checked before pcd-rs allocates for it (a compressed body of a
/// few bytes may declare gigabytes).
const MAX_PCD_POINTS: u64 = 20_000_000;
const MAX_PCD_BYTES: u64 = 1 << 30;

fn pcd(bytes: &[u8]) -> Result<Read, LoadError> {
    // pcd-rs is third-party code over the user's bytes: a panic inside it is a refusal
    // of the file, as the COLLADA and glTF readers answer theirs.
    std::panic::catch_unwind(|| pcd_unguarded(bytes)).unwrap_or_else(|_| {
        Err(LoadError::new(
            LoadErrorKind::Syntax,
            "the PCD reader could not make sense of the file (its header and data disagree)",
        ))
    })
}

fn pcd_unguarded(bytes: &[u8]) -> Result<Read, LoadError> {
    let syntax = |e: pcd_rs::Error| LoadError::new(LoadErrorKind::Syntax, format!("PCD: {e}"));
    let head = pcd_rs::PcdMeta::from_reader(std::io::Cursor::new(bytes)).map_err(syntax)?;
    let row: u64 = head
        .field_defs
        .iter()
        .map(|f| f.kind.byte_size() as u64 * f.count)
        .sum();
    let points = head.num_points.max(head.width.saturating_mul(head.height));
    if points > MAX_PCD_POINTS || points.saturating_mul(row) > MAX_PCD_BYTES {
        return Err(LoadError::new(
            LoadErrorKind::TooLarge,
            format!(
                "the PCD declares {points} points of {row} bytes; at most {MAX_PCD_POINTS} \
                 points and {MAX_PCD_BYTES} bytes are read"
            ),
        ));
    }
    let reader = DynReader::from_bytes(bytes).map_err(syntax)?;
    let meta = reader.meta().clone();
    let names: Vec<&str> = meta.field_defs.iter().map(|f| f.name.as_str()).collect();
    let find = |n: &str| names.iter().position(|f| *f == n);
    let xyz = ["x", "y", "z"].map(find);
    let [Some(ix), Some(iy), Some(iz)] = xyz else {
        return Err(LoadError::new(
            LoadErrorKind::Syntax,
            format!("the PCD's FIELDS are {names:?}; it needs x, y and z"),
        ));
    };
    let nxyz = ["normal_x", "normal_y", "normal_z"].map(find);
    let mut out = Read::default();
    let mut normals = Vec::new();
    for (i, record) in reader.enumerate() {
        let record = record.map_err(|e| syntax(e).at(format!("point {i}")))?;
        let get = |k: usize| record.0.get(k).and_then(first);
        let p = [get(ix), get(iy), get(iz)];
        let [Some(x), Some(y), Some(z)] = p else {
            return Err(
                LoadError::new(LoadErrorKind::Syntax, "x, y or z is not a number")
                    .at(format!("point {i}")),
            );
        };
        let n = match nxyz {
            [Some(a), Some(b), Some(c)] => match [get(a), get(b), get(c)] {
                [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                _ => None,
            },
            _ => None,
        };
        out.push([x, y, z], n, &mut normals);
    }
    let v = &meta.viewpoint;
    let eye = Vec3::new(v.tx, v.ty, v.tz);
    if eye.iter().all(|c| c.is_finite()) && eye != Vec3::zeros() {
        out.viewpoint = Some(eye);
    }
    Ok(out.finish(normals))
}

fn first(f: &Field) -> Option<f64> {
    Some(match f {
        Field::F32(v) => *v.first()? as f64,
        Field::F64(v) => *v.first()?,
        Field::I8(v) => *v.first()? as f64,
        Field::I16(v) => *v.first()? as f64,
        Field::I32(v) => *v.first()? as f64,
        Field::I64(v) => *v.first()? as f64,
        Field::U8(v) => *v.first()? as f64,
        Field::U16(v) => *v.first()? as f64,
        Field::U32(v) => *v.first()? as f64,
        Field::U64(v) => *v.first()? as f64,
    })
}

/// Whether PLY `bytes` declare no faces (a cloud), judged from the header alone.
pub fn ply_has_no_faces(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(4096)];
    let text = String::from_utf8_lossy(head);
    let Some(end) = text.find("end_header") else {
        return false;
    };
    !text[..end].lines().any(|l| {
        let mut w = l.split_whitespace();
        w.next() == Some("element")
            && w.next() == Some("face")
            && w.next().and_then(|n| n.parse::<u64>().ok()).unwrap_or(0) > 0
    })
}

fn ply(bytes: &[u8]) -> Result<Read, LoadError> {
    let ply = read_ply(bytes)?;
    let empty = Vec::new();
    let verts = ply.payload.get("vertex").unwrap_or(&empty);
    let mut out = Read::default();
    let mut normals = Vec::new();
    for (i, v) in verts.iter().enumerate() {
        let get = |names: &[&str]| names.iter().find_map(|n| v.get(*n).and_then(scalar));
        let (Some(x), Some(y), Some(z)) = (get(&["x"]), get(&["y"]), get(&["z"])) else {
            return Err(
                LoadError::new(LoadErrorKind::Syntax, "vertex has no numeric x, y and z")
                    .at(format!("vertex {i}")),
            );
        };
        let n = match (
            get(&["nx", "normal_x"]),
            get(&["ny", "normal_y"]),
            get(&["nz", "normal_z"]),
        ) {
            (Some(a), Some(b), Some(c)) => Some([a, b, c]),
            _ => None,
        };
        out.push([x, y, z], n, &mut normals);
    }
    Ok(out.finish(normals))
}

fn xyz(bytes: &[u8]) -> Result<Read, LoadError> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        LoadError::new(LoadErrorKind::Syntax, "the .xyz file is not UTF-8 text")
            .at(format!("byte {}", e.valid_up_to()))
    })?;
    let mut out = Read::default();
    let mut normals = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let words: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ',')
            .filter(|w| !w.is_empty())
            .collect();
        let at = || format!("line {}", i + 1);
        if words.len() != 3 && words.len() != 6 {
            return Err(LoadError::new(
                LoadErrorKind::Syntax,
                format!(
                    "{} numbers; a line holds 3 (x y z) or 6 (x y z nx ny nz)",
                    words.len()
                ),
            )
            .at(at()));
        }
        let mut v = [0.0; 6];
        for (k, w) in words.iter().enumerate() {
            v[k] = w.parse().map_err(|_| {
                LoadError::new(LoadErrorKind::Syntax, format!("{w:?} is not a number")).at(at())
            })?;
        }
        let n = (words.len() == 6).then(|| [v[3], v[4], v[5]]);
        out.push([v[0], v[1], v[2]], n, &mut normals);
    }
    Ok(out.finish(normals))
}
