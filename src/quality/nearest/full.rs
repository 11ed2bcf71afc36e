//! The whole hull by the same beneath-beyond steps, for its volume (GraspIt!'s second
//! measure): Qhull's triangulated hull cost about 2.5 ms for 24 wrenches, this a few tens of
//! microseconds (docs/quality.md, "The volume").
//!
//! Every facet is taken in turn: while some point lies beyond it, the farthest such point
//! joins the polytope (the facets it sees go, the cone from it over their horizon comes);
//! a facet no point lies beyond is a facet of the hull and stays. Then the hull is the
//! union of the simplices from the interior point to each facet.

use super::facet::PLANE_TOL;
use super::start::{Scratch, start, support, with_scratch};
use crate::force::Real;
use crate::quality::wrench::Wrench;
use nalgebra::Matrix6;

/// The 6-D volume of the convex hull of `points`; `Err` (with why) whenever the method
/// cannot vouch for it (the caller then joggles the points). Never panics.
pub fn hull_volume(points: &[Wrench]) -> Result<Real, &'static str> {
    with_scratch(|s| volume(s, points))
}

fn volume(sc: &mut Scratch, points: &[Wrench]) -> Result<Real, &'static str> {
    let (scale, inner) = start(sc, points)?;
    let Scratch {
        pts, used, poly, ..
    } = sc;
    let mut work: Vec<u32> = (0..poly.facets.len() as u32).collect();
    let mut step = 0u32;
    while let Some(id) = work.pop() {
        let f = poly.facets.get(id as usize).ok_or("no facet")?;
        if !f.alive {
            continue;
        }
        let plane = f.plane;
        let (si, reach) = support(pts, &plane.normal)?;
        if reach <= plane.offset + PLANE_TOL {
            continue;
        }
        if used[si] {
            return Err("no progress");
        }
        used[si] = true;
        step += 1;
        // A distance of 0 for the nearest facet: every live facet is tested (no walk).
        poly.remove_visible(&pts[si], id as usize, reach - plane.offset, 0.0, step)?;
        poly.add_cone(pts, si as u16, &inner, |new, _| work.push(new))?;
    }
    let mut total = 0.0;
    for f in poly.facets.iter().filter(|f| f.alive) {
        let m = Matrix6::<Real>::from_fn(|r, c| pts[f.verts[r] as usize][c] - inner[c]);
        total += m.determinant().abs() / 720.0;
    }
    let v = total * scale.powi(6);
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err("a zero or non-finite volume")
    }
}
