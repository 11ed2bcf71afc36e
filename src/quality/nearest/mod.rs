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
//! the caller falls back to Qhull, so the answer stays right.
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

pub use full::hull_volume;

use super::hull::INSIDE_TOL;
use super::wrench::Wrench;
use crate::force::Real;
use facet::{PLANE_TOL, V6, make_facet};
use polytope::{NONE, Polytope};
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Where the origin is, decided without the whole hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Nearest {
    /// Strictly inside (by more than twice [`INSIDE_TOL`] of the largest point norm):
    /// `epsilon` is the distance to the nearest facet plane of the hull.
    Inside { epsilon: Real },
    /// Outside (by more than twice [`INSIDE_TOL`]): some facet plane of the hull separates it.
    Outside,
}

/// From this distance of the nearest facet (the points scaled to a largest norm of 1) the
/// facets that see the new point are found by a walk from the nearest one; below it (or
/// with the origin outside) by a scan of every facet.
const WALK_FROM: Real = 0.02;

/// The buffers of one call, kept per thread so that a warm call allocates nothing.
#[derive(Default)]
struct Scratch {
    pts: Vec<V6>,
    used: Vec<bool>,
    poly: Polytope,
    /// `(offset's order key, facet)`, nearest first; dead facets are skipped when popped.
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Where the origin is relative to the convex hull of `points` in 6-D, and its distance to
/// the nearest facet plane when strictly inside.
///
/// Exact for a polytope: the inner polytope `P` (vertices among the points) lies in the hull,
/// so when the origin is inside `P` its distance to the hull's boundary is at least its
/// distance to `P`'s nearest facet plane; when that facet's plane also supports every point,
/// it is a facet plane of the hull and the two distances are equal. `Err` (with why) when
/// the method cannot vouch for its answer: the caller must then use Qhull. That includes an
/// origin within twice [`INSIDE_TOL`] of the boundary, so that force closure is decided by
/// the same test as Qhull's in that band. Never panics.
pub fn origin_to_boundary(points: &[Wrench]) -> Result<Nearest, &'static str> {
    with_scratch(|s| expand(s, points))
}

/// Runs `f` on this thread's scratch (a fresh one if it is taken or gone).
fn with_scratch<T>(f: impl Fn(&mut Scratch) -> T) -> T {
    SCRATCH
        .try_with(|s| match s.try_borrow_mut() {
            Ok(mut s) => f(&mut s),
            Err(_) => f(&mut Scratch::default()),
        })
        .unwrap_or_else(|_| f(&mut Scratch::default()))
}

/// A key whose unsigned order is `total_cmp`'s order of the offsets.
fn order_key(x: Real) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

/// The points scaled to a largest norm of 1 (so the tolerances are relative and nothing
/// overflows) into `out`, and the scale.
fn scaled(points: &[Wrench], out: &mut Vec<V6>) -> Result<Real, &'static str> {
    // By the largest coordinate first, so that the norms cannot overflow either.
    let big = points
        .iter()
        .flatten()
        .fold(0.0, |m: Real, v| m.max(v.abs()));
    if !(big > 0.0 && big.is_finite()) {
        return Err("a zero or non-finite scale");
    }
    let norm = points
        .iter()
        .map(|p| p.iter().map(|v| (v / big) * (v / big)).sum::<Real>().sqrt())
        .fold(0.0, Real::max);
    let scale = big * norm;
    out.clear();
    out.extend(points.iter().map(|p| p.map(|v| v / big / norm)));
    if !(scale > 0.0 && scale.is_finite() && out.iter().flatten().all(|v| v.is_finite())) {
        return Err("a non-finite point");
    }
    Ok(scale)
}

/// Scales `points` into the scratch and builds the first simplex's 7 facets (each also
/// pushed on the heap); gives the scale and the simplex's centroid, the interior point
/// every facet is oriented away from.
fn start(sc: &mut Scratch, points: &[Wrench]) -> Result<(Real, V6), &'static str> {
    // Ridge keys pack 4 vertex indices into 16 bits each.
    if points.len() < 7 || points.len() > u16::MAX as usize {
        return Err("fewer than 7 points, or too many");
    }
    let Scratch {
        pts,
        used,
        poly,
        heap,
    } = sc;
    let scale = scaled(points, pts)?;
    let simplex = simplex::initial_simplex(pts).ok_or("no 6-D simplex")?;
    let mut inner = [0.0; 6];
    for &v in &simplex {
        for i in 0..6 {
            inner[i] += pts[v as usize][i] / 7.0;
        }
    }
    used.clear();
    used.resize(pts.len(), false);
    poly.facets.clear();
    heap.clear();
    for &v in &simplex {
        used[v as usize] = true;
    }
    // Facet `skip` leaves out simplex vertex `skip`; across its vertex `v` lies the facet
    // that leaves out `v`.
    let corners: [V6; 7] = std::array::from_fn(|k| pts[simplex[k] as usize]);
    let quick = facet::simplex_facets(&corners, &inner);
    for skip in 0..7 {
        let mut verts = [0u16; 6];
        for (j, k) in (0..7).filter(|&k| k != skip).enumerate() {
            verts[j] = simplex[k];
        }
        verts.sort_unstable();
        let plane = match quick {
            Some(planes) => planes[skip],
            None => make_facet(pts, &verts, &inner).ok_or("a flat initial facet")?,
        };
        let mut neighbours = [NONE; 6];
        for k in 0..6 {
            let across = simplex
                .iter()
                .position(|&v| v == verts[k])
                .ok_or("no vertex")?;
            neighbours[k] = across as u32;
        }
        heap.push(Reverse((order_key(plane.offset), skip as u32)));
        poly.push(plane, verts, neighbours);
    }
    Ok((scale, inner))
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
                Err("the origin is near the boundary")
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

/// The point farthest along `normal` and how far.
fn support(pts: &[V6], normal: &V6) -> Result<(usize, Real), &'static str> {
    pts.iter()
        .enumerate()
        .map(|(i, p)| (i, facet::dot(p, normal)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or("no points")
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
