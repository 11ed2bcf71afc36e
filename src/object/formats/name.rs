//! The names of the formats graspd reads: what an upload declares, a stored record
//! and a listing say, and the file extensions they go by.

use crate::object::error::{LoadError, LoadErrorKind};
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
    /// COLLADA 1.4/1.5 (`.dae`), node transforms and `<unit meter>` applied.
    Dae,
    /// glTF 2.0 JSON (`.gltf`), buffers embedded as `data:` URIs or in files beside it.
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
}

/// The names [`MeshFormat::from_str`] accepts, for error messages.
pub const SUPPORTED: &str = "stl, obj, ply, dae, gltf, glb (and urdf bundles)";

impl MeshFormat {
    /// The lowercase name, also the usual file extension.
    pub fn as_str(self) -> &'static str {
        match self {
            MeshFormat::Stl => "stl",
            MeshFormat::Obj => "obj",
            MeshFormat::Ply => "ply",
            MeshFormat::Dae => "dae",
            MeshFormat::Gltf => "gltf",
            MeshFormat::Glb => "glb",
        }
    }

    /// The format of a file path, from its extension.
    pub fn from_path(path: &str) -> Result<Self, LoadError> {
        let ext = path.rsplit_once('.').map(|(_, e)| e).unwrap_or("");
        ext.parse().map_err(|e: LoadError| e.in_file(path))
    }
}

impl fmt::Display for MeshFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What an object was uploaded as: a mesh file of one of the [`MeshFormat`]s, or a
/// URDF bundle (`format=` of an upload, `format` of a stored record and a listing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectFormat {
    /// A URDF and its mesh files.
    Urdf,
    /// A PCL point cloud (`.pcd`).
    Pcd,
    /// A text point cloud (`.xyz`).
    Xyz,
    /// A 16-bit depth image with its camera (multipart).
    Depth,
    /// A mesh file (with the files it refers to, for a `.gltf`).
    #[serde(untagged)]
    Mesh(MeshFormat),
}

impl ObjectFormat {
    /// Every accepted name.
    pub const ACCEPTED: &'static str = "stl, obj, ply, dae, gltf, glb, urdf, pcd, xyz, depth";

    /// The format named `s` (any case; `collada` for `dae`).
    pub fn parse(s: &str) -> Option<Self> {
        for (name, f) in [
            ("urdf", ObjectFormat::Urdf),
            ("pcd", ObjectFormat::Pcd),
            ("xyz", ObjectFormat::Xyz),
            ("depth", ObjectFormat::Depth),
        ] {
            if s.eq_ignore_ascii_case(name) {
                return Some(f);
            }
        }
        s.parse().ok().map(ObjectFormat::Mesh)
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
            "dae" | "collada" => Ok(MeshFormat::Dae),
            "gltf" => Ok(MeshFormat::Gltf),
            "glb" => Ok(MeshFormat::Glb),
            _ => Err(LoadError::new(
                LoadErrorKind::UnsupportedFormat,
                format!("format {s:?} is not supported; supported: {SUPPORTED}"),
            )),
        }
    }
}
