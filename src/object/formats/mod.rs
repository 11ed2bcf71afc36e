//! Mesh file formats: each parser turns bytes into a [`RawMesh`] in the file's
//! own units, naming the line, facet or face of any problem.

pub mod obj;
pub mod ply;
pub mod stl;

use super::Limits;
use super::error::{LoadError, LoadErrorKind};
use super::mesh::RawMesh;
use std::fmt;
use std::str::FromStr;

/// A mesh file format graspd reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MeshFormat {
    /// STL, binary or ASCII (told apart by content).
    Stl,
    /// Wavefront OBJ; polygons are triangulated as fans.
    Obj,
    /// PLY, ASCII or binary (either endianness).
    Ply,
}

/// The names [`MeshFormat::from_str`] accepts, for error messages.
pub const SUPPORTED: &str = "stl, obj, ply (and urdf bundles)";

impl MeshFormat {
    /// The lowercase name, also the usual file extension.
    pub fn as_str(self) -> &'static str {
        match self {
            MeshFormat::Stl => "stl",
            MeshFormat::Obj => "obj",
            MeshFormat::Ply => "ply",
        }
    }

    /// The format of a file path, from its extension.
    pub fn from_path(path: &str) -> Result<Self, LoadError> {
        let ext = path.rsplit_once('.').map(|(_, e)| e).unwrap_or("");
        ext.parse().map_err(|e: LoadError| e.in_file(path))
    }

    /// Parses `bytes` in this format (file units), enforcing `limits`; returns warnings too.
    pub fn parse(self, bytes: &[u8], limits: &Limits) -> Result<(RawMesh, Vec<String>), LoadError> {
        if bytes.is_empty() {
            return Err(LoadError::new(LoadErrorKind::Empty, "the file has 0 bytes"));
        }
        if bytes.len() > limits.max_bytes {
            return Err(LoadError::new(
                LoadErrorKind::TooLarge,
                format!(
                    "{} bytes, above the limit of {}",
                    bytes.len(),
                    limits.max_bytes
                ),
            ));
        }
        let (mesh, warnings) = match self {
            MeshFormat::Stl => stl::parse(bytes, limits)?,
            MeshFormat::Obj => (obj::parse(bytes)?, Vec::new()),
            MeshFormat::Ply => (ply::parse(bytes)?, Vec::new()),
        };
        check_triangle_limit(mesh.triangles.len(), limits)?;
        mesh.check()?;
        Ok((mesh, warnings))
    }
}

/// Refuses more triangles than `limits.max_triangles`.
pub fn check_triangle_limit(n: usize, limits: &Limits) -> Result<(), LoadError> {
    if n > limits.max_triangles {
        return Err(LoadError::new(
            LoadErrorKind::TooManyTriangles,
            format!("{n} triangles, above the limit of {}", limits.max_triangles),
        ));
    }
    Ok(())
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for MeshFormat {
    type Err = LoadError;
    fn from_str(s: &str) -> Result<Self, LoadError> {
        match s
            .trim()
            .trim_start_matches('.')
            .to_ascii_lowercase()
            .as_str()
        {
            "stl" => Ok(MeshFormat::Stl),
            "obj" => Ok(MeshFormat::Obj),
            "ply" => Ok(MeshFormat::Ply),
            _ => Err(LoadError::new(
                LoadErrorKind::UnsupportedFormat,
                format!("format {s:?} is not supported; supported: {SUPPORTED}"),
            )),
        }
    }
}
