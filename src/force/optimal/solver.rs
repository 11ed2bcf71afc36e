//! The clarabel plumbing the LP and the SOCP share: a triplet builder for the
//! constraint matrix, and one solve with its status.

use super::status::{OptimalStatus, status_name};
use crate::force::Real;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Triplet builder for clarabel's `A` (row-major appends, no duplicates).
pub(super) struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<Real>,
    b: Vec<Real>,
}

impl Rows {
    pub(super) fn new() -> Self {
        Rows {
            i: vec![],
            j: vec![],
            v: vec![],
            b: vec![],
        }
    }
    /// Appends the row `Σ coef · x_col`, right-hand side `rhs` (clarabel: `s = b − A x`).
    pub(super) fn push(&mut self, entries: &[(usize, Real)], rhs: Real) {
        let row = self.b.len();
        for &(col, val) in entries {
            if val != 0.0 {
                self.i.push(row);
                self.j.push(col);
                self.v.push(val);
            }
        }
        self.b.push(rhs);
    }
}

/// Solves `min qᵀx` subject to `b − A x` in `cones` (`A`, `b` from `rows`): the status,
/// and the optimum with its `x` when solved.
pub(super) fn run(
    nvar: usize,
    q: Vec<Real>,
    rows: Rows,
    cones: &[SupportedConeT<Real>],
) -> (OptimalStatus, Option<(Real, Vec<Real>)>) {
    let p = CscMatrix::<Real>::zeros((nvar, nvar));
    let a = CscMatrix::new_from_triplets(rows.b.len(), nvar, rows.i, rows.j, rows.v);
    let Ok(settings) = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
    else {
        return (OptimalStatus::Failed, None);
    };
    let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &rows.b, cones, settings) else {
        return (OptimalStatus::Failed, None);
    };
    solver.solve();
    let st = solver.solution.status;
    let name = status_name(st);
    if matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved)
        && solver.solution.x.iter().all(|x| x.is_finite())
    {
        (
            name,
            Some((solver.solution.obj_val, solver.solution.x.clone())),
        )
    } else {
        (name, None)
    }
}
