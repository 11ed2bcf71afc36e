//! What the user uploads, and how an upload becomes a prepared object.

use super::error::LoadError;
use super::formats::MeshFormat;
use super::prepared::PreparedObject;
use super::surface::Surface;
use super::units::Units;
use super::urdf::{UrdfOptions, load_urdf_bundle_with};
use super::{Limits, load_mesh, load_mesh_bundle};
use crate::force::Vec3;
use std::collections::BTreeMap;

/// What the user uploads.
#[derive(Clone, Debug)]
pub enum Source {
    /// One mesh file.
    Mesh {
        /// Its format.
        format: MeshFormat,
        /// Its bytes.
        bytes: Vec<u8>,
    },
    /// A mesh file with the files it refers to (a `.gltf` and its buffers).
    MeshBundle {
        /// Path -> bytes.
        files: BTreeMap<String, Vec<u8>>,
        /// The file to load (else the only mesh file).
        main: Option<String>,
    },
    /// A point cloud file (`format`) or a depth image (no `format`: `depth.png` and
    /// perhaps `mask.png` in `files`), with what was sent beside it.
    Cloud {
        /// The cloud file's format; `None` for a depth image.
        format: Option<crate::object::cloud::CloudFormat>,
        /// Name -> bytes.
        files: BTreeMap<String, Vec<u8>>,
        /// Viewpoint and camera.
        params: crate::object::cloud::CloudParams,
    },
    /// A URDF with its mesh files (path -> bytes).
    Urdf {
        /// Path -> bytes.
        files: BTreeMap<String, Vec<u8>>,
        /// The URDF to load (else the only `.urdf`).
        urdf_path: Option<String>,
    },
}

/// An upload: the files and the parameters that go into the content id.
#[derive(Clone, Debug)]
pub struct Upload {
    /// A label; part of the content id.
    pub name: String,
    /// The files.
    pub source: Source,
    /// Units of the mesh coordinates.
    pub units: Units,
    /// kg; overrides a URDF's.
    pub mass: Option<f64>,
    /// m; overrides a URDF's and the mesh centroid.
    pub com: Option<Vec3>,
    /// Which geometry of each URDF link is the contact surface (ignored for meshes).
    pub surface: Surface,
    /// Degrees; `None`: the default (30). Normals are smoothed only across edges
    /// whose faces are less than this apart.
    pub crease_angle_deg: Option<f64>,
}

/// Loads `upload` under `limits`: its mesh, bundle or URDF, with its crease angle.
pub fn prepare(upload: &Upload, limits: &Limits) -> Result<PreparedObject, LoadError> {
    match &upload.source {
        Source::Mesh { format, bytes } => {
            load_mesh(bytes, *format, upload.units, limits, &upload.name)
        }
        Source::MeshBundle { files, main } => {
            load_mesh_bundle(files, main.as_deref(), upload.units, limits, &upload.name)
        }
        Source::Cloud {
            format,
            files,
            params,
        } => {
            crate::object::cloud::prepare_upload(*format, files, params, upload.units, &upload.name)
        }
        Source::Urdf { files, urdf_path } => load_urdf_bundle_with(
            files,
            urdf_path.as_deref(),
            &UrdfOptions {
                units: upload.units,
                limits,
                name: &upload.name,
                surface: upload.surface,
            },
        ),
    }
    .and_then(|mut obj| {
        if let Some(deg) = upload.crease_angle_deg {
            obj.set_crease_angle(deg)?;
        }
        Ok(obj)
    })
}
