//! Hard constraints on a candidate, and the count of rejections by reason.
//!
//! A candidate is counted under the first constraint it fails, in the order of
//! [`Rejection::ALL`]: the cheap geometric checks first, then the force solution, then
//! friction at the real mu, then the finger-force limit, then `min_score`, then (with
//! a hand model) the pose stage of [`super::gripper`].

use super::candidates::ContactSet;
use super::params::Hand;
use crate::force::{ContactModel, Evaluation, Real, Status};

/// Why a candidate was rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// A contact lies in a keep-out half-space (e.g. the table).
    KeepOut,
    /// Two contacts are closer than `hand.min_spacing`.
    TooClose,
    /// Two contacts are farther apart than `hand.max_span`.
    TooWide,
    /// The contacts' span is outside the hand model's `[min_aperture, max_aperture]`.
    Aperture,
    /// The force problem is undefined for these contacts (coincident contacts, a contact
    /// at the centroid).
    IllPosed,
    /// The contacts cannot resist the load (collinear under a moment about their line...).
    Infeasible,
    /// No interaction forces meet the friction bounds (the `paper` variant only).
    InteractionFailed,
    /// Some finger's actual tan φ, on the mesh's true normal, exceeds the real mu.
    Slips,
    /// Some finger must push harder than `hand.max_finger_force`.
    ForceLimit,
    /// Two point contacts under gravity with the centre of mass above their line: the
    /// grasp only balances, an inverted pendulum about that line.
    Unstable,
    /// Objective `closure`: the contacts cannot resist every wrench (ε = 0).
    NotForceClosure,
    /// The combined score is below `filters.min_score`.
    MinScore,
    /// No hand pose approaches from inside `filters.approach_cone`.
    Approach,
    /// The hand pose's origin lies outside `filters.workspace`.
    Workspace,
    /// A contact lies outside every fingertip's workspace (multi-finger hands).
    Reach,
    /// Every hand pose tried interpenetrates the object (or enters a keep-out region).
    Collision,
    /// Every hand pose tried comes, at its pre-grasp opening, within the scene's
    /// clearance of an obstacle.
    SceneCollision,
    /// The straight pre-grasp approach of every pose tried passes an obstacle.
    ApproachBlocked,
    /// The retreat with the object held of every pose tried runs into an obstacle.
    RetreatBlocked,
    /// Where the jaw closes, a pad has less than `hand.min_pad_overlap` of itself over
    /// the object: it sits on an edge.
    EdgeContact,
    /// On an object seen by a camera, under `search.contacts_on = observed`: a contact
    /// lies on surface the reconstruction inferred, not on what the points saw.
    InferredSurface,
}

/// A refusal of the pose stage: the reason and, for the scene's reasons, the obstacle
/// (its index in the scene) that caused it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// Why.
    pub reason: Rejection,
    /// Which obstacle, for `scene_collision`, `approach_blocked`, `retreat_blocked`.
    pub obstacle: Option<usize>,
}

impl From<Rejection> for Refusal {
    fn from(reason: Rejection) -> Refusal {
        Refusal {
            reason,
            obstacle: None,
        }
    }
}

impl Rejection {
    /// Every reason, in the order a candidate is checked.
    pub const ALL: [Rejection; 21] = [
        Rejection::KeepOut,
        Rejection::TooClose,
        Rejection::TooWide,
        Rejection::Aperture,
        Rejection::IllPosed,
        Rejection::Infeasible,
        Rejection::InteractionFailed,
        Rejection::Slips,
        Rejection::ForceLimit,
        Rejection::Unstable,
        Rejection::NotForceClosure,
        Rejection::MinScore,
        Rejection::Approach,
        Rejection::Workspace,
        Rejection::Reach,
        Rejection::Collision,
        Rejection::SceneCollision,
        Rejection::ApproachBlocked,
        Rejection::RetreatBlocked,
        Rejection::EdgeContact,
        Rejection::InferredSurface,
    ];

    /// The wire name, a key of `stats.rejected`.
    pub fn as_str(self) -> &'static str {
        match self {
            Rejection::KeepOut => "keep_out",
            Rejection::TooClose => "too_close",
            Rejection::TooWide => "too_wide",
            Rejection::Aperture => "aperture",
            Rejection::IllPosed => "ill_posed",
            Rejection::Infeasible => "infeasible",
            Rejection::InteractionFailed => "interaction_failed",
            Rejection::Slips => "slips",
            Rejection::ForceLimit => "force_limit",
            Rejection::Unstable => "unstable",
            Rejection::NotForceClosure => "not_force_closure",
            Rejection::MinScore => "min_score",
            Rejection::Approach => "approach",
            Rejection::Workspace => "workspace",
            Rejection::Reach => "reach",
            Rejection::Collision => "collision",
            Rejection::SceneCollision => "scene_collision",
            Rejection::ApproachBlocked => "approach_blocked",
            Rejection::RetreatBlocked => "retreat_blocked",
            Rejection::EdgeContact => "edge_contact",
            Rejection::InferredSurface => "inferred_surface",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Rejections by reason, with the nearest miss of each (what the hint quotes).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rejections {
    counts: [u64; Rejection::ALL.len()],
    /// Scene refusals by obstacle index (grown on the first one: no allocation without
    /// a scene).
    pub by_obstacle: Vec<u64>,
    /// Smallest span among `too_wide` rejections, metres.
    pub narrowest_span: Option<Real>,
    /// Largest closest-pair distance among `too_close` rejections, metres.
    pub widest_spacing: Option<Real>,
    /// Smallest worst-finger actual tan φ among `slips` rejections: the mu the best of them needed.
    pub least_mu_needed: Option<Real>,
    /// Smallest largest finger force among `force_limit` rejections, newtons.
    pub least_force_needed: Option<Real>,
    /// Smallest span among `aperture` rejections wider than the hand opens, metres.
    pub narrowest_over_aperture: Option<Real>,
    /// Largest span among `aperture` rejections narrower than the hand closes, metres.
    pub widest_under_aperture: Option<Real>,
    /// Best combined score among `min_score` rejections.
    pub best_score_below: Option<Real>,
}

/// On the wire (`stats.rejected`): each reason's [`Rejection::as_str`] and its count,
/// in the order of [`Rejection::ALL`]; the nearest misses are the hint's, not listed.
impl serde::Serialize for Rejections {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(Rejection::ALL.len()))?;
        for reason in Rejection::ALL {
            // Only cloud objects have inferred surface: listed when it refused one.
            if reason == Rejection::InferredSurface && self.count(reason) == 0 {
                continue;
            }
            map.serialize_entry(reason.as_str(), &self.count(reason))?;
        }
        map.end()
    }
}

fn keep_min(slot: &mut Option<Real>, v: Real) {
    *slot = Some(slot.map_or(v, |s| s.min(v)));
}

fn keep_max(slot: &mut Option<Real>, v: Real) {
    *slot = Some(slot.map_or(v, |s| s.max(v)));
}

impl Rejections {
    /// Count for `reason`.
    pub fn count(&self, reason: Rejection) -> u64 {
        self.counts[reason.index()]
    }

    /// All rejections.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// Counts `reason` once.
    pub fn add(&mut self, reason: Rejection) {
        self.counts[reason.index()] += 1;
    }

    /// Counts a refusal of the pose stage, and its obstacle.
    pub fn refuse(&mut self, refusal: &Refusal) {
        self.add(refusal.reason);
        if let Some(o) = refusal.obstacle {
            if self.by_obstacle.len() <= o {
                self.by_obstacle.resize(o + 1, 0);
            }
            self.by_obstacle[o] += 1;
        }
    }

    /// The obstacle that refused the most poses and how many (the lowest index on a tie).
    pub fn most_blocking(&self) -> Option<(usize, u64)> {
        self.by_obstacle
            .iter()
            .enumerate()
            .filter(|(_, c)| **c > 0)
            .fold(None, |best: Option<(usize, u64)>, (i, &c)| match best {
                Some((_, b)) if b >= c => best,
                _ => Some((i, c)),
            })
    }

    /// Adds `other`'s counts and nearest misses to these.
    pub fn merge(&mut self, other: &Rejections) {
        for (a, b) in self.counts.iter_mut().zip(other.counts) {
            *a += b;
        }
        if self.by_obstacle.len() < other.by_obstacle.len() {
            self.by_obstacle.resize(other.by_obstacle.len(), 0);
        }
        for (a, b) in self.by_obstacle.iter_mut().zip(&other.by_obstacle) {
            *a += b;
        }
        if let Some(v) = other.narrowest_span {
            keep_min(&mut self.narrowest_span, v);
        }
        if let Some(v) = other.widest_spacing {
            keep_max(&mut self.widest_spacing, v);
        }
        if let Some(v) = other.least_mu_needed {
            keep_min(&mut self.least_mu_needed, v);
        }
        if let Some(v) = other.least_force_needed {
            keep_min(&mut self.least_force_needed, v);
        }
        if let Some(v) = other.narrowest_over_aperture {
            keep_min(&mut self.narrowest_over_aperture, v);
        }
        if let Some(v) = other.widest_under_aperture {
            keep_max(&mut self.widest_under_aperture, v);
        }
        if let Some(v) = other.best_score_below {
            keep_max(&mut self.best_score_below, v);
        }
    }

    /// Counts a `min_score` rejection of a candidate scoring `score`.
    pub fn below_min_score(&mut self, score: Real) {
        self.add(Rejection::MinScore);
        keep_max(&mut self.best_score_below, score);
    }

    /// Checks the geometric constraints (keep-out, spacing, span) and records a
    /// rejection; `true` when the candidate passes.
    pub fn check_geometry(&mut self, set: &ContactSet, hand: &Hand) -> bool {
        if set
            .iter()
            .any(|c| hand.keep_out.iter().any(|h| h.contains(&c.position)))
        {
            self.add(Rejection::KeepOut);
            return false;
        }
        let (closest, widest) = pair_extremes(set);
        if closest < hand.min_spacing {
            self.add(Rejection::TooClose);
            keep_max(&mut self.widest_spacing, closest);
            return false;
        }
        if let Some(span) = hand.max_span
            && widest > span
        {
            self.add(Rejection::TooWide);
            keep_min(&mut self.narrowest_span, widest);
            return false;
        }
        if let Some((lo, hi)) = hand.aperture
            && !(lo..=hi).contains(&widest)
        {
            self.add(Rejection::Aperture);
            if widest > hi {
                keep_min(&mut self.narrowest_over_aperture, widest);
            } else {
                keep_max(&mut self.widest_under_aperture, widest);
            }
            return false;
        }
        true
    }

    /// Checks the force solution: its status, friction at the real mu on the true
    /// normals, and the finger-force limit; records a rejection; `true` when it passes.
    pub fn check_forces(&mut self, evaluation: &Evaluation, hand: &Hand) -> bool {
        let reason = match evaluation.status {
            Status::Ok => None,
            Status::IllPosed => Some(Rejection::IllPosed),
            Status::Infeasible => Some(Rejection::Infeasible),
            Status::InteractionFailed => Some(Rejection::InteractionFailed),
        };
        if let Some(reason) = reason {
            self.add(reason);
            return false;
        }
        if let Some(needed) = worst_slipping_tan_phi(evaluation) {
            self.add(Rejection::Slips);
            if needed.is_finite() {
                keep_min(&mut self.least_mu_needed, needed);
            }
            return false;
        }
        if let Some(limit) = hand.max_finger_force
            && evaluation.max_finger_force > limit
        {
            self.add(Rejection::ForceLimit);
            keep_min(&mut self.least_force_needed, evaluation.max_finger_force);
            return false;
        }
        true
    }
}

/// A two-point-contact grasp whose centre of mass sits more than this above the
/// contacts' line (m, along −gravity) is `unstable`: it balances on the line and falls
/// at the slightest disturbance (nothing resists a rotation about the line).
pub const UNSTABLE_HEIGHT: Real = 1e-4;

/// Whether a grasp only balances: point contacts (no torsion to resist rotation about
/// the line) with the centre of mass above the line by more than [`UNSTABLE_HEIGHT`].
pub fn balances_only(contact: &ContactModel, com_above_contact_line: Option<Real>) -> bool {
    contact.gamma() == 0.0 && com_above_contact_line.is_some_and(|h| h > UNSTABLE_HEIGHT)
}

/// `Some(worst tan φ)` when a finger slips (the force core's verdict on the true
/// normal, `force::friction::grip`; infinite when a finger has no compressive normal
/// force), `None` when every finger holds. For point contacts the worst tan φ is the
/// mu the candidate needed.
fn worst_slipping_tan_phi(evaluation: &Evaluation) -> Option<Real> {
    let mut worst: Real = 0.0;
    let mut slips = false;
    for f in evaluation.fingers() {
        match f.tan_phi_actual {
            Some(t) => {
                worst = worst.max(t);
                slips |= f.slips != Some(false);
            }
            None => return Some(Real::INFINITY),
        }
    }
    slips.then_some(worst)
}

/// The smallest and the largest distance between two contacts of `set`.
pub fn pair_extremes(set: &ContactSet) -> (Real, Real) {
    let mut closest = Real::INFINITY;
    let mut widest: Real = 0.0;
    for i in 0..set.len() {
        for j in i + 1..set.len() {
            let d = (set[i].position - set[j].position).norm();
            closest = closest.min(d);
            widest = widest.max(d);
        }
    }
    (closest, widest)
}
