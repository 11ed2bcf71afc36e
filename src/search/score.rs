//! The separate scores of a grasp and the combined ranking score.
//!
//! Each score is returned on its own; the ranking uses their weighted mean after
//! mapping each to `[0, 1]` (1 best):
//!
//! | score | raw value | term in the ranking |
//! |---|---|---|
//! | friction margin | `mu − max_i tan φ_actual,i` | `clamp(margin / mu, 0, 1)` |
//! | axis offset | distance of the contact centroid from the wrench axis / grasp radius | `1 / (1 + offset)` |
//! | force ratio | largest finger force / load force | `1 / (1 + ratio)` |
//! | normal misalignment | largest angle between postulated and true normal | `cos(angle)` (0 past 90°) |
//!
//! `combined = Σ w_k term_k / Σ w_k`. Ties are broken by the candidate's index in
//! generation order, so the ranking is a total order.

use super::candidates::ContactSet;
use super::params::Weights;
use crate::force::{Evaluation, Real, Vec3, WrenchAxis};

/// The separate scores of one grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scores {
    /// Real mu minus the worst finger's actual tan φ on the true normals (>= 0 for a
    /// returned grasp).
    pub friction_margin: Real,
    /// Distance of the contact centroid from the wrench axis divided by the grasp radius
    /// (the RMS distance of the contacts from their centroid): 0 is the paper's
    /// symmetric grasp.
    pub axis_offset: Real,
    /// Largest finger force divided by the magnitude of the load force.
    pub force_ratio: Real,
    /// Largest angle between a postulated normal (from the centroid through the contact)
    /// and the mesh's true normal, degrees.
    pub normal_misalignment_deg: Real,
    /// Distance of the contact centroid from the wrench axis, metres.
    pub axis_distance: Real,
}

/// Computes the scores of a feasible candidate.
pub fn scores(set: &ContactSet, evaluation: &Evaluation, axis: &WrenchAxis, mu: Real) -> Scores {
    let n = set.len() as Real;
    let centroid = set.iter().fold(Vec3::zeros(), |s, c| s + c.position) / n;
    let radius = (set
        .iter()
        .map(|c| (c.position - centroid).norm_squared())
        .sum::<Real>()
        / n)
        .sqrt()
        .max(Real::MIN_POSITIVE);
    let from_axis = centroid - axis.point;
    let axis_distance = (from_axis - axis.direction * from_axis.dot(&axis.direction)).norm();
    let mut worst_cos: Real = 1.0;
    for c in set {
        let postulated = c.position - centroid;
        let len = postulated.norm();
        if len > 0.0 {
            worst_cos = worst_cos.min((postulated / len).dot(&c.normal).clamp(-1.0, 1.0));
        }
    }
    let worst_tan = evaluation
        .fingers()
        .iter()
        .map(|f| f.tan_phi_actual.unwrap_or(Real::MAX))
        .fold(0.0, Real::max);
    let load = axis.force.max(Real::MIN_POSITIVE);
    Scores {
        friction_margin: mu - worst_tan,
        axis_offset: axis_distance / radius,
        force_ratio: evaluation.max_finger_force / load,
        normal_misalignment_deg: worst_cos.acos().to_degrees(),
        axis_distance,
    }
}

/// The combined ranking score in `[0, 1]` (module docs).
pub fn combined(s: &Scores, weights: &Weights, mu: Real) -> Real {
    let terms = [
        (weights.friction, (s.friction_margin / mu).clamp(0.0, 1.0)),
        (weights.symmetry, 1.0 / (1.0 + s.axis_offset)),
        (weights.force, 1.0 / (1.0 + s.force_ratio)),
        (
            weights.alignment,
            s.normal_misalignment_deg.to_radians().cos().max(0.0),
        ),
    ];
    let total: Real = terms.iter().map(|(w, _)| w).sum();
    if total <= 0.0 {
        return 0.0;
    }
    terms.iter().map(|(w, t)| w * t).sum::<Real>() / total
}
