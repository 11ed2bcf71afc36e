//! The part of a flat pad that touches the object: where the surface under the pad lies
//! within the pad's compliance of its first touch (docs/contact-models.md, "The contact
//! patch").
//!
//! The pad face is a grid of [`GRID`] x [`GRID`] cells. The mesh's triangles are drawn
//! into a depth buffer over that grid (the depth along the closing
//! direction of the first surface under each cell's centre), as a renderer would. From
//! the buffer:
//! - the **patch** is the cells whose surface lies within the compliance of the first
//!   touch: its area, its centroid (the contact), and its radius, the distance from the
//!   centroid to the nearest cell outside it (or to the pad's rim);
//! - the **overlap** is the share of the pad's cells over the object at all (a surface
//!   within [`PadFace::half`]'s larger half-size of the first touch): a pad half over an
//!   edge has an overlap of about 0.5, one on a ball larger than the pad about 1.
//!
//! A cell is [`GRID`]`⁻¹` of the pad across (0.7 x 0.9 mm on the Robotiq's 22 x 30 mm pad),
//! so the radius is good to about half a cell.

use super::sweep::PadFace;
use crate::force::Vec3;
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::TriMesh;

/// Cells across each side of the pad face.
pub const GRID: usize = 32;

/// The contact patch of one pad.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// Area in contact (m²).
    pub area: f64,
    /// Radius of the largest disc about the centroid inside the patch (m): the torsion
    /// the soft model gives is `(2/3)·mu·radius` (a lower bound of a uniformly pressed
    /// patch's, docs/contact-models.md).
    pub radius: f64,
    /// Share of the pad face over the object (0 to 1).
    pub overlap: f64,
    /// The patch's centroid on the pad face, along its two axes from the face's centre
    /// (m): the contact lies under it.
    pub centre: [f64; 2],
}

/// The patch of `face` (which first touches `mesh` after closing `stop` metres) within
/// `compliance` of that touch; `None` when no cell of the pad lies over it (the touch
/// was at the rim, between cell centres).
pub fn pad_patch(face: &PadFace, mesh: &TriMesh, stop: f64, compliance: f64) -> Option<Patch> {
    let [hu, hv] = face.half;
    let reach = hu.max(hv);
    let (near, far) = (stop - compliance, stop + reach);
    let (du, dv) = (2.0 * hu / GRID as f64, 2.0 * hv / GRID as f64);
    let mut depth = [f64::INFINITY; GRID * GRID];
    let axes = [face.inward, face.across[0], face.across[1]];
    let local = |p: &PVec| {
        let d = Vec3::new(p.x, p.y, p.z) - face.centre;
        [d.dot(&axes[0]), d.dot(&axes[1]), d.dot(&axes[2])]
    };
    // The region as a box in pad coordinates: depth in [near, far], the face's rectangle.
    let (mid, half) = ((near + far) / 2.0, [(far - near) / 2.0, hu, hv]);
    let node_meets = |mins: PVec, maxs: PVec| {
        let c = Vec3::new(mins.x + maxs.x, mins.y + maxs.y, mins.z + maxs.z) / 2.0;
        let h = Vec3::new(maxs.x - mins.x, maxs.y - mins.y, maxs.z - mins.z) / 2.0;
        let lc = local(&PVec::new(c.x, c.y, c.z));
        let centre = [lc[0] - mid, lc[1], lc[2]];
        (0..3).all(|k| centre[k].abs() <= half[k] + axes[k].abs().dot(&h))
    };
    for leaf in mesh.bvh().leaves(|n| node_meets(n.mins(), n.maxs())) {
        // Every triangle, whichever way it winds: the first surface under a cell of a
        // closed mesh faces the pad, and a scan's flipped patches must not leave holes.
        let t = mesh.triangle(leaf);
        let [a, b, c] = [t.a, t.b, t.c].map(|p| local(&p));
        // Twice the triangle's signed area seen from the pad (its sign cancels in the
        // barycentric weights); one seen edge-on covers nothing.
        let area2 = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
        if !(area2.abs() > 1e-18) {
            continue;
        }
        draw(&mut depth, [a, b, c], area2, [hu, hv], [du, dv]);
    }
    let cell = |i: usize, j: usize| [-hu + (i as f64 + 0.5) * du, -hv + (j as f64 + 0.5) * dv];
    let (mut count, mut over, mut sum) = (0usize, 0usize, [0.0, 0.0]);
    for i in 0..GRID {
        for j in 0..GRID {
            let d = depth[i * GRID + j];
            if d <= far {
                over += 1;
            }
            if d <= stop + compliance {
                count += 1;
                let [u, v] = cell(i, j);
                sum[0] += u;
                sum[1] += v;
            }
        }
    }
    if count == 0 {
        return None;
    }
    let centre = [sum[0] / count as f64, sum[1] / count as f64];
    // The nearest cell outside the patch, less half a cell (the rim lies between it and
    // its neighbour inside), and the pad's own rim.
    let mut radius = (hu - centre[0].abs()).min(hv - centre[1].abs());
    let pitch = du.min(dv) / 2.0;
    for i in 0..GRID {
        for j in 0..GRID {
            if depth[i * GRID + j] > stop + compliance {
                let [u, v] = cell(i, j);
                let r = ((u - centre[0]).powi(2) + (v - centre[1]).powi(2)).sqrt() - pitch;
                radius = radius.min(r);
            }
        }
    }
    Some(Patch {
        area: count as f64 * du * dv,
        radius: radius.max(0.0),
        overlap: over as f64 / (GRID * GRID) as f64,
        centre,
    })
}

/// Draws triangle `tri` (pad coordinates `[depth, u, v]`, `area2` twice its signed area
/// in `(u, v)`) into `depth`, keeping the least depth at each cell centre it covers.
fn draw(depth: &mut [f64], tri: [[f64; 3]; 3], area2: f64, half: [f64; 2], pitch: [f64; 2]) {
    let [a, b, c] = tri;
    let range = |k: usize| {
        let lo = a[k].min(b[k]).min(c[k]);
        let hi = a[k].max(b[k]).max(c[k]);
        let (h, p) = (half[k - 1], pitch[k - 1]);
        let first = ((lo + h) / p - 0.5).ceil().max(0.0) as usize;
        let last = ((hi + h) / p - 0.5).floor().min(GRID as f64 - 1.0);
        (
            first,
            if last < 0.0 {
                None
            } else {
                Some(last as usize)
            },
        )
    };
    let ((i0, Some(i1)), (j0, Some(j1))) = (range(1), range(2)) else {
        return;
    };
    // Barycentric weights from the edge functions, each divided by the whole area.
    let edge = |p: &[f64; 3], q: &[f64; 3], u: f64, v: f64| {
        (q[1] - p[1]) * (v - p[2]) - (u - p[1]) * (q[2] - p[2])
    };
    for i in i0..=i1.min(GRID - 1) {
        let u = -half[0] + (i as f64 + 0.5) * pitch[0];
        for j in j0..=j1.min(GRID - 1) {
            let v = -half[1] + (j as f64 + 0.5) * pitch[1];
            let (wa, wb, wc) = (
                edge(&b, &c, u, v) / area2,
                edge(&c, &a, u, v) / area2,
                edge(&a, &b, u, v) / area2,
            );
            if wa < -1e-12 || wb < -1e-12 || wc < -1e-12 {
                continue;
            }
            let d = wa * a[0] + wb * b[0] + wc * c[0];
            let slot = &mut depth[i * GRID + j];
            if d < *slot {
                *slot = d;
            }
        }
    }
}
