//! Hands: from a gripper description to planner-ready grasp poses.
//!
//! - [`description`]: the hand description (JSON/YAML, validated; the TCP frame
//!   convention: +Z approach, +X closing, as GraspGen and MoveIt Grasps use).
//! - [`builtin`]: `builtin:robotiq-2f-85`, `builtin:franka-hand`, `builtin:barrett-bh8`,
//!   `builtin:allegro`, with their data-sheet figures.
//! - [`pose`]: [`Pose`] (`T_obj_tcp`: position, quaternion x,y,z,w, 4x4 matrix) and the
//!   approach/retreat motions.
//! - [`jaw`]: an antipodal pair -> TCP pose, width, approach and retreat (parallel jaw).
//! - [`close`]: a caller's jaw pose -> where its pads meet the object.
//! - [`palm`]: a contact set -> palm pose and fingertip targets (multi-finger).
//! - [`fingers`]: a multi-finger grasp's fingers posed (IK on its URDF links) and checked.
//! - [`collision`]: finger and palm boxes against the mesh and keep-out half-spaces;
//!   [`Rejection`] says why a pose was refused.
//! - [`surroundings`]: the keep-outs and the scene, and the scene's checks of a pose
//!   (pre-grasp, approach, retreat with the object held).
//! - [`effort`]: finger efforts from the force core, checked against `max_force`.
//! - [`suppress`]: pose-level non-maximum suppression.
//! - [`sweep`]: where a closing pad first meets the mesh.
//! - [`tip`]: the patch a multi-finger hand's rounded fingertip touches.
//! - [`moveit`]: a `moveit_msgs/Grasp`-shaped message.
//! - [`urdf`]: a hand's TCP offset and fingertip workspaces from its URDF.
//! - [`links`]: a multi-finger hand's finger chains and link boxes from its URDF;
//!   [`ik`]: the joint values that put a fingertip on its contact.
//!
//! # What `T_obj_tcp` means, by example
//!
//! A Robotiq 2F-85 closing on the built-in box's 60 mm faces at `(0, -0.03, 0)` and
//! `(0, 0.03, 0)`, approaching from above: the TCP origin is `(0, 0, 0)` (the
//! contacts' midpoint), +X (closing) is the object's +Y, +Z (approach) is the object's
//! -Z, so +Y of the TCP is `Z x X` = the object's +X. `T_obj_tcp` maps TCP coordinates
//! to object coordinates: the pads sit at TCP `(-+0.03, 0, 0)`, the palm face at TCP
//! `z = pad_length/2 - finger_depth` = -35 mm, i.e. 35 mm above the box centre. The
//! opening (`width`) is 60 mm; the pre-grasp opening adds the clearance. With the
//! object at pose `T_world_obj` in a planning frame, the grasp there is
//! `T_world_obj * T_obj_tcp` ([`Pose::transformed`]).

#![warn(missing_docs)]

pub mod builtin;
pub mod close;
pub mod collision;
pub mod description;
pub mod effort;
pub mod fingers;
pub mod ik;
pub mod jaw;
mod kinematics;
pub mod links;
pub mod moveit;
pub mod palm;
pub mod patch;
pub mod pose;
pub mod suppress;
pub mod surroundings;
pub mod sweep;
pub mod tip;
pub mod urdf;
mod urdf_error;

pub use collision::{HandBox, Part, Rejection};
pub use description::{ContactKind, HandDescription, HandKind, PadContact};
pub use fingers::FingertipTarget;
pub use jaw::{JawGrasp, JawOptions, plan_jaw};
pub use palm::{PalmGrasp, PalmOptions, plan_palm};
pub use pose::{GripperTranslation, Motions, Pose};
pub use surroundings::Surroundings;

/// The most fingers a hand description may have (also the search's limit).
pub const MAX_HAND_FINGERS: usize = 10;
