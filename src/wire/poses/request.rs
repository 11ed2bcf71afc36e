//! The pose-check request.

use crate::force::Real;
use crate::hand::ContactKind;
use crate::wire::obstacles::SceneField;
use crate::wire::quality::QualitySpec;
use crate::wire::search::{HalfSpaceSpec, LoadSpec, ObjectPoseSpec};
use serde::Deserialize;

/// `{"object", "hand", "poses": [...], "object_pose", "load", "mu", "safety", "keep_out"}`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoseEvaluateRequest {
    /// `builtin:NAME` or a stored object's id.
    pub object: String,
    /// `"builtin:NAME"`, a stored hand's id, or a hand description.
    pub hand: serde_json::Value,
    /// Poses to check, in the planning frame.
    pub poses: Vec<PoseCandidate>,
    /// The object's pose in the planning frame; absent: the object frame.
    pub object_pose: Option<ObjectPoseSpec>,
    /// As in `/v1/search`: gravity on the object's mass plus a task wrench (object frame).
    #[serde(default)]
    pub load: LoadSpec,
    /// Real pad friction; default the hand's.
    pub mu: Option<Real>,
    /// Forces are built for `mu / safety`; default 1.5, as in `/v1/search`.
    pub safety: Option<Real>,
    /// `"point"` or `"soft"`; default the hand's pads (as `/v1/search`'s
    /// `hand.contact_model`).
    pub contact_model: Option<ContactKind>,
    /// A soft pad's torsional friction length (m), as `/v1/search`'s `hand.torsion_gamma`.
    pub torsion_gamma: Option<Real>,
    /// Keep-out half-spaces (object frame, as in `/v1/search`'s `hand.keep_out`).
    #[serde(default)]
    pub keep_out: Vec<HalfSpaceSpec>,
    /// Pre-grasp clearance a side (m) the jaw opens by before closing; default 0.01.
    pub clearance: Option<Real>,
    /// How the quality measures of each pose's contacts are taken (as `/v1/search`'s;
    /// `true` is the defaults).
    #[serde(default, deserialize_with = "crate::wire::quality::always_taken")]
    pub quality: QualitySpec,
    /// The obstacles around the object, as `/v1/search`'s `scene`.
    pub scene: Option<SceneField>,
    /// The least share of each jaw pad over the object, as `/v1/search`'s
    /// `hand.min_pad_overlap` (default 0.5).
    pub min_pad_overlap: Option<Real>,
}

/// One pose to check.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoseCandidate {
    /// `T_frame_tcp` (jaw) or `T_frame_palm` (multi-finger): position (m) ...
    pub position: [Real; 3],
    /// ... and unit quaternion `[x, y, z, w]`.
    pub quaternion: [Real; 4],
    /// Multi-finger hands: the fingertip contacts, planning frame (projected onto the
    /// mesh). Not given for a parallel jaw, whose contacts are where its pads close.
    pub contacts: Option<Vec<[Real; 3]>>,
    /// The frame the pose is in, as a search's poses carry it: it must be this check's
    /// (`object_pose.frame_id`, or `"object"` without one).
    pub frame_id: Option<String>,
    /// The pose as a 4x4 matrix, as a search's poses carry it: it must agree with
    /// `position` and `quaternion` (so a search's pose object can be sent back as is).
    pub matrix: Option<[[Real; 4]; 4]>,
}
