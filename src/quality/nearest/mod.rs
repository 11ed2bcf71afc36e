//! The distance from the origin to the boundary of the convex hull of a point set in 6-D,
//! without building the whole hull: an Expanding Polytope Algorithm (EPA) that refines only
//! the facets nearest the origin (docs/quality.md, "Epsilon without the hull").
//!
//! The polytope starts as a simplex of 7 affinely independent points and grows by the
//! beneath-beyond step: take the facet whose plane is nearest the origin (signed, so a facet
//! with the origin beyond it comes first), find the point farthest along its normal, and if
//! that point is beyond the plane replace every facet it sees by the cone from it over the
//! horizon. When no point is beyond the nearest facet, that facet's plane supports the whole
//! set, and because every other facet of the (inner) polytope is at least as far, its signed
//! distance is the exact answer (see [`origin_to_boundary`]).
//!
//! Anything doubtful (a nearly flat facet, a broken horizon, no progress) answers `Err`, and
//! the caller runs it again on the points joggled (`quality::joggle`), so no answer is a guess.
//!
//! The parts: the first simplex (support points around the origin, `simplex.rs`); the
//! planes, from points or from the pencil at a ridge with a residual bound (`facet.rs`);
//! the facets, the walk to the ones a new point sees and the cone over their horizon
//! (`polytope.rs`); the pairing of the cone's new ridges (`ridges.rs`). The nearest live
//! facet comes from a binary heap of offsets (dead facets are dropped as they surface), and
//! the buffers live in a per-thread scratch, so only the live part of the polytope is
//! touched and a warm call allocates nothing.

mod facet;
mod full;
mod polytope;
mod ridges;
mod simplex;
mod start;

pub use full::hull_volume;

use super::hull::INSIDE_TOL;
use super::wrench::Wrench;
use crate::force::Real;
use facet::{PLANE_TOL, make_facet};
use start::{Scratch, order_key, start, support, with_scratch};
use std::cmp::Reverse;

/// Why [`origin_to_boundary`] gives no answer for an origin within its boundary band.
pub const NEAR_BOUNDARY: &str = "the origin is near the boundary";

/// Where the origin is, decided without the whole hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Nearest {
    /// Strictly inside (by more than twice [`INSIDE_TOL`] of the largest point norm):
    /// `epsilon` is the distance to the nearest facet plane of the hull.
    Inside { epsilon: Real },
    /// Outside (by more than twice [`INSIDE_TOL`]): some facet plane of the hull separates it.
    Outside,
}

/// Where the origin is relative to the convex hull of `points` in 6-D, and its distance to
/// the nearest facet plane when strictly inside.
///
/// Exact for a polytope: the inner polytope `P` (vertices among the points) lies in the hull,
/// so when the origin is inside `P` its distance to the hull's boundary is at least its
/// distance to `P`'s nearest facet plane; when that facet's plane also supports every point,
/// it is a facet plane of the hull and the two distances are equal. `Err` (with why) when
/// the method cannot vouch for its answer: the caller then joggles the points
/// (`quality::joggle`). An origin within twice [`INSIDE_TOL`] of the boundary answers
/// [`NEAR_BOUNDARY`]: it is on the boundary, not in force closure. Never panics.
pub fn origin_to_boundary(points: &[Wrench]) -> Result<Nearest, &'static str> {
    with_scratch(|s| expand(s, points))
}

fn expand(sc: &mut Scratch, points: &[Wrench]) -> Result<Nearest, &'static str> {
    let (scale, inner) = start(sc, points)?;
    let Scratch {
        pts,
        used,
        poly,
        heap,
    } = sc;
    // Every step adds an unused point, so this many steps cannot be exceeded.
    for step in 1..=pts.len() as u32 + 1 {
        // The nearest live facet; ties go to the oldest.
        let fi = loop {
            let Reverse((_, id)) = heap.pop().ok_or("no facets")?;
            if poly.facets.get(id as usize).ok_or("no facet")?.alive {
                break id as usize;
            }
        };
        let near = poly.facets[fi].plane;
        let (si, reach) = support(pts, &near.normal)?;
        if reach <= near.offset + PLANE_TOL {
            // The answer's plane from its points, not from the chain of combinations.
            let exact =
                make_facet(pts, &poly.facets[fi].verts, &inner).ok_or("a flat nearest facet")?;
            let (_, reach) = support(pts, &exact.normal)?;
            if !(reach <= exact.offset + PLANE_TOL) {
                return Err("the nearest facet does not support the set");
            }
            let d = exact.offset;
            let band = 2.0 * INSIDE_TOL;
            return if d > band {
                Ok(Nearest::Inside { epsilon: d * scale })
            } else if d < -band {
                Ok(Nearest::Outside)
            } else {
                Err(NEAR_BOUNDARY)
            };
        }
        if used[si] {
            return Err("no progress");
        }
        used[si] = true;
        let s = pts[si];
        poly.remove_visible(&s, fi, reach - near.offset, near.offset, step)?;
        // Checking every vertex against every new facet cost 40% of the time and never
        // fired in the tests; the topology checks (one-sided neighbours, unpaired ridges)
        // and the final support check of the answer's plane remain.
        poly.add_cone(pts, si as u16, &inner, |id, plane| {
            heap.push(Reverse((order_key(plane.offset), id)))
        })?;
    }
    Err("the iteration cap")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cross-polytope `±e_i` scaled by `r`, shifted by `shift` along the first axis.
    fn cross(r: Real, shift: Real) -> Vec<Wrench> {
        let mut out = Vec::new();
        for i in 0..6 {
            for s in [1.0, -1.0] {
                let mut p = [0.0; 6];
                p[i] = s * r;
                p[0] += shift;
                out.push(p);
            }
        }
        out
    }

    #[test]
    fn cross_polytope_distance_is_r_over_sqrt6() {
        let got = origin_to_boundary(&cross(2.0, 0.0)).unwrap();
        let Nearest::Inside { epsilon } = got else {
            panic!("{got:?}")
        };
        assert!((epsilon - 2.0 / 6f64.sqrt()).abs() < 1e-12, "{epsilon}");
    }

    #[test]
    fn shifted_cross_polytope_is_outside() {
        assert_eq!(origin_to_boundary(&cross(1.0, 3.0)), Ok(Nearest::Outside));
    }

    #[test]
    fn bad_inputs_answer_err() {
        assert!(origin_to_boundary(&[]).is_err());
        let mut nan = cross(1.0, 0.0);
        nan[3][2] = Real::NAN;
        assert!(origin_to_boundary(&nan).is_err());
        let huge = cross(1e300, 0.0);
        assert!(matches!(
            origin_to_boundary(&huge),
            Ok(Nearest::Inside { .. })
        ));
        let mut inf = cross(1.0, 0.0);
        inf[0][0] = Real::INFINITY;
        assert!(origin_to_boundary(&inf).is_err());
        // Flat: every point in a 5-D subspace.
        let flat: Vec<Wrench> = cross(1.0, 0.0)
            .into_iter()
            .map(|mut p| {
                p[5] = 0.0;
                p
            })
            .collect();
        assert!(origin_to_boundary(&flat).is_err());
    }
}
