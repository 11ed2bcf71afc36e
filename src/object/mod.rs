//! Objects: mesh and URDF loading, validation, the prepared object (BVH, normals,
//! sampler, projection), built-in meshes and the content-addressed store.
//!
//! INTERFACE CONTRACT (used by `search`, `wire` and `api`; add to it, do not rename):
//! - [`PreparedObject`] with `id`, `name`, `mass`, `com`, `report`, and the queries
//!   `sample_surface`, `project`, `cast_ray`, `aabb`, `triangle_count`.
//! - [`SurfacePoint`].
//! - `builtin::get(name_without_prefix) -> Option<Arc<PreparedObject>>`, `builtin::NAMES`.
//! - `store::ObjectStore` (open, put, get, list, delete).

use crate::force::{Real, Vec3};
use std::sync::Arc;

/// A point on the object's surface with its true outward unit normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    pub position: Vec3,
    pub normal: Vec3,
    /// Index of the triangle the point lies on.
    pub face: u32,
}

/// A validated, query-ready object (metres, object frame).
pub struct PreparedObject {
    pub id: String,
    pub name: String,
    /// kg, from a URDF, the built-in's data or the upload; `None` when unknown.
    pub mass: Option<Real>,
    /// Centre of mass: URDF/inertial data, else the closed mesh's volume centroid.
    pub com: Option<Vec3>,
}

impl PreparedObject {
    /// Draws `n` area-uniform surface points with true outward normals.
    pub fn sample_surface(&self, _n: usize, _rng: &mut impl rand::Rng) -> Vec<SurfacePoint> {
        unimplemented!("objects: issue 3")
    }
    /// Projects `point` onto the surface (closest point) with its true normal.
    pub fn project(&self, _point: &Vec3) -> SurfacePoint {
        unimplemented!("objects: issue 3")
    }
    /// First surface hit along `origin + t dir`, `0 <= t <= max_t`.
    pub fn cast_ray(&self, _origin: &Vec3, _dir: &Vec3, _max_t: Real) -> Option<SurfacePoint> {
        unimplemented!("objects: issue 3")
    }
    /// Axis-aligned bounding box `(min, max)`.
    pub fn aabb(&self) -> (Vec3, Vec3) {
        unimplemented!("objects: issue 3")
    }
}

pub mod builtin {
    //! Built-in objects.
    use super::*;
    /// Names of the built-ins, without the `builtin:` prefix.
    pub const NAMES: &[&str] = &[
        "hex-nut",
        "unit-sphere",
        "ball-40mm",
        "can",
        "box",
        "mug",
        "screwdriver",
    ];
    /// The built-in named `name` (without the `builtin:` prefix).
    pub fn get(_name: &str) -> Option<Arc<PreparedObject>> {
        unimplemented!("objects: issue 3")
    }
}
