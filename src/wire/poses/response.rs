//! The pose-check answer. Every number is finite.

use crate::force::{Load, Real};
pub use crate::search::verify::PoseStatus;
use crate::search::verify::Verdict;
use crate::wire::check::array;
use crate::wire::quality::{ConventionsOut, QualityOut};
use crate::wire::search::gripper::Frame;
use crate::wire::search::response::{PoseFrameOut, pose_frame_out};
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
    /// What looks like a mistake of units or frames (`crate::wire::plausible`), each
    /// with its field and the likely fix; left out when there is none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<crate::wire::plausible::Warning>,
}

/// The supplied wrench.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WrenchOut {
    pub force: [Real; 3],
    pub moment: [Real; 3],
}

/// The verdict on one pose: the check's own (`search::verify::Verdict`, serialised
/// as it is) with the pose's index and its quality measures.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseResult {
    /// Index in the request's `poses`.
    pub index: usize,
    #[serde(flatten)]
    pub verdict: Verdict,
    /// The quality measures of the contacts, when they are known.
    pub quality: Option<QualityOut>,
}

/// The answer: `results` in request order, with the count of each status.
pub fn respond(
    object: &str,
    hand: &str,
    frame: &Frame,
    load: &Load,
    quality: ConventionsOut,
    results: Vec<PoseResult>,
) -> PoseEvaluateResponse {
    let mut counts = BTreeMap::new();
    for r in &results {
        *counts.entry(r.verdict.status).or_insert(0) += 1;
    }
    PoseEvaluateResponse {
        object: object.to_owned(),
        hand: hand.to_owned(),
        pose_frame: pose_frame_out(frame),
        quality,
        wrench: WrenchOut {
            force: array(&load.force),
            moment: array(&load.couple),
        },
        results,
        counts,
        warnings: Vec::new(),
    }
}
