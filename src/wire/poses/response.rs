//! The pose-check answer. Every number is finite.

use crate::force::Real;
use crate::wire::quality::{ConventionsOut, QualityOut};
use crate::wire::search::response::PoseFrameOut;
use serde::Serialize;
use std::collections::BTreeMap;

/// The answer: one result per pose, in request order, and the count of each status.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseEvaluateResponse {
    pub object: String,
    /// The hand's name.
    pub hand: String,
    pub pose_frame: PoseFrameOut,
    /// The wrench the fingers must supply (object frame), force and moment about the
    /// object's origin.
    pub wrench: WrenchOut,
    /// The conventions of every result's `quality`.
    pub quality: ConventionsOut,
    pub results: Vec<PoseResult>,
    /// How many poses got each status.
    pub counts: BTreeMap<PoseStatus, u64>,
}

/// The supplied wrench.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WrenchOut {
    pub force: [Real; 3],
    pub moment: [Real; 3],
}

/// What became of one pose, as MoveIt's grasp filter would say it. Declared in
/// alphabetical order, the order of `counts`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseStatus {
    /// The opening the grasp needs is outside the hand's range.
    Aperture,
    /// The hand meets the object or enters a keep-out.
    Collision,
    /// A finger needs more than the hand's `max_force`.
    ForceLimit,
    /// The pose defines no grasp, or its contacts cannot supply the load.
    Infeasible,
    /// The grasp holds.
    Ok,
    /// No free fingertip reaches some contact.
    Reach,
    /// A finger needs more friction on the true normal than it has.
    Slips,
    /// Two point contacts with the centre of mass above their line: it only balances.
    Unstable,
}

/// The verdict on one pose.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseResult {
    /// Index in the request's `poses`.
    pub index: usize,
    pub status: PoseStatus,
    /// What failed, where; `null` for `ok`.
    pub reason: Option<String>,
    /// Opening at the grasp (m), once the contacts are known.
    pub width: Option<Real>,
    /// The contacts (planning frame), when found.
    pub contacts: Vec<PoseContactOut>,
    /// Force each finger pushes (N), hand finger order; empty before the force core ran.
    pub efforts: Vec<Real>,
    /// Largest finger force (N), when the force core ran.
    pub max_finger_force: Option<Real>,
    /// Two contacts under gravity: the centre of mass's height above the line through
    /// them, along −gravity (m), when the contacts are known.
    pub com_above_contact_line: Option<Real>,
    /// The quality measures of the contacts, when they are known.
    pub quality: Option<QualityOut>,
}

/// One contact of a checked pose.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseContactOut {
    /// Which finger makes it.
    pub finger: usize,
    pub position: [Real; 3],
    /// The mesh's outward normal there.
    pub normal: [Real; 3],
    /// The force the finger exerts (N), when the force core ran.
    pub force: Option<[Real; 3]>,
    /// `tan φ` on the true normal, when the force core ran.
    pub tan_phi_actual: Option<Real>,
    /// The torsion about the normal (N·m; 0 for a point contact), when the force core ran.
    pub torsion: Option<Real>,
    /// The share of the friction limit used (1 at the limit), when the force core ran.
    pub friction_use: Option<Real>,
}
