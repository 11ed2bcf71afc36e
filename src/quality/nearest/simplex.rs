//! The first simplex of the nearest-facet method.

use super::facet::{V6, dot, orthogonalise, sub};
use crate::force::Real;

/// A support point joins the simplex when farther than this from the span of those before
/// (the points scaled to a largest norm of 1), so that the first facets are well shaped.
const CLEAR: Real = 0.01;

/// 7 affinely independent points around the origin: the support points along minus the
/// points' mean and along plus and minus each axis, in that order, each taken when it is
/// [`CLEAR`] of the affine span of those taken before; any still missing are chosen greedily
/// farthest from that span. Support points in spread directions surround the origin, so
/// the first polytope already holds much of the ball that the answer is about, and fewer
/// points are added on the way (docs/quality.md). `None` when the points are flat.
pub(super) fn initial_simplex(pts: &[V6]) -> Option<[u16; 7]> {
    let n = pts.len() as Real;
    let mut minus_mean = [0.0; 6];
    for p in pts {
        for i in 0..6 {
            minus_mean[i] -= p[i] / n;
        }
    }
    let mut out = [0u16; 7];
    let mut taken = 0;
    let mut p0 = [0.0; 6];
    let mut basis = [[0.0; 6]; 6];
    for dir in 0..13 {
        if taken == 7 {
            break;
        }
        let mut d = [0.0; 6];
        if dir == 0 {
            d = minus_mean;
        } else {
            d[(dir - 1) / 2] = if dir % 2 == 1 { 1.0 } else { -1.0 };
        }
        let i = support(pts, &d)?;
        if taken == 0 {
            p0 = pts[i];
            out[0] = i as u16;
            taken = 1;
            continue;
        }
        let (q, r) = off_span(&pts[i], &p0, &basis[..taken - 1]);
        if r > CLEAR {
            basis[taken - 1] = q.map(|v| v / r);
            out[taken] = i as u16;
            taken += 1;
        }
    }
    if taken < 7 {
        let extent = pts
            .iter()
            .map(|p| off_span(p, &p0, &[]).1)
            .fold(0.0, Real::max);
        while taken < 7 {
            let (i, (q, r)) = pts
                .iter()
                .enumerate()
                .map(|(i, p)| (i, off_span(p, &p0, &basis[..taken - 1])))
                .max_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
            // The rank was checked, but the caller may not have: refuse a flat set here too.
            if !(r > 1e-9 * extent && r > 0.0) {
                return None;
            }
            basis[taken - 1] = q.map(|v| v / r);
            out[taken] = i as u16;
            taken += 1;
        }
    }
    Some(out)
}

/// The index of the point farthest along `d`.
fn support(pts: &[V6], d: &V6) -> Option<usize> {
    pts.iter()
        .enumerate()
        .map(|(i, p)| (i, dot(p, d)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// `p - p0` less its part in the span of the orthonormal `basis`, and its length.
fn off_span(p: &V6, p0: &V6, basis: &[V6]) -> (V6, Real) {
    let mut d = sub(p, p0);
    orthogonalise(&mut d, basis);
    let r = dot(&d, &d).sqrt();
    (d, r)
}
