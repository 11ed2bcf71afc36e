//! The separate scores of a grasp and the combined ranking score.
//!
//! Each score is returned on its own; the ranking uses their weighted mean after
//! mapping each to `[0, 1]` (1 best):
//!
//! | score | raw value | term in the ranking |
//! |---|---|---|
//! | friction margin | `min_i mu (1 − friction use_i)`, `mu − max_i tan φ_actual,i` for point contacts | `clamp(margin / mu, 0, 1)` |
//! | axis offset | distance of the contact centroid from the wrench axis / grasp radius | `1 / (1 + offset)` |
//! | force ratio | largest finger force / load force | `1 / (1 + ratio)` |
//! | normal misalignment | largest angle between postulated and true normal | `cos(angle)` (0 past 90°) |
//! | stability (two contacts under gravity) | height `h` of the centre of mass above the contacts' line, along −gravity | `(1 − tanh(h / r)) / 2`, `r` half the contacts' distance |
//! | quality (objective `both`, for the finalists) | Ferrari-Canny ε | `min(ε, 1)` |
//!
//! A term that does not apply (stability for three or more contacts or without gravity;
//! quality before it is computed) is left out of the weighted mean.
//! `combined = Σ w_k term_k / Σ w_k`. Ties are broken by the candidate's index in
//! generation order, so the ranking is a total order.

use super::candidates::ContactSet;
use super::load::Stability;
use super::params::Weights;
use crate::force::{Evaluation, Real, Vec3, WrenchAxis, friction};

/// The separate scores of one grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scores {
    /// The worst finger's friction to spare, `mu (1 − friction use)` (real mu minus the
    /// worst actual tan φ for point contacts; >= 0 for a returned grasp).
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
    /// Two contacts under gravity: how far the centre of mass sits above the line
    /// through them, along −gravity (m; negative: it hangs below). Above the line the
    /// grasp is an inverted pendulum about it.
    pub com_above_contact_line: Option<Real>,
    /// The stability term of the ranking (module docs), with `com_above_contact_line`.
    pub stability: Option<Real>,
    /// Ferrari-Canny ε, once computed (the finalists of objective `both`).
    pub epsilon: Option<Real>,
    /// The share of perturbed hand poses that still hold, once computed (a jaw's
    /// finalists, `search.robustness`).
    pub robustness: Option<Real>,
}

/// The height of `stability.com` above the line through two contacts, along −gravity
/// (m): 0 when the line is vertical (no pendulum about it).
pub fn com_above_line(a: &Vec3, b: &Vec3, stability: &Stability) -> Option<Real> {
    let u = (b - a).try_normalize(0.0)?;
    let off = stability.com - a;
    let perpendicular = off - u * off.dot(&u);
    Some(-perpendicular.dot(&stability.down))
}

/// Computes the scores of a feasible candidate: `mu` is the hand's, `gammas` each
/// contact's torsion length (0 for a point), `stability` the gravity inputs (none
/// without gravity).
pub fn scores(
    set: &ContactSet,
    evaluation: &Evaluation,
    axis: &WrenchAxis,
    mu: Real,
    gammas: &[Real],
    stability: Option<&Stability>,
) -> Scores {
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
    // `min_i (mu − tan φ_i)` equals `mu − max_i tan φ_i` exactly (subtraction rounds
    // monotonically), so point-contact margins are what they always were.
    let friction_margin = evaluation
        .fingers()
        .iter()
        .zip(gammas)
        .map(|(f, &gamma)| {
            friction::grip(f.tan_phi_actual, f.normal_force, f.torsion, mu, gamma)
                .margin
                .unwrap_or(-Real::MAX)
        })
        .fold(Real::INFINITY, Real::min);
    let com_above_contact_line = match (set.len(), stability) {
        (2, Some(s)) => com_above_line(&set[0].position, &set[1].position, s),
        _ => None,
    };
    let load = axis.force.max(Real::MIN_POSITIVE);
    Scores {
        friction_margin,
        axis_offset: axis_distance / radius,
        force_ratio: evaluation.max_finger_force / load,
        normal_misalignment_deg: worst_cos.acos().to_degrees(),
        axis_distance,
        com_above_contact_line,
        // 1/2 with the centre of mass on the line, towards 1 below it and 0 above, over
        // half the contacts' distance (`radius` for two contacts).
        stability: com_above_contact_line.map(|h| 0.5 * (1.0 - (h / radius).tanh())),
        epsilon: None,
        robustness: None,
    }
}

/// The combined ranking score in `[0, 1]` (module docs).
pub fn combined(s: &Scores, weights: &Weights, mu: Real) -> Real {
    let terms = [
        (
            weights.friction,
            Some((s.friction_margin / mu).clamp(0.0, 1.0)),
        ),
        (weights.symmetry, Some(1.0 / (1.0 + s.axis_offset))),
        (weights.force, Some(1.0 / (1.0 + s.force_ratio))),
        (
            weights.alignment,
            Some(s.normal_misalignment_deg.to_radians().cos().max(0.0)),
        ),
        (weights.stability, s.stability),
        (weights.quality, s.epsilon.map(|e| e.min(1.0))),
        (weights.robustness, s.robustness),
    ];
    let (mut total, mut sum) = (0.0, 0.0);
    for (w, term) in terms {
        if let Some(t) = term {
            total += w;
            sum += w * t;
        }
    }
    if total <= 0.0 {
        return 0.0;
    }
    sum / total
}
