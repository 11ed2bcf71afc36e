//! What one search answers: the ranked grasps, the wrench axis, the counts and the hint.

use super::assess::Assessed;
use super::candidates::ContactSet;
use super::constraints::Rejections;
use super::gripper::HandPlan;
use super::params::{MAX_FINGERS, Strategy};
use crate::force::optimal::Optimal;
use crate::force::{Real, WrenchAxis};
use crate::quality::Measures;
use arrayvec::ArrayVec;
use serde::Serialize;
use std::time::Duration;

/// One ranked grasp.
#[derive(Clone, Debug)]
pub struct Grasp {
    /// 1 for the best.
    pub rank: usize,
    pub contacts: ContactSet,
    pub assessed: Assessed,
    pub strategy: Strategy,
    pub refined: bool,
    /// The SOCP optimum on the true cones, when `settings.optimal`.
    pub optimal: Option<Optimal>,
    /// The hand pose (object frame), when the problem has a hand model.
    pub plan: Option<HandPlan>,
    /// Force closure, ε, volume, the GraspNet score (and the robust ε), when the
    /// problem has quality parameters.
    pub measures: Option<Measures>,
    /// How far the hand at its pre-grasp opening stays from the scene, when the
    /// problem has a scene and a hand model.
    pub scene: Option<SceneClearance>,
    /// Each contact's torsion length as the force core took it (m; 0 for a point): a
    /// closed jaw's soft pads twist with their patches'.
    pub gammas: ArrayVec<Real, MAX_FINGERS>,
}

/// The hand's distance to the scene (`results[i].scene`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneClearance {
    /// The least distance from the hand at its pre-grasp opening to an obstacle (m).
    pub min_distance: f64,
    /// That obstacle's name (or `obstacles/i`, `objects/j` when it has none).
    pub nearest: String,
}

/// Counts of one search, as the answer's `stats` gives them.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Candidates asked for.
    pub candidates: u64,
    /// Contact sets placed on the surface.
    pub generated: u64,
    /// Candidates whose generator found no set (a ray missed, no opposing face).
    pub generation_failed: u64,
    /// Candidates the force core evaluated (those past the geometric checks).
    pub evaluated: u64,
    /// Candidates that passed every contact and force constraint and `min_score`.
    pub feasible: u64,
    /// Feasible candidates the pose stage planned a hand pose for: best first, until
    /// the best list was full (planning the others would not change the answer).
    /// Its refusals are counted in `rejected` (`approach`, `workspace`, `reach`,
    /// `collision`, `keep_out`). 0 without a hand model.
    pub posed: u64,
    /// Rejected candidates by reason, in the order they are checked.
    pub rejected: Rejections,
    /// Generated sets per strategy: uniform, antipodal, axis (on the wire, an object
    /// with those keys).
    #[serde(serialize_with = "by_strategy")]
    pub by_strategy: [u64; 3],
    /// Results whose contacts the local refinement moved.
    pub refined: u64,
    /// With a scene: every obstacle and the hand poses it refused (each refusal is
    /// counted once, at the obstacle the check met first). Absent without a scene.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub by_obstacle: Vec<ObstacleRefusals>,
    /// Wall time (on the wire `elapsed_ms`, milliseconds): the one field that differs
    /// between runs of the same request.
    #[serde(rename = "elapsed_ms", serialize_with = "milliseconds")]
    pub elapsed: Duration,
}

/// One obstacle's share of a scene's refusals (`stats.by_obstacle[i]`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObstacleRefusals {
    /// Its name, else its place (`obstacles/2`, `objects/0`).
    pub obstacle: String,
    /// Hand poses it refused (`scene_collision`, `approach_blocked`, `retreat_blocked`).
    pub refused: u64,
}

/// A finished search.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub axis: WrenchAxis,
    pub grasps: Vec<Grasp>,
    pub stats: Stats,
    /// What to relax, when no grasp survived.
    pub hint: Option<String>,
}

/// `by_strategy` as `{"uniform": …, "antipodal": …, "axis": …}`.
fn by_strategy<S: serde::Serializer>(counts: &[u64; 3], serializer: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeStruct;
    let mut out = serializer.serialize_struct("ByStrategy", 3)?;
    out.serialize_field("uniform", &counts[0])?;
    out.serialize_field("antipodal", &counts[1])?;
    out.serialize_field("axis", &counts[2])?;
    out.end()
}

/// A duration in milliseconds.
fn milliseconds<S: serde::Serializer>(d: &Duration, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_f64(d.as_secs_f64() * 1e3)
}
