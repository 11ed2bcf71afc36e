//! What one search is asked: the object, the load, the hand and the settings; and why
//! a search could not start.

use super::gripper::Gripper;
use super::load::Stability;
use super::params::{Hand, Settings};
use crate::force::Load;
use crate::object::PreparedObject;
use crate::quality::{QualityParams, RobustParams};
use crate::scene::Placed;

/// What to search.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    pub object: &'a PreparedObject,
    /// The wrench the fingers must supply (see `load::TaskLoad::supplied`).
    pub load: Load,
    /// Gravity's direction and the centre of mass (`TaskLoad::stability`), for the
    /// stability of two-contact grasps; `None` without gravity.
    pub stability: Option<Stability>,
    pub hand: &'a Hand,
    pub settings: &'a Settings,
    /// The hand model: with one, every result also gets a hand pose.
    pub gripper: Option<&'a Gripper>,
    /// How the quality measures are taken (docs/quality.md): with them every result
    /// carries its measures, and objectives `closure` and `both` rank by ε.
    pub quality: Option<&'a QualityParams>,
    /// Dex-Net's robust ε for every result, when asked for.
    pub robust: Option<&'a RobustParams>,
    /// The scene around the object, placed in its frame: with a hand model, poses that
    /// come within its clearance of an obstacle are refused.
    pub scene: Option<&'a Placed>,
}

/// Why a search could not start.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SearchError {
    /// The load has no force, so it has no wrench axis (Kumar & Waldron need one).
    #[error(
        "the load has no force, so its wrench axis is undefined; give gravity with a mass or a task force"
    )]
    NoLoadForce,
    /// The search was cancelled (its client hung up or its time ran out) before it
    /// finished.
    #[error("the search was cancelled before it finished")]
    Cancelled,
}
