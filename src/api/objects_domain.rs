//! The objects behind `/v1/objects` and behind every `object` reference of a request:
//! the built-ins (`builtin:NAME`) and the uploads kept in the content-addressed store.

use super::config::Limits;
use super::error::ApiError;
use super::models::{ObjectDetail, ObjectSummary, finite, finite3};
use crate::object::store::{ObjectMeta, ObjectStore, Source, StoreError, Upload};
use crate::object::{MeshFormat, PreparedObject, Surface, Units, builtin};
use crate::wire::WireError;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// Mesh formats of `POST /v1/objects?format=...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UploadFormat {
    Stl,
    Obj,
    Ply,
    Dae,
    Gltf,
    Glb,
    Urdf,
}

impl UploadFormat {
    /// Every accepted `format` value.
    pub const ACCEPTED: &'static str = "stl, obj, ply, dae, gltf, glb, urdf";

    /// Parses a `format` query value.
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "stl" => Some(Self::Stl),
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "dae" => Some(Self::Dae),
            "gltf" => Some(Self::Gltf),
            "glb" => Some(Self::Glb),
            "urdf" => Some(Self::Urdf),
            _ => None,
        }
    }
}

/// Length units of `POST /v1/objects?units=...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UploadUnits {
    M,
    Cm,
    Mm,
    In,
}

impl UploadUnits {
    /// Every accepted `units` value.
    pub const ACCEPTED: &'static str = "m, cm, mm, in";

    /// Parses a `units` query value.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "m" => Some(Self::M),
            "cm" => Some(Self::Cm),
            "mm" => Some(Self::Mm),
            "in" => Some(Self::In),
            _ => None,
        }
    }

    fn units(self) -> Units {
        match self {
            Self::M => Units::M,
            Self::Cm => Units::Cm,
            Self::Mm => Units::Mm,
            Self::In => Units::In,
        }
    }
}

/// One part of a URDF bundle: its path inside the bundle and its bytes.
pub struct BundlePart {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// Result of an upload: the stored object and whether it is new.
pub struct Stored {
    pub created: bool,
    pub detail: ObjectDetail,
}

/// The object store behind the object routes, plus the built-ins.
pub struct Objects {
    /// `None`: built-ins only (the CLI without `--data-dir`).
    store: Option<ObjectStore>,
}

/// Prefix of built-in object ids.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// Prepared objects kept in memory, bytes (LRU beyond it).
const CACHE_BUDGET_BYTES: usize = 256 << 20;

impl Objects {
    /// Opens (creating) the store under `data_dir`.
    pub fn open(data_dir: Option<&Path>, limits: &Limits) -> Result<Self, ApiError> {
        let store = match data_dir {
            None => None,
            Some(dir) => Some(ObjectStore::open(
                dir,
                object_limits(limits),
                CACHE_BUDGET_BYTES,
            )?),
        };
        Ok(Objects { store })
    }

    /// Prepares every built-in (they are built lazily; this takes their first-use
    /// cost off the first requests).
    pub fn warm_up(&self) {
        for name in builtin::NAMES {
            let _ = builtin::get(name);
        }
    }

    /// The prepared object `id` (`builtin:NAME` or a stored id); a missing one is a
    /// not-found error at `pointer`.
    pub fn resolve(&self, id: &str, pointer: &str) -> Result<Arc<PreparedObject>, ApiError> {
        let missing = || {
            WireError::not_found(
                pointer,
                format!(
                    "no object {id:?}; GET /v1/objects lists them (built-ins are builtin:NAME)"
                ),
            )
        };
        if id.starts_with(BUILTIN_PREFIX) {
            return builtin::get(id).ok_or_else(|| missing().into());
        }
        match &self.store {
            None => Err(missing().into()),
            Some(store) => match store.get(id) {
                Ok(obj) => Ok(obj),
                Err(StoreError::NotFound(_)) => Err(missing().into()),
                Err(e) => Err(e.into()),
            },
        }
    }

    fn builtin_summary(obj: &PreparedObject, name: &str) -> ObjectSummary {
        ObjectSummary {
            id: format!("{BUILTIN_PREFIX}{name}"),
            name: name.to_owned(),
            builtin: true,
            format: "builtin".to_owned(),
            triangles: Some(obj.triangle_count() as u64),
            mass: obj.mass.and_then(finite),
            com: obj.com.and_then(|c| finite3([c.x, c.y, c.z])),
        }
    }

    fn stored_summary(meta: &ObjectMeta, obj: Option<&PreparedObject>) -> ObjectSummary {
        ObjectSummary {
            id: meta.id.clone(),
            name: meta.name.clone(),
            builtin: false,
            format: meta.format.clone(),
            triangles: Some(meta.triangle_count as u64),
            mass: obj.and_then(|o| o.mass).or(meta.mass).and_then(finite),
            com: obj
                .and_then(|o| o.com.map(|c| [c.x, c.y, c.z]))
                .or(meta.com)
                .and_then(finite3),
        }
    }

    /// Every object: built-ins first, then uploads by id.
    pub fn list(&self) -> Result<Vec<ObjectSummary>, ApiError> {
        let mut out: Vec<ObjectSummary> = builtin::NAMES
            .iter()
            .filter_map(|n| builtin::get(n).map(|o| Self::builtin_summary(&o, n)))
            .collect();
        if let Some(store) = &self.store {
            out.extend(store.list().iter().map(|m| Self::stored_summary(m, None)));
        }
        Ok(out)
    }

    /// Metadata and report of one object.
    pub fn get(&self, id: &str) -> Result<ObjectDetail, ApiError> {
        let not_found = || ApiError::ObjectNotFound { id: id.to_owned() };
        if let Some(name) = id.strip_prefix(BUILTIN_PREFIX) {
            let obj = builtin::get(name).ok_or_else(not_found)?;
            return Ok(ObjectDetail {
                summary: Self::builtin_summary(&obj, name),
                report: obj.report.clone(),
            });
        }
        let store = self.store.as_ref().ok_or_else(not_found)?;
        let obj = match store.get(id) {
            Ok(o) => o,
            Err(StoreError::NotFound(_)) => return Err(not_found()),
            Err(e) => return Err(e.into()),
        };
        let meta = store.meta(id).ok_or_else(not_found)?;
        Ok(ObjectDetail {
            summary: Self::stored_summary(&meta, Some(&obj)),
            report: obj.report.clone(),
        })
    }

    /// Deletes an upload; built-ins are read-only.
    pub fn delete(&self, id: &str) -> Result<(), ApiError> {
        if let Some(name) = id.strip_prefix(BUILTIN_PREFIX) {
            if builtin::NAMES.contains(&name) {
                return Err(ApiError::ReadOnly { id: id.to_owned() });
            }
            return Err(ApiError::ObjectNotFound { id: id.to_owned() });
        }
        match &self.store {
            Some(store) if store.delete(id)? => Ok(()),
            _ => Err(ApiError::ObjectNotFound { id: id.to_owned() }),
        }
    }

    fn put(&self, upload: Upload) -> Result<Stored, ApiError> {
        let store = self.store.as_ref().ok_or_else(|| {
            ApiError::Internal("uploads need a data directory (--data-dir)".to_owned())
        })?;
        let put = store.put(&upload)?;
        Ok(Stored {
            created: put.created,
            detail: ObjectDetail {
                summary: Self::stored_summary(&put.meta, Some(&put.object)),
                report: put.object.report.clone(),
            },
        })
    }

    /// Loads, validates and stores a mesh upload (CPU-heavy).
    pub fn put_mesh(
        &self,
        bytes: &[u8],
        format: UploadFormat,
        units: UploadUnits,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
        _limits: &Limits,
    ) -> Result<Stored, ApiError> {
        let format = mesh_format(format)?;
        self.put(Upload {
            name: name.unwrap_or("upload").to_owned(),
            source: Source::Mesh {
                format,
                bytes: bytes.to_vec(),
            },
            units: units.units(),
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg,
        })
    }

    /// Loads, validates and stores a mesh file with the files it refers to (a `.gltf`
    /// and its buffers) uploaded as a bundle (CPU-heavy).
    pub fn put_mesh_bundle(
        &self,
        parts: Vec<BundlePart>,
        format: UploadFormat,
        units: UploadUnits,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
    ) -> Result<Stored, ApiError> {
        let ext = format!(".{}", mesh_format(format)?.as_str());
        let main = parts
            .iter()
            .find(|p| p.path.to_ascii_lowercase().ends_with(&ext))
            .map(|p| p.path.clone());
        let default_name = main.clone().unwrap_or_else(|| "upload".to_owned());
        let files: BTreeMap<String, Vec<u8>> =
            parts.into_iter().map(|p| (p.path, p.bytes)).collect();
        self.put(Upload {
            name: name.map(str::to_owned).unwrap_or(default_name),
            source: Source::MeshBundle { files, main },
            units: units.units(),
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg,
        })
    }

    /// Loads, validates and stores a URDF bundle (CPU-heavy). Part paths have been
    /// checked by the handler ([`super::objects::check_part_path`]).
    pub fn put_urdf(
        &self,
        parts: Vec<BundlePart>,
        units: UploadUnits,
        surface: Surface,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
        _limits: &Limits,
    ) -> Result<Stored, ApiError> {
        let urdf_path = parts
            .iter()
            .find(|p| p.path.to_ascii_lowercase().ends_with(".urdf"))
            .map(|p| p.path.clone());
        let default_name = urdf_path.clone().unwrap_or_else(|| "upload".to_owned());
        let files: BTreeMap<String, Vec<u8>> =
            parts.into_iter().map(|p| (p.path, p.bytes)).collect();
        self.put(Upload {
            name: name.map(str::to_owned).unwrap_or(default_name),
            source: Source::Urdf { files, urdf_path },
            units: units.units(),
            mass: None,
            com: None,
            surface,
            crease_angle_deg,
        })
    }

    /// `(uploads stored, bytes of their files)`.
    pub fn store_size(&self) -> (usize, u64) {
        match &self.store {
            None => (0, 0),
            Some(store) => {
                let list = store.list();
                let bytes = list
                    .iter()
                    .flat_map(|m| m.files.iter())
                    .map(|f| f.len as u64)
                    .sum();
                (list.len(), bytes)
            }
        }
    }
}

/// The object module's format of a mesh upload format.
fn mesh_format(format: UploadFormat) -> Result<MeshFormat, ApiError> {
    Ok(match format {
        UploadFormat::Stl => MeshFormat::Stl,
        UploadFormat::Obj => MeshFormat::Obj,
        UploadFormat::Ply => MeshFormat::Ply,
        UploadFormat::Dae => MeshFormat::Dae,
        UploadFormat::Gltf => MeshFormat::Gltf,
        UploadFormat::Glb => MeshFormat::Glb,
        UploadFormat::Urdf => {
            return Err(ApiError::Internal("a URDF is not a single mesh".to_owned()));
        }
    })
}

/// The object module's limits from the service's.
fn object_limits(limits: &Limits) -> crate::object::Limits {
    crate::object::Limits {
        max_triangles: limits.max_triangles,
        max_bytes: limits.upload_body_bytes,
        ..Default::default()
    }
}
