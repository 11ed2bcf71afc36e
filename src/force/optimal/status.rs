//! How a baseline's solve ended, as clarabel's status maps to it.

use clarabel::solver::SolverStatus;

/// How a baseline's solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimalStatus {
    /// Solved to the solver's tolerances.
    Optimal,
    /// Solved to the solver's reduced tolerances.
    AlmostOptimal,
    /// No forces within the cones supply the load.
    Infeasible,
    /// The solver stopped without an answer.
    Failed,
    /// Not solved (an ill-posed evaluation).
    Skipped,
    /// Not asked for: a caller's answer for a grasp it did not solve (`solve` never
    /// returns it).
    NotRequested,
}

/// The status clarabel's `s` means.
pub(super) fn status_name(s: SolverStatus) -> OptimalStatus {
    match s {
        SolverStatus::Solved => OptimalStatus::Optimal,
        SolverStatus::AlmostSolved => OptimalStatus::AlmostOptimal,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            OptimalStatus::Infeasible
        }
        _ => OptimalStatus::Failed,
    }
}
