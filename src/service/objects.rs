//! The objects behind `/v1/objects` and behind every `object` reference of a request:
//! the built-ins (`builtin:NAME`) and the uploads kept in the content-addressed store.

use super::error::Error;
use super::limits::Limits;
use super::lookup::Lookup;
use crate::object::blobs::Backend;
use crate::object::cloud::{CloudFormat, CloudParams};
use crate::object::export;
use crate::object::store::{ObjectMeta, ObjectStore, Source, Upload};
use crate::object::{MeshFormat, ObjectFormat, PreparedObject, Surface, Units, builtin};
use crate::wire::listing::{ListedFormat, ObjectDetail, ObjectSummary, finite, finite3};
use std::collections::BTreeMap;
use std::sync::Arc;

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

/// The files an object's prepared surface can be exported as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshExport {
    /// A binary glTF scene.
    Glb,
    /// Binary STL.
    Stl,
    /// Wavefront OBJ.
    Obj,
}

/// Prefix of built-in object ids.
pub const BUILTIN_PREFIX: &str = "builtin:";

impl Objects {
    /// Opens the store in `backend` (`None`: the built-ins only), with a cache of
    /// prepared objects of `limits.object_cache_bytes`.
    pub fn open(backend: Option<&Arc<Backend>>, limits: &Limits) -> Result<Self, Error> {
        let store = match backend {
            None => None,
            Some(b) => Some(ObjectStore::open_in(
                b,
                object_limits(limits),
                limits.object_cache_bytes,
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

    /// The prepared object `id` (`builtin:NAME` or a stored id).
    pub fn prepared(&self, id: &str) -> Result<Arc<PreparedObject>, Error> {
        let not_found = || Error::ObjectNotFound { id: id.to_owned() };
        if let Some(name) = id.strip_prefix(BUILTIN_PREFIX) {
            return builtin::get(name).ok_or_else(not_found);
        }
        let store = self.store.as_ref().ok_or_else(not_found)?;
        Ok(store.get(id)?)
    }

    /// Object `id`'s prepared surface (the triangles graspd uses, metres, object
    /// frame) written as `format`.
    pub fn export(&self, id: &str, format: MeshExport) -> Result<Vec<u8>, Error> {
        let object = self.prepared(id)?;
        Ok(match format {
            MeshExport::Stl => export::to_stl(&object),
            MeshExport::Obj => export::to_obj(&object).into_bytes(),
            MeshExport::Glb => crate::wire::scene::object_scene(&object)
                .map_err(|e| Error::Internal(format!("writing the scene: {e}")))?,
        })
    }

    /// The object a request's reference names, for [`crate::service::Catalog`].
    pub fn lookup(&self, id: &str) -> Result<Arc<PreparedObject>, Lookup<Error>> {
        self.prepared(id).map_err(|e| match e {
            Error::ObjectNotFound { .. } => Lookup::NotFound,
            e => Lookup::Failed(e),
        })
    }

    fn builtin_summary(obj: &PreparedObject, name: &str) -> ObjectSummary {
        ObjectSummary {
            id: format!("{BUILTIN_PREFIX}{name}"),
            name: name.to_owned(),
            builtin: true,
            format: ListedFormat::Builtin,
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
            format: ListedFormat::Stored(meta.format),
            triangles: Some(meta.triangle_count as u64),
            mass: obj.and_then(|o| o.mass).or(meta.mass).and_then(finite),
            com: obj
                .and_then(|o| o.com.map(|c| [c.x, c.y, c.z]))
                .or(meta.com)
                .and_then(finite3),
        }
    }

    /// Every object: built-ins first, then uploads by id.
    pub fn list(&self) -> Result<Vec<ObjectSummary>, Error> {
        let mut out: Vec<ObjectSummary> = builtin::NAMES
            .iter()
            .filter_map(|n| builtin::get(n).map(|o| Self::builtin_summary(&o, n)))
            .collect();
        if let Some(store) = &self.store {
            out.extend(store.list()?.iter().map(|m| Self::stored_summary(m, None)));
        }
        Ok(out)
    }

    /// Metadata and report of one object.
    pub fn get(&self, id: &str) -> Result<ObjectDetail, Error> {
        let obj = self.prepared(id)?;
        let summary = match (id.strip_prefix(BUILTIN_PREFIX), &self.store) {
            (Some(name), _) => Self::builtin_summary(&obj, name),
            (None, Some(store)) => {
                let meta = store
                    .meta(id)?
                    .ok_or_else(|| Error::ObjectNotFound { id: id.to_owned() })?;
                Self::stored_summary(&meta, Some(&obj))
            }
            (None, None) => return Err(Error::ObjectNotFound { id: id.to_owned() }),
        };
        Ok(ObjectDetail {
            summary,
            report: obj.report.clone(),
        })
    }

    /// Deletes an upload; built-ins are read-only.
    pub fn delete(&self, id: &str) -> Result<(), Error> {
        if let Some(name) = id.strip_prefix(BUILTIN_PREFIX) {
            if builtin::NAMES.contains(&name) {
                return Err(Error::ReadOnly { id: id.to_owned() });
            }
            return Err(Error::ObjectNotFound { id: id.to_owned() });
        }
        match &self.store {
            Some(store) if store.delete(id)? => Ok(()),
            _ => Err(Error::ObjectNotFound { id: id.to_owned() }),
        }
    }

    fn put(&self, upload: Upload) -> Result<Stored, Error> {
        let store = self.store.as_ref().ok_or_else(|| {
            Error::Internal("uploads need a data directory (--data-dir)".to_owned())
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
        format: ObjectFormat,
        units: Units,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
    ) -> Result<Stored, Error> {
        let format = mesh_format(format)?;
        self.put(Upload {
            name: upload_name(name, None),
            source: Source::Mesh {
                format,
                bytes: bytes.to_vec(),
            },
            units,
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
        format: ObjectFormat,
        units: Units,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
    ) -> Result<Stored, Error> {
        let ext = format!(".{}", mesh_format(format)?.as_str());
        let (main, files) = bundle(parts, &ext);
        self.put(Upload {
            name: upload_name(name, main.as_deref()),
            source: Source::MeshBundle { files, main },
            units,
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg,
        })
    }

    /// Loads, validates and stores a URDF bundle (CPU-heavy). Part paths have been
    /// checked by the caller (`crate::api::objects::check_part_path`).
    pub fn put_urdf(
        &self,
        parts: Vec<BundlePart>,
        units: Units,
        surface: Surface,
        name: Option<&str>,
        crease_angle_deg: Option<f64>,
    ) -> Result<Stored, Error> {
        let (urdf_path, files) = bundle(parts, ".urdf");
        self.put(Upload {
            name: upload_name(name, urdf_path.as_deref()),
            source: Source::Urdf { files, urdf_path },
            units,
            mass: None,
            com: None,
            surface,
            crease_angle_deg,
        })
    }

    /// Reconstructs and stores a point cloud file (CPU-heavy): `format` is pcd, xyz,
    /// or a ply with no faces.
    pub fn put_cloud(
        &self,
        bytes: &[u8],
        format: CloudFormat,
        units: Units,
        name: Option<&str>,
        params: CloudParams,
    ) -> Result<Stored, Error> {
        let file = format!("upload.{}", format.as_str());
        self.put(Upload {
            name: upload_name(name, None),
            source: Source::Cloud {
                format: Some(format),
                files: BTreeMap::from([(file, bytes.to_vec())]),
                params,
            },
            units,
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg: None,
        })
    }

    /// Reconstructs and stores a depth image (`depth.png`, perhaps `mask.png`) seen
    /// with `params.depth` (CPU-heavy).
    pub fn put_depth(
        &self,
        files: BTreeMap<String, Vec<u8>>,
        name: Option<&str>,
        params: CloudParams,
    ) -> Result<Stored, Error> {
        self.put(Upload {
            name: upload_name(name, None),
            source: Source::Cloud {
                format: None,
                files,
                params,
            },
            units: Units::M,
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg: None,
        })
    }

    /// `(uploads stored, bytes of their files)`, as this replica knows them.
    pub fn store_size(&self) -> (usize, u64) {
        match &self.store {
            None => (0, 0),
            Some(store) => {
                let list = store.indexed();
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

/// A bundle's files by path, and the path of its main file: the first ending in `ext`.
fn bundle(parts: Vec<BundlePart>, ext: &str) -> (Option<String>, BTreeMap<String, Vec<u8>>) {
    let main = parts
        .iter()
        .find(|p| p.path.to_ascii_lowercase().ends_with(ext))
        .map(|p| p.path.clone());
    (main, parts.into_iter().map(|p| (p.path, p.bytes)).collect())
}

/// The name an upload is stored under: the one given, else its main file's path.
fn upload_name(given: Option<&str>, main: Option<&str>) -> String {
    given.or(main).unwrap_or("upload").to_owned()
}

/// The mesh format of a mesh upload.
fn mesh_format(format: ObjectFormat) -> Result<MeshFormat, Error> {
    match format {
        ObjectFormat::Mesh(m) => Ok(m),
        other => Err(Error::Internal(format!("{other:?} is not a single mesh"))),
    }
}

/// The object module's limits from the service's.
fn object_limits(limits: &Limits) -> crate::object::Limits {
    crate::object::Limits {
        max_triangles: limits.max_triangles,
        max_bytes: limits.upload_body_bytes,
        ..Default::default()
    }
}

/// The mesh format of an upload sent without `format`, from its bytes
/// (`object::formats::sniff`); the message says what the bytes look like, or that
/// nothing recognises them, and what to send.
pub fn detect_format(bytes: &[u8]) -> Result<MeshFormat, String> {
    use crate::object::formats::sniff::{Sniffed, sniff};
    if bytes.is_empty() {
        return Err(
            "no format given, and the body is empty: upload the file's contents".to_owned(),
        );
    }
    match sniff(bytes) {
        Some(Sniffed::Mesh(f)) => Ok(f),
        Some(other) => Err(format!(
            "no format given, and the body looks like {}: {}",
            other.describe(),
            other.fix()
        )),
        None => Err(format!(
            "no format given, and the body is not recognisably any format graspd reads; name it with format=, one of {}",
            ObjectFormat::ACCEPTED
        )),
    }
}
