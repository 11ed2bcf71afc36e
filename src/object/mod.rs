//! Objects: mesh and URDF loading, validation, the prepared object (BVH, normals,
//! sampler, projection), built-in meshes and the content-addressed store.
//!
//! The API `hand`, `search`, `wire` and `api` build on (new items are added beside
//! these, so callers keep compiling):
//! - [`PreparedObject`] with `id`, `name`, `mass`, `com`, `report`, and the queries
//!   `sample_surface`, `sample_point`, `project`, `cast_ray`, `aabb`, `triangle_count`,
//!   `bounding_radius`, `surface_area`, `face_normal`, `contains` (inside test),
//!   `on_crease`, `crease_angle_deg`, `set_crease_angle`.
//! - [`SurfacePoint`].
//! - `builtin::get(name_without_prefix) -> Option<Arc<PreparedObject>>`, `builtin::NAMES`,
//!   `builtin::icosphere`, `builtin::uv_sphere`.
//! - [`load_mesh`], [`load_urdf_bundle`], [`load_triangles`], [`MeshFormat`], [`Units`], [`Limits`], [`LoadError`].
//! - [`load_mesh_bundle`], [`load_urdf_bundle_with`] ([`UrdfOptions`], [`Surface`]).
//! - `store::ObjectStore` (open, put, get, list, delete).

#![warn(missing_docs)]

pub mod blobs;
pub mod bridge;
mod build;
pub mod builtin;
pub mod bundle;
mod cache;
pub mod cloud;
pub mod docs;
pub mod error;
pub mod export;
mod faces;
pub mod formats;
mod gobj;
pub mod halfspace;
mod load;
pub mod mesh;
mod normals;
mod orient;
pub mod overlap;
pub mod prepared;
/// Shared with the hand store: atomic record writes, content ids, the store error.
mod rebuild;
pub mod record;
pub mod remote;
pub mod report;
mod sampler;
mod shapes;
pub mod store;
pub mod surface;
pub mod union;
pub mod units;
pub mod upload;
pub mod urdf;

pub use error::{LoadError, LoadErrorKind};
pub use formats::{MeshFormat, ObjectFormat};
pub use halfspace::HalfSpace;
pub use load::{load_mesh, load_mesh_bundle, load_triangles};
pub use prepared::{PreparedObject, SurfacePoint};
pub use report::{LinkReport, ValidationReport};
pub use surface::Surface;
pub use units::Units;
pub use urdf::{UrdfOptions, load_urdf_bundle, load_urdf_bundle_with};

/// Size limits on uploads, enforced before and while parsing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Triangles after triangulating polygons, before cleaning.
    pub max_triangles: usize,
    /// Bytes of one file, and of a whole bundle.
    pub max_bytes: usize,
    /// Files in a URDF bundle.
    pub max_files: usize,
    /// What becomes of closed pieces that overlap (not a limit, but it goes where the
    /// limits go: to every loader).
    pub overlaps: Overlaps,
}

/// How closed pieces that overlap or touch (a convex decomposition) are loaded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Overlaps {
    /// The surface is their union's boundary: faces buried in another piece are dropped.
    #[default]
    Union,
    /// Every piece's faces are kept, buried ones too: how objects were loaded before the
    /// union, so that the store can rebuild a record it kept from then to the same id.
    Keep,
}

impl Limits {
    /// Refuses more triangles than `max_triangles`.
    pub fn check_triangles(&self, n: usize) -> Result<(), LoadError> {
        if n > self.max_triangles {
            return Err(LoadError::new(
                LoadErrorKind::TooManyTriangles,
                format!("{n} triangles, above the limit of {}", self.max_triangles),
            ));
        }
        Ok(())
    }
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_triangles: 2_000_000,
            max_bytes: 256 << 20,
            max_files: 1024,
            overlaps: Overlaps::Union,
        }
    }
}
