//! Why a wrench set of affine rank below 6 has no hull: the reason named after the geometry.

use crate::force::{Contact, Real, Vec3};
use nalgebra::Matrix3;

/// Relative size below which a spread of contact positions counts as zero.
const GEOM_TOL: Real = 1e-9;

/// The affine rank (0 to 3) of the contact positions and, when it is 2, the plane's normal.
fn position_rank(contacts: &[Contact]) -> (usize, Option<Vec3>) {
    let n = contacts.len() as Real;
    let mean = contacts.iter().map(|c| c.position).sum::<Vec3>() / n;
    let extent = contacts
        .iter()
        .map(|c| (c.position - mean).norm())
        .fold(0.0, Real::max);
    if !(extent > 0.0) {
        return (0, None);
    }
    if !extent.is_finite() {
        return (3, None);
    }
    // Spreads relative to the extent; bounded iterations, so a badly scaled input cannot
    // hang the eigen-solver.
    let mut cov = Matrix3::<Real>::zeros();
    for c in contacts {
        let d = (c.position - mean) / extent;
        cov += d * d.transpose();
    }
    let Some(eig) = cov.try_symmetric_eigen(Real::EPSILON, 1000) else {
        return (3, None);
    };
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let spread = |i: usize| eig.eigenvalues[order[i]].max(0.0).sqrt();
    let rank = (0..3).filter(|&i| spread(i) > GEOM_TOL).count();
    let normal = (rank == 2).then(|| eig.eigenvectors.column(order[2]).into_owned());
    (rank, normal)
}

/// The reason for a degenerate (affine rank < 6) wrench set; `normals` are the contacts'
/// unit inward normals, `rank` the wrenches' affine rank.
pub fn reason(contacts: &[Contact], normals: &[Vec3], rank: usize) -> &'static str {
    if rank == 0 {
        return "a single edge";
    }
    if contacts.len() == 1 {
        return "a single contact";
    }
    let (prank, plane) = position_rank(contacts);
    if prank == 0 {
        return "coincident contacts";
    }
    if contacts.len() == 2 && contacts.iter().all(|c| c.model.gamma() == 0.0) {
        return "two point contacts";
    }
    if prank == 1 {
        return "collinear contacts";
    }
    if let Some(p) = plane
        && normals.iter().all(|n| n.dot(&p).abs() <= GEOM_TOL)
    {
        return "coplanar contacts";
    }
    "the wrenches span fewer than 6 dimensions"
}
