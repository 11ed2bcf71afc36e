//! The start of a run: this thread's buffers, the points scaled to a largest norm of 1,
//! and the first simplex's facets on the heap; with the support function both the walk
//! (`mod.rs`) and the volume (`full.rs`) use.

use super::facet::{self, V6, make_facet};
use super::polytope::{NONE, Polytope};
use super::simplex;
use crate::force::Real;
use crate::quality::wrench::Wrench;
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// The buffers of one call, kept per thread so that a warm call allocates nothing.
#[derive(Default)]
pub(super) struct Scratch {
    pub(super) pts: Vec<V6>,
    pub(super) used: Vec<bool>,
    pub(super) poly: Polytope,
    /// `(offset's order key, facet)`, nearest first; dead facets are skipped when popped.
    pub(super) heap: BinaryHeap<Reverse<(u64, u32)>>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Runs `f` on this thread's scratch (a fresh one if it is taken or gone).
pub(super) fn with_scratch<T>(f: impl Fn(&mut Scratch) -> T) -> T {
    SCRATCH
        .try_with(|s| match s.try_borrow_mut() {
            Ok(mut s) => f(&mut s),
            Err(_) => f(&mut Scratch::default()),
        })
        .unwrap_or_else(|_| f(&mut Scratch::default()))
}

/// A key whose unsigned order is `total_cmp`'s order of the offsets.
pub(super) fn order_key(x: Real) -> u64 {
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
pub(super) fn start(sc: &mut Scratch, points: &[Wrench]) -> Result<(Real, V6), &'static str> {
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

/// The point farthest along `normal` and how far.
pub(super) fn support(pts: &[V6], normal: &V6) -> Result<(usize, Real), &'static str> {
    pts.iter()
        .enumerate()
        .map(|(i, p)| (i, facet::dot(p, normal)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or("no points")
}
