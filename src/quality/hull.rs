//! The tolerances of the 6-D hull of the contact wrenches and its rank check (the hull
//! itself: `nearest/`, and `joggle.rs` when the points are in doubt).

use super::wrench::Wrench;
use crate::force::Real;
use nalgebra::{DMatrix, SVD};

/// Singular values of the centred wrenches below this fraction of the largest count as zero:
/// the set is then affinely degenerate (rank < 6) and has no 6-D hull.
pub const RANK_TOL: Real = 1e-9;
/// The origin counts as strictly inside when every facet is farther than this fraction of the
/// largest wrench norm.
pub const INSIDE_TOL: Real = 1e-10;

/// The affine rank of a point set: the number of singular values of the centred points above
/// [`RANK_TOL`] times the largest. `None` when the SVD does not converge (it is bounded, so a
/// badly scaled input cannot hang it).
pub fn affine_rank(points: &[Wrench]) -> Option<usize> {
    if points.len() < 2 {
        return Some(0);
    }
    let n = points.len() as Real;
    let mut mean = [0.0; 6];
    for p in points {
        for i in 0..6 {
            mean[i] += p[i] / n;
        }
    }
    // Scaled to at most 1 in magnitude: the rank is unchanged, and nothing overflows.
    let big = points
        .iter()
        .flat_map(|p| p.iter().zip(&mean).map(|(v, m)| (v - m).abs()))
        .fold(0.0, Real::max);
    if !(big > 0.0 && big.is_finite()) {
        return if big == 0.0 { Some(0) } else { None };
    }
    if surely_full_rank(points, &mean, big) {
        return Some(6);
    }
    let m = DMatrix::from_fn(points.len(), 6, |r, c| (points[r][c] - mean[c]) / big);
    let sv = SVD::try_new(m, false, false, Real::EPSILON, 1000)?.singular_values;
    let max = sv.iter().cloned().fold(0.0, Real::max);
    if !(max > 0.0) {
        return Some(0);
    }
    Some(sv.iter().filter(|&&s| s > RANK_TOL * max).count())
}

/// Whether the centred points `(p - mean) / big` certainly have affine rank 6, as the SVD
/// in [`affine_rank`] would count it: their 6x6 Gram matrix less `1e-12` times its trace
/// has a Cholesky factor. Then its smallest eigenvalue exceeds that less the rounding of
/// forming and factoring it (under 5e-14 of the trace), so the smallest singular value is
/// above 0.9e-6 of the largest, far above [`RANK_TOL`]. About 0.3 us where the SVD costs
/// 3.5 us; sets near the threshold still go to the SVD.
fn surely_full_rank(points: &[Wrench], mean: &[Real; 6], big: Real) -> bool {
    let mut g = [[0.0; 6]; 6];
    for p in points {
        let d: [Real; 6] = std::array::from_fn(|i| (p[i] - mean[i]) / big);
        for i in 0..6 {
            for j in 0..=i {
                g[i][j] += d[i] * d[j];
            }
        }
    }
    let tau = 1e-12 * (0..6).map(|i| g[i][i]).sum::<Real>();
    let mut l = [[0.0; 6]; 6];
    for j in 0..6 {
        let pivot = g[j][j] - tau - (0..j).map(|k| l[j][k] * l[j][k]).sum::<Real>();
        if !(pivot > 0.0) {
            return false;
        }
        l[j][j] = pivot.sqrt();
        for i in j + 1..6 {
            l[i][j] = (g[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<Real>()) / l[j][j];
        }
    }
    true
}
