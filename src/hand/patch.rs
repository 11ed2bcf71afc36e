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
//! - the **overlap** is the share of a coarser [`COARSE`] x [`COARSE`] grid of points
//!   over the object at all (a surface within the pad's larger half-side of the first
//!   touch): a pad half over an edge has an overlap of about 0.5, one on a ball larger
//!   than the pad about 1.
//!
//! A cell is [`GRID`]`⁻¹` of the pad across (0.7 x 0.9 mm on the Robotiq's 22 x 30 mm pad),
//! so the radius is good to about half a cell.

use super::description::torsion_gamma;
use super::sweep::PadFace;
use crate::force::{ContactModel, Vec3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::TriMesh;

/// Cells across each side of the pad face, for the patch.
pub const GRID: usize = 32;
/// Cells across each side of the pad face, for the overlap (a share to 1/64 is ample,
/// and a coarse cell's centre is found by one narrow walk of the mesh's BVH).
pub const COARSE: usize = 8;
// The coarse cells are one `u64` bitmap, and each holds whole fine cells.
const _: () = assert!(COARSE * COARSE == 64 && GRID % COARSE == 0);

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

impl Patch {
    /// The contact model of a pad touching this patch: a soft pad twists with
    /// `(2/3)·mu·radius` (docs/contact-models.md); a point contact stays one.
    pub fn contact_model(&self, pad: ContactModel, mu: f64) -> ContactModel {
        match pad {
            ContactModel::Soft { .. } => ContactModel::Soft {
                gamma: torsion_gamma(mu, self.radius),
            },
            point => point,
        }
    }
}

/// The patch of `face` (which first touches `mesh` after closing `stop` metres) within
/// `compliance` of that touch; `None` when no cell of the pad lies over it (the touch
/// was at the rim, between cell centres).
pub fn pad_patch(face: &PadFace, mesh: &TriMesh, stop: f64, compliance: f64) -> Option<Patch> {
    let [hu, hv] = face.half;
    let grid = Grid::new(face);
    // The patch: the least depth under each cell, of the triangles within the
    // compliance of the first touch (a thin slab, so few triangles).
    let limit = stop + compliance;
    let mut depth = [f64::INFINITY; GRID * GRID];
    for tri in grid.triangles(mesh, stop - compliance, limit, None) {
        each_covered(&tri, face.half, [grid.du, grid.dv], GRID, &mut |i, j, d| {
            let slot = &mut depth[i * GRID + j];
            *slot = slot.min(d);
        });
    }
    let cell = |i: usize, j: usize| {
        [
            -hu + (i as f64 + 0.5) * grid.du,
            -hv + (j as f64 + 0.5) * grid.dv,
        ]
    };
    let in_patch = |i: usize, j: usize| depth[i * GRID + j] <= limit;
    let (centre, count, radius) = inscribed(
        in_patch,
        |_, _| true,
        cell,
        grid.du.min(grid.dv) / 2.0,
        |c| (hu - c[0].abs()).min(hv - c[1].abs()),
    )?;
    // The coarse cells over the patch are over the object; the others are looked for.
    let step = GRID / COARSE;
    let mut known = 0u64;
    for i in 0..COARSE {
        for j in 0..COARSE {
            if in_patch(i * step + step / 2, j * step + step / 2) {
                known |= 1 << (i * COARSE + j);
            }
        }
    }
    let over = grid.coverage(mesh, stop - compliance, stop + hu.max(hv), known);
    Some(Patch {
        area: count as f64 * grid.du * grid.dv,
        radius: radius.max(0.0),
        overlap: over as f64 / (COARSE * COARSE) as f64,
        centre,
    })
}

/// The centroid of the cells of a [`GRID`] x [`GRID`] grid that `in_patch` holds (cell
/// `(i, j)` centred at `cell(i, j)`), their count, and the radius of the largest disc
/// about the centroid inside the patch: the distance to the nearest cell of the face
/// (`on_face`) outside it, less `half_cell` (the patch's edge lies between it and its
/// neighbour inside), or to the face's rim (`rim(centroid)`). `None` for an empty patch.
///
/// Generic rather than `dyn`: the pad's patch is on the search's hot path, and these
/// are called for every cell.
pub(super) fn inscribed(
    in_patch: impl Fn(usize, usize) -> bool,
    on_face: impl Fn(usize, usize) -> bool,
    cell: impl Fn(usize, usize) -> [f64; 2],
    half_cell: f64,
    rim: impl Fn([f64; 2]) -> f64,
) -> Option<([f64; 2], usize, f64)> {
    let (mut count, mut sum) = (0usize, [0.0, 0.0]);
    for i in 0..GRID {
        for j in 0..GRID {
            if in_patch(i, j) {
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
    let mut radius = rim(centre);
    for i in 0..GRID {
        for j in 0..GRID {
            if on_face(i, j) && !in_patch(i, j) {
                let [u, v] = cell(i, j);
                let r = ((u - centre[0]).powi(2) + (v - centre[1]).powi(2)).sqrt() - half_cell;
                radius = radius.min(r);
            }
        }
    }
    Some((centre, count, radius))
}

/// The pad face's cells, and how the mesh is brought into the face's coordinates.
pub(super) struct Grid<'a> {
    face: &'a PadFace,
    axes: [Vec3; 3],
    pub(super) du: f64,
    pub(super) dv: f64,
}

/// A triangle in pad coordinates `[depth, u, v]`, with twice its signed area in `(u, v)`.
pub(super) type PadTriangle = ([f64; 3], [f64; 3], [f64; 3], f64);

impl<'a> Grid<'a> {
    pub(super) fn new(face: &'a PadFace) -> Grid<'a> {
        let [hu, hv] = face.half;
        Grid {
            face,
            axes: [face.inward, face.across[0], face.across[1]],
            du: 2.0 * hu / GRID as f64,
            dv: 2.0 * hv / GRID as f64,
        }
    }

    fn local(&self, p: &PVec) -> [f64; 3] {
        let d = Vec3::new(p.x, p.y, p.z) - self.face.centre;
        [
            d.dot(&self.axes[0]),
            d.dot(&self.axes[1]),
            d.dot(&self.axes[2]),
        ]
    }

    /// The mesh's triangles with a part between depths `near` and `far` over the pad,
    /// seen edge-on ones left out. A BVH node is passed over when `wanted` says nothing
    /// in its shadow (`[u_lo, u_hi, v_lo, v_hi]` on the pad) is needed.
    pub(super) fn triangles<'m>(
        &'m self,
        mesh: &'m TriMesh,
        near: f64,
        far: f64,
        wanted: Option<&'m dyn Fn([f64; 4]) -> bool>,
    ) -> impl Iterator<Item = PadTriangle> + 'm {
        let [hu, hv] = self.face.half;
        let (mid, half) = ((near + far) / 2.0, [(far - near) / 2.0, hu, hv]);
        // The region's world bounds: most nodes are far from the pad, and an
        // axis-aligned test passes them over for a few comparisons.
        let centre = self.face.centre + self.axes[0] * mid;
        let extent = Vec3::from_fn(|k, _| (0..3).map(|a| self.axes[a][k].abs() * half[a]).sum());
        let (lo, hi) = (centre - extent, centre + extent);
        let node_meets = move |mins: PVec, maxs: PVec| {
            if mins.x > hi.x
                || mins.y > hi.y
                || mins.z > hi.z
                || maxs.x < lo.x
                || maxs.y < lo.y
                || maxs.z < lo.z
            {
                return false;
            }
            let c = Vec3::new(mins.x + maxs.x, mins.y + maxs.y, mins.z + maxs.z) / 2.0;
            let h = Vec3::new(maxs.x - mins.x, maxs.y - mins.y, maxs.z - mins.z) / 2.0;
            let lc = self.local(&PVec::new(c.x, c.y, c.z));
            let reach = [0, 1, 2].map(|k| self.axes[k].abs().dot(&h));
            let centre = [lc[0] - mid, lc[1], lc[2]];
            if (0..3).any(|k| centre[k].abs() > half[k] + reach[k]) {
                return false;
            }
            wanted.is_none_or(|w| {
                w([
                    lc[1] - reach[1],
                    lc[1] + reach[1],
                    lc[2] - reach[2],
                    lc[2] + reach[2],
                ])
            })
        };
        mesh.bvh()
            .leaves(move |n| node_meets(n.mins(), n.maxs()))
            .filter_map(move |leaf| {
                // Every triangle, whichever way it winds: the first surface under a cell
                // of a closed mesh faces the pad, and a scan's flipped patches must not
                // leave holes.
                let t = mesh.triangle(leaf);
                let [a, b, c] = [t.a, t.b, t.c].map(|p| self.local(&p));
                let area2 = (b[1] - a[1]) * (c[2] - a[2]) - (c[1] - a[1]) * (b[2] - a[2]);
                (area2.abs() > 1e-18).then_some((a, b, c, area2))
            })
    }

    /// How many coarse cells lie over the object: a surface between depths `near` and
    /// `far` under their centres. `known` holds those known to be (bit `i * COARSE + j`);
    /// parts of the mesh whose shadow holds no other coarse centre are passed over, so
    /// the walk narrows to the cells still open.
    fn coverage(&self, mesh: &TriMesh, near: f64, far: f64, known: u64) -> u32 {
        if known == u64::MAX {
            return 64;
        }
        let half = self.face.half;
        let pitch = [2.0 * half[0] / COARSE as f64, 2.0 * half[1] / COARSE as f64];
        let found = std::cell::Cell::new(known);
        let open_in = |[ul, uh, vl, vh]: [f64; 4]| {
            let (Some((i0, i1)), Some((j0, j1))) = (
                centres(ul, uh, half[0], pitch[0], COARSE),
                centres(vl, vh, half[1], pitch[1], COARSE),
            ) else {
                return false;
            };
            let now = found.get();
            (i0..=i1).any(|i| (j0..=j1).any(|j| now & (1 << (i * COARSE + j)) == 0))
        };
        for tri in self.triangles(mesh, near, far, Some(&open_in)) {
            let mut now = found.get();
            each_covered(&tri, half, pitch, COARSE, &mut |i, j, d| {
                if (near..=far).contains(&d) {
                    now |= 1 << (i * COARSE + j);
                }
            });
            found.set(now);
        }
        found.get().count_ones()
    }
}

/// The indices `k` in `0..n` with `lo <= k <= hi` (`lo`, `hi` in cell units), as
/// `(first, last)`; `None` when there is none. By truncation rather than `floor` and
/// `ceil`, which are library calls on the baseline x86-64 target and were a tenth of
/// this module's time.
fn cell_range(lo: f64, hi: f64, n: usize) -> Option<(usize, usize)> {
    if !(hi >= 0.0 && lo <= (n - 1) as f64) {
        return None;
    }
    // For x >= 0, `x as usize` is floor(x); ceil(x) = floor(x) + (fraction > 0).
    let first = if lo <= 0.0 {
        0
    } else {
        let t = lo as usize;
        t + usize::from((t as f64) < lo)
    };
    let last = (hi as usize).min(n - 1);
    (first <= last).then_some((first, last))
}

/// The indices of the cell centres in `[lo, hi]` along one side of an `n`-cell grid of
/// cells `pitch` wide, centred on the pad (`half` its half-side), as `(first, last)`.
fn centres(lo: f64, hi: f64, half: f64, pitch: f64, n: usize) -> Option<(usize, usize)> {
    cell_range((lo + half) / pitch - 0.5, (hi + half) / pitch - 0.5, n)
}

/// Calls `at(i, j, depth)` for each centre of an `n` x `n` grid of cells `pitch` wide
/// over the pad (`half` its half-sides) that triangle `tri` covers, with the triangle's
/// depth there (barycentric weights from the edge functions).
pub(super) fn each_covered(
    tri: &PadTriangle,
    half: [f64; 2],
    pitch: [f64; 2],
    n: usize,
    at: &mut dyn FnMut(usize, usize, f64),
) {
    let (a, b, c, area2) = tri;
    let span = |k: usize| {
        let lo = a[k].min(b[k]).min(c[k]);
        let hi = a[k].max(b[k]).max(c[k]);
        centres(lo, hi, half[k - 1], pitch[k - 1], n)
    };
    let (Some((i0, i1)), Some((j0, j1))) = (span(1), span(2)) else {
        return;
    };
    let edge = |p: &[f64; 3], q: &[f64; 3], u: f64, v: f64| {
        (q[1] - p[1]) * (v - p[2]) - (u - p[1]) * (q[2] - p[2])
    };
    for i in i0..=i1 {
        let u = -half[0] + (i as f64 + 0.5) * pitch[0];
        for j in j0..=j1 {
            let v = -half[1] + (j as f64 + 0.5) * pitch[1];
            let w = [edge(b, c, u, v), edge(c, a, u, v), edge(a, b, u, v)].map(|e| e / area2);
            if w.iter().all(|x| *x >= -1e-12) {
                at(i, j, w[0] * a[0] + w[1] * b[0] + w[2] * c[0]);
            }
        }
    }
}
