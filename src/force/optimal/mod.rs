//! Optimal baselines (beyond the paper; docs/method.md, "The optimal baseline (SOCP)"),
//! solved with clarabel:
//!
//! - the paper's LP: equilibrating forces fixed, minimise `max_i F_iI` subject to
//!   eq (16) `E F_I = 0` and eq (20) `F_iI ≥ L_i`;
//! - the SOCP over friction cones: variables `F_i`, the full equilibrium,
//!   `|(I − n_i n_iᵀ) F_i| ≤ mu_i (−n_i · F_i)` with the design `mu_i = mu / safety`,
//!   minimising `max_i |F_i|` (and, separately, `Σ_i −n_i · F_i`). True normals where
//!   the contacts have them, postulated `e_i` elsewhere (`normals_source` says which).
//!   A soft contact adds a torsion `tau_i` about its normal to the moment balance, and
//!   its cone becomes `|(F_t / mu_i, tau_i / gamma_i)| ≤ −n_i · F_i` (design gamma
//!   `gamma / safety`), the second-order cone of its limit (docs/contact-models.md).
//!
//! These allocate (clarabel's sparse matrices): they are yardsticks, not the hot path.
//! This file gathers them for one contact set; the LP is in `lp.rs`, the SOCP in
//! `socp.rs`, the clarabel plumbing both share in `solver.rs`.

mod lp;
mod socp;
mod solver;
mod status;

pub use socp::{Objective, socp};
pub use status::OptimalStatus;

use super::{Contact, Evaluation, Load, Options, Real, Status, Vec3, frame};
use lp::solve_lp;
use socp::Socp;

/// Which normals the SOCP's friction cones were built on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeNormals {
    /// Every contact's true normal.
    True,
    /// No contact had one: the postulated `e_i`.
    Postulated,
    /// Some of each.
    Mixed,
}

/// Optimal baselines for one contact set.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimal {
    /// The LP optimum `min max_i F_iI`, newtons.
    pub lp_max_interaction: Option<Real>,
    /// The min-max SOCP optimum `min max_i |F_i|`, newtons.
    pub socp_max_finger_force: Option<Real>,
    /// The min-sum SOCP optimum `min Σ_i F_in`, newtons.
    pub socp_sum_normal: Option<Real>,
    /// How the min-max SOCP ended.
    pub socp_status: OptimalStatus,
    /// Optimal finger forces of the min-max SOCP, when solved.
    pub socp_forces: Option<Vec<Vec3>>,
    /// The optimal torsions about the normals (N·m, 0 for point contacts), when solved.
    pub socp_torsions: Option<Vec<Real>>,
    /// How the LP ended.
    pub lp_status: OptimalStatus,
    /// Which normals the SOCP cones used.
    pub normals_source: ConeNormals,
    /// Sub-optimal `max_finger_force` over the SOCP optimum (>= 1 when the sub-optimal
    /// forces lie in the same cones).
    pub finger_force_ratio: Option<Real>,
    /// Sub-optimal `max_interaction` over the LP optimum (>= 1; 1 when `n − k = 1`).
    pub interaction_ratio: Option<Real>,
}

/// Solves the LP and SOCP baselines for the problem `evaluation` came from. An
/// ill-posed evaluation is not solved (`"skipped"`).
pub fn solve(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    evaluation: &Evaluation,
) -> Optimal {
    let normals_source = normals_source(contacts);
    let mut out = Optimal {
        lp_max_interaction: None,
        socp_max_finger_force: None,
        socp_sum_normal: None,
        socp_status: OptimalStatus::Skipped,
        socp_forces: None,
        socp_torsions: None,
        lp_status: OptimalStatus::Skipped,
        normals_source,
        finger_force_ratio: None,
        interaction_ratio: None,
    };
    if evaluation.status == Status::IllPosed || evaluation.fingers.len() != contacts.len() {
        return out;
    }
    let centroid = frame::centroid(contacts.iter().map(|c| c.position));
    let e: Vec<Vec3> = contacts
        .iter()
        .map(|c| (c.position - centroid).normalize())
        .collect();

    let lower: Vec<Real> = evaluation.fingers.iter().map(|f| f.lower_bound).collect();
    let (lp_status, lp) = solve_lp(&e, &lower);
    out.lp_status = lp_status;
    out.lp_max_interaction = lp;
    out.interaction_ratio = ratio(evaluation.max_interaction, lp);

    let problem = Socp::new(contacts, load, options);
    let (status, minmax) = problem.solve(Objective::MaxForce);
    out.socp_status = status;
    if let Some(solution) = minmax {
        out.socp_max_finger_force = Some(solution.value);
        out.finger_force_ratio = ratio(evaluation.max_finger_force, Some(solution.value));
        out.socp_forces = Some(solution.forces);
        out.socp_torsions = Some(solution.torsions);
    }
    out.socp_sum_normal = problem.solve(Objective::SumNormal).1.map(|s| s.value);
    out
}

fn ratio(num: Real, den: Option<Real>) -> Option<Real> {
    den.filter(|d| *d > 1e-12 * num.abs().max(1e-300))
        .map(|d| num / d)
        .filter(|r| r.is_finite())
}

fn normals_source(contacts: &[Contact]) -> ConeNormals {
    let known = contacts.iter().filter(|c| c.normal.is_some()).count();
    match known {
        0 => ConeNormals::Postulated,
        k if k == contacts.len() => ConeNormals::True,
        _ => ConeNormals::Mixed,
    }
}
