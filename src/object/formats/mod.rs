//! Mesh file formats: each parser turns bytes into a [`RawMesh`] in the file's
//! own units, naming the line, facet or face of any problem.

pub mod dae;
pub mod gltf;
mod name;
pub mod obj;
pub mod ply;
mod scene;
pub mod sniff;
pub mod stl;

pub use name::{MeshFormat, ObjectFormat, SUPPORTED};
pub use scene::Scene;

use super::Limits;
use super::error::{LoadError, LoadErrorKind};
use super::mesh::RawMesh;

impl MeshFormat {
    /// Parses `bytes` in this format (file units), enforcing `limits`; returns warnings too.
    /// A `.gltf` may only use embedded (`data:`) buffers here; see [`parse_with`](Self::parse_with).
    pub fn parse(self, bytes: &[u8], limits: &Limits) -> Result<(RawMesh, Vec<String>), LoadError> {
        self.parse_with(bytes, limits, &no_files)
            .map(|s| (s.mesh, s.warnings))
    }

    /// Parses `bytes` in this format (file units), enforcing `limits`; a `.gltf`'s
    /// external buffers are fetched with `resolve` (relative URI -> bytes).
    pub fn parse_with(
        self,
        bytes: &[u8],
        limits: &Limits,
        resolve: gltf::Resolver<'_>,
    ) -> Result<Scene, LoadError> {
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
        if let Some(seen) = sniff::sniff(bytes)
            && seen != sniff::Sniffed::Mesh(self)
        {
            return Err(LoadError::new(
                LoadErrorKind::WrongFormat,
                format!(
                    "this looks like {}, not {}: {}",
                    seen.describe(),
                    self.as_str(),
                    seen.fix()
                ),
            ));
        }
        let plain = |(mesh, warnings)| Scene {
            mesh,
            warnings,
            components: Vec::new(),
            declared_unit: None,
        };
        let scene = match self {
            MeshFormat::Stl => plain(stl::parse(bytes, limits)?),
            MeshFormat::Obj => plain((obj::parse(bytes)?, Vec::new())),
            MeshFormat::Ply => plain((ply::parse(bytes)?, Vec::new())),
            MeshFormat::Dae => dae::parse(bytes)?,
            MeshFormat::Gltf | MeshFormat::Glb => gltf::parse(bytes, resolve)?,
        };
        limits.check_triangles(scene.mesh.triangles.len())?;
        scene.mesh.check()?;
        Ok(scene)
    }
}

/// The resolver of a lone file: it has no files beside it.
fn no_files(uri: &str) -> Result<Vec<u8>, LoadError> {
    Err(LoadError::new(
        LoadErrorKind::MissingFile,
        format!(
            "the .gltf refers to the buffer file {uri:?}; upload a .glb, a .gltf with embedded \
             (data:) buffers, or the .gltf with its buffer files as a multipart bundle"
        ),
    ))
}
