//! The paper's LP: the equilibrating forces fixed, the largest interaction force
//! minimised (docs/method.md, "The optimal baseline (SOCP)").

use super::solver::{Rows, run};
use super::status::OptimalStatus;
use crate::force::interaction::{self, Rank};
use crate::force::{Real, Vec3};
use clarabel::solver::{NonnegativeConeT, ZeroConeT};

/// The paper's LP over `x = (F_1I … F_nI, t)`: minimise `t` subject to eq (16)
/// (projected on an orthonormal basis of span E, so no redundant rows),
/// `F_iI ≥ L_i` and `F_iI ≤ t`. Solved on bounds scaled to at most 1.
pub(super) fn solve_lp(e: &[Vec3], lower: &[Real]) -> (OptimalStatus, Option<Real>) {
    let n = e.len();
    let scale = lower.iter().fold(0.0, |a: Real, l| a.max(*l));
    if !(scale > 0.0) {
        // Every bound zero: F_I = 0 is optimal.
        return (OptimalStatus::Optimal, Some(0.0));
    }
    let basis: Vec<Vec3> = match interaction::rank(e) {
        Rank::One { dir } => vec![dir],
        Rank::Two { normal } => {
            let b1 = e[0] - normal * normal.dot(&e[0]);
            let b1 = b1.normalize();
            vec![b1, normal.cross(&b1)]
        }
        Rank::Three => vec![Vec3::x(), Vec3::y(), Vec3::z()],
    };
    let mut rows = Rows::new();
    for b in &basis {
        let entries: Vec<(usize, Real)> =
            e.iter().enumerate().map(|(i, ei)| (i, b.dot(ei))).collect();
        rows.push(&entries, 0.0);
    }
    for (i, l) in lower.iter().enumerate() {
        rows.push(&[(i, -1.0)], -l / scale);
    }
    for i in 0..n {
        rows.push(&[(i, 1.0), (n, -1.0)], 0.0);
    }
    let cones = [ZeroConeT(basis.len()), NonnegativeConeT(2 * n)];
    let mut q = vec![0.0; n + 1];
    q[n] = 1.0;
    let (status, sol) = run(n + 1, q, rows, &cones);
    (status, sol.map(|(v, _)| v * scale))
}
