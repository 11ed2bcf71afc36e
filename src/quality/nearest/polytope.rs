//! The inner polytope of the nearest-facet method: its facets' planes and adjacency, which
//! facets a new point sees, and the cone from it over their horizon.

use super::facet::{PLANE_TOL, Plane, V6, make_facet, pencil_facet};
use super::ridges::{RidgeTable, inserted, ridge_keys, without};
use crate::force::Real;

/// One facet: its plane, vertices (sorted) and neighbours, `neighbours[k]` across the ridge
/// without `verts[k]`. One record, so that a step touches one place per facet.
#[derive(Clone, Copy)]
pub(super) struct Facet {
    pub plane: Plane,
    /// How far the new point of step `seen` is beyond the plane.
    beyond: Real,
    pub verts: [u16; 6],
    pub neighbours: [u32; 6],
    seen: u32,
    pub alive: bool,
}

/// No facet (a neighbour not yet known).
pub(super) const NONE: u32 = u32::MAX;
/// Facet ids must fit the ridge table's 29 bits.
/// From this distance of the nearest facet (the points scaled to a largest norm of 1) the
/// facets that see the new point are found by a walk from the nearest one; below it (or
/// with the origin outside) by a scan of every facet.
pub(super) const WALK_FROM: Real = 0.02;

const MAX_FACETS: usize = 1 << 28;

/// The facets, dead ones included (ids are indices), and the buffers of one step.
#[derive(Default)]
pub(super) struct Polytope {
    pub facets: Vec<Facet>,
    visible: Vec<u32>,
    horizon: Vec<(u32, u8)>,
    table: RidgeTable,
}

impl Polytope {
    /// Adds a facet; its id is the facet count before.
    pub fn push(&mut self, plane: Plane, verts: [u16; 6], neighbours: [u32; 6]) {
        self.facets.push(Facet {
            plane,
            beyond: 0.0,
            verts,
            neighbours,
            seen: 0,
            alive: true,
        });
    }

    /// Removes the facets that `s` sees, starting from facet `first` (nearest the origin,
    /// `beyond` past its plane), and records the horizon: each ridge between a removed facet
    /// and a kept one.
    ///
    /// With the origin at least [`WALK_FROM`] inside every facet (`near`, the nearest
    /// facet's distance), a facet at distance `d` counts as seeing `s` when `s` is beyond it
    /// by more than `PLANE_TOL * d / near`: it sees `s` in the polytope scaled about the
    /// origin by `1 + PLANE_TOL / near`. Those facets are exactly the ones that see `s` in a
    /// convex polytope, so they are connected (a line shelling: moving a point out from an
    /// interior point, each facet turns visible once, and the visible ones stay connected),
    /// and a walk over neighbours from `first` finds them all. The nearest facet's own
    /// threshold is `PLANE_TOL`, the far ones' at most `PLANE_TOL / WALK_FROM`. Otherwise
    /// every live facet is tested against `PLANE_TOL`.
    pub fn remove_visible(
        &mut self,
        s: &V6,
        first: usize,
        beyond: Real,
        near: Real,
        step: u32,
    ) -> Result<(), &'static str> {
        self.visible.clear();
        self.horizon.clear();
        let f = self.facets.get_mut(first).ok_or("no facet")?;
        f.alive = false;
        f.seen = step;
        f.beyond = beyond;
        self.visible.push(first as u32);
        if near >= WALK_FROM {
            let mut at = 0;
            while let Some(&v) = self.visible.get(at) {
                at += 1;
                let neighbours = self.facets[v as usize].neighbours;
                for (k, &h) in neighbours.iter().enumerate() {
                    let f = self
                        .facets
                        .get_mut(h as usize)
                        .ok_or("a missing neighbour")?;
                    if f.seen != step {
                        if !f.alive {
                            return Err("a dead neighbour");
                        }
                        f.seen = step;
                        let b = f.plane.beyond(s);
                        f.beyond = b;
                        if b * near > PLANE_TOL * f.plane.offset {
                            f.alive = false;
                            self.visible.push(h);
                            continue;
                        }
                    } else if !f.alive {
                        continue;
                    }
                    self.horizon.push((v, k as u8));
                }
            }
        } else {
            for (i, f) in self.facets.iter_mut().enumerate() {
                if f.alive {
                    f.beyond = f.plane.beyond(s);
                    if f.beyond > PLANE_TOL {
                        f.alive = false;
                        self.visible.push(i as u32);
                    }
                }
            }
            for &v in &self.visible {
                for k in 0..6 {
                    let h = self.facets[v as usize].neighbours[k];
                    if self
                        .facets
                        .get(h as usize)
                        .ok_or("a missing neighbour")?
                        .alive
                    {
                        self.horizon.push((v, k as u8));
                    }
                }
            }
        }
        if self.horizon.len() < 6 {
            return Err("a horizon too small to close the polytope");
        }
        Ok(())
    }

    /// Closes the polytope with the cone from point `si` over the horizon that
    /// [`Polytope::remove_visible`] left; `added` is told each new facet.
    pub fn add_cone(
        &mut self,
        pts: &[V6],
        si: u16,
        inner: &V6,
        mut added: impl FnMut(u32, &Plane),
    ) -> Result<(), &'static str> {
        let horizon = std::mem::take(&mut self.horizon);
        let done = self.cone(pts, si, inner, &horizon, &mut added);
        self.horizon = horizon;
        done
    }

    fn cone(
        &mut self,
        pts: &[V6],
        si: u16,
        inner: &V6,
        horizon: &[(u32, u8)],
        added: &mut impl FnMut(u32, &Plane),
    ) -> Result<(), &'static str> {
        if self.facets.len() + horizon.len() > MAX_FACETS {
            return Err("too many facets");
        }
        self.table.begin(5 * horizon.len());
        let mut paired = 0;
        for &(v, k) in horizon {
            let (v, k) = (v as usize, k as usize);
            let gone = self.facets.get(v).ok_or("no facet")?;
            let h = gone.neighbours[k] as usize;
            let kept = self.facets.get(h).ok_or("no facet")?;
            let ridge = without(&gone.verts, k);
            let (verts, at_s) = inserted(&ridge, si);
            let plane = match pencil_facet(&gone.plane, &kept.plane, gone.beyond, -kept.beyond) {
                Some(p) => p,
                None => make_facet(pts, &verts, inner).ok_or("a degenerate facet")?,
            };
            if !(plane.depth > PLANE_TOL) {
                return Err("a new facet is not supporting");
            }
            let id = self.facets.len() as u32;
            let back = kept
                .neighbours
                .iter()
                .position(|&u| u == v as u32)
                .ok_or("a one-sided neighbour")?;
            self.facets[h].neighbours[back] = id;
            let mut neighbours = [NONE; 6];
            neighbours[at_s] = h as u32;
            self.push(plane, verts, neighbours);
            added(id, &plane);
            // The new facet's other ridges pass through s: each pairs with another new
            // facet's. Unpaired, the writes below only store NONE in the new facet.
            for (j, key) in ridge_keys(&ridge).into_iter().enumerate() {
                let k = if j < at_s { j } else { j + 1 };
                let (found, other, ko) = self.table.pair(key, id, k)?;
                let new = &mut self.facets[id as usize];
                new.neighbours[k] = if found { other } else { NONE };
                let f = self.facets.get_mut(other as usize).ok_or("no facet")?;
                f.neighbours[ko] = if found { id } else { NONE };
                paired += 2 * found as usize;
            }
        }
        if paired != 5 * horizon.len() {
            return Err("unpaired new ridges");
        }
        Ok(())
    }
}
