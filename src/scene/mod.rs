//! The robot's world around the grasped object: a table, a bin's walls, the
//! neighbouring parts, a sensed point cloud. The hand keeps `clearance` from every
//! obstacle, at its pre-grasp opening, over its approach and over its retreat with the
//! object held (docs/scenes.md).
//!
//! - [`Scene`]: obstacles in the planning frame, as a request gives them.
//! - [`cloud`]: a sensed cloud, voxelised once, with the queries the checks need.
//! - [`Placed`]: a scene brought into the object's frame for one request (the object
//!   at its `object_pose`), with the cloud points the object itself explains removed
//!   and the object's overlap with each obstacle checked.
//! - [`Placed::blocked`], [`Placed::retreat_blocked`], [`Placed::nearest`]: the
//!   clearance checks of oriented boxes (the hand's pieces) and of the held object.

#![warn(missing_docs)]

pub mod cloud;
mod distance;
mod placed;
mod sweep;

pub use cloud::Cloud;
pub use distance::Piece;
pub use placed::{Overlap, Placed};

use crate::force::Vec3;
use crate::object::PreparedObject;
use nalgebra::Isometry3;
use std::sync::Arc;

/// The distance the hand keeps from every obstacle unless a scene says otherwise (m).
pub const DEFAULT_CLEARANCE: f64 = 0.005;

/// The voxel edge a sensed cloud is reduced to unless it says otherwise (m).
pub const DEFAULT_VOXEL: f64 = 0.005;

/// One obstacle's shape, in its own frame.
#[derive(Clone)]
pub enum Shape {
    /// A box centred on its frame's origin, with these half extents (m).
    Box {
        /// Half the size along X, Y, Z.
        half: Vec3,
    },
    /// A solid cylinder along its frame's +Z, centred on the origin.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Half the height (m).
        half_height: f64,
    },
    /// A ball centred on the origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A half-space: the solid side is opposite `normal` (a table top, a wall).
    Plane {
        /// Unit outward normal (obstacle frame).
        normal: Vec3,
        /// A point on the boundary (obstacle frame).
        point: Vec3,
    },
    /// A stored object or a built-in, placed by the obstacle's pose.
    Mesh {
        /// The object.
        object: Arc<PreparedObject>,
        /// Whether it came from `scene.objects` (clutter): such an entry is skipped when
        /// it is the object being grasped.
        clutter: bool,
    },
    /// A sensed cloud, voxelised.
    Cloud(Arc<Cloud>),
}

/// An obstacle of a scene.
#[derive(Clone)]
pub struct Obstacle {
    /// What answers and hints call it: its `name`, else where it stands in the request
    /// (`obstacles/2`, `objects/0`).
    pub label: String,
    /// Where it stands in the scene, as a JSON pointer below the scene's own
    /// (`/obstacles/2`, `/objects/0`).
    pub place: String,
    /// Obstacle frame -> planning frame.
    pub pose: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// Obstacles in the planning frame and the distance the hand keeps from them.
#[derive(Clone)]
pub struct Scene {
    /// The obstacles, `scene.obstacles` first, then `scene.objects`.
    pub obstacles: Vec<Obstacle>,
    /// The distance the hand keeps from every obstacle (m).
    pub clearance: f64,
}

impl Scene {
    /// Whether the scene has nothing in it: it then changes nothing, byte for byte.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Points in the scene's clouds.
    pub fn cloud_points(&self) -> usize {
        self.obstacles
            .iter()
            .map(|o| match &o.shape {
                Shape::Cloud(c) => c.len(),
                _ => 0,
            })
            .sum()
    }
}
