//! Checking a planner's own grasp poses: `POST /v1/evaluate` with a `hand` and
//! `poses` (and `graspd evaluate` with the same JSON). Each pose gets a status, as
//! MoveIt's grasp filter gives one: `ok`, `collision` (with the object or a keep-out),
//! `aperture`, `force_limit`, `slips`, `infeasible`, or `reach` (a multi-finger contact
//! no fingertip reaches).
//!
//! This module parses, validates and answers; the check runs in `crate::service::poses`,
//! its physics in [`crate::search::verify`]. A parallel jaw is closed at its pose
//! ([`crate::hand::close`]): its pads meet the object where they meet it, and the force core then runs on those contacts with the
//! mesh's normals. A multi-finger pose comes with its contacts (projected onto the
//! mesh) and is checked for reach and palm collision ([`crate::hand::palm::palm_at`]).
//!
//! Frames: poses, contacts and the answer's positions, normals and forces are in the
//! planning frame (`object_pose.frame_id`, or the object frame without `object_pose`);
//! the load is given in the object frame, as in `/v1/search`.

pub mod request;
pub mod response;
pub mod validate;

pub use request::{PoseCandidate, PoseEvaluateRequest};
pub use response::{PoseEvaluateResponse, PoseResult, PoseStatus, respond};
pub use validate::{PoseInput, Settings, parse, pose, settings};

/// Most poses one request may carry.
pub const MAX_POSES: usize = 1000;
