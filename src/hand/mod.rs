//! Hands: from a gripper description to planner-ready grasp poses.
//!
//! - [`description`]: the hand description (JSON/YAML, validated; the TCP frame
//!   convention: +Z approach, +X closing, as GraspGen and MoveIt Grasps use).
//! - [`builtin`]: `builtin:robotiq-2f-85`, `builtin:franka-hand`, `builtin:barrett-bh8`,
//!   `builtin:allegro`, with their data-sheet figures.
//! - [`pose`]: [`Pose`] (`T_obj_tcp`: position, quaternion x,y,z,w, 4x4 matrix) and the
//!   approach/retreat motions.
//! - [`jaw`]: an antipodal pair -> TCP pose, width, approach and retreat (parallel jaw).
//! - [`palm`]: a contact set -> palm pose and fingertip targets (multi-finger).
//! - [`collision`]: finger and palm boxes against the mesh and keep-out half-spaces;
//!   [`Rejection`] says why a pose was refused.
//! - [`effort`]: finger efforts from the force core, checked against `max_force`.
//! - [`moveit`]: a `moveit_msgs/Grasp`-shaped message.

#![warn(missing_docs)]

pub mod builtin;
pub mod collision;
pub mod description;
pub mod effort;
pub mod jaw;
pub mod moveit;
pub mod palm;
pub mod pose;
mod validate;

pub use collision::{HandBox, Part, Rejection};
pub use description::{HandDescription, HandKind};
pub use jaw::{JawGrasp, JawOptions, plan_jaw};
pub use palm::{FingertipTarget, PalmGrasp, PalmOptions, plan_palm};
pub use pose::{GripperTranslation, Motions, Pose};

/// The most fingers a hand description may have (the search's own limit).
pub const MAX_HAND_FINGERS: usize = crate::search::params::MAX_FINGERS;
