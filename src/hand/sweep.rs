//! Where a flat pad, closing along its own normal, first meets a triangle mesh.
//!
//! A pad is a slab whose cross-section across the closing direction is its face's
//! rectangle, so whatever it meets lies in the prism that rectangle sweeps, and the face
//! meets it first. The first touch is therefore the least depth (distance along the
//! closing direction from the face's start) of the mesh inside that prism: for one
//! triangle, the least depth over the triangle clipped to the rectangle, which (depth
//! being affine on the triangle) is at a corner of the clipped polygon. That is exact, and
//! it costs a clip of each nearby triangle instead of a GJK shape cast (a general
//! shape cast meets hundreds of triangles nearly parallel to a pad, each costing a GJK
//! run, which made closing a jaw on a fine mesh take milliseconds).

use crate::force::Vec3;
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::shape::TriMesh;

/// A pad's face at the start of its stroke.
#[derive(Clone, Copy, Debug)]
pub struct PadFace {
    /// The face's centre.
    pub centre: Vec3,
    /// The closing direction (unit): the face's inward normal.
    pub inward: Vec3,
    /// The face's two in-plane axes (unit, orthogonal to `inward` and each other).
    pub across: [Vec3; 2],
    /// Half the face's extent along each of `across`.
    pub half: [f64; 2],
    /// The slab's thickness behind the face: material there overlaps the pad at the start.
    pub thickness: f64,
}

/// Where the pad first meets the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FirstTouch {
    /// The slab overlaps (or touches) the mesh where it starts.
    AtStart,
    /// After this stroke (m), at this point of the mesh.
    At(f64, Vec3),
    /// Nowhere within the stroke.
    Nothing,
}

/// The cost the BVH walk gives an overlap at the start: below every depth, so it is
/// found first and ends the walk.
const OVERLAP: f64 = -1.0;

impl PadFace {
    fn local(&self, p: &Vec3) -> [f64; 3] {
        let d = p - self.centre;
        [
            d.dot(&self.inward),
            d.dot(&self.across[0]),
            d.dot(&self.across[1]),
        ]
    }

    /// The first touch within `stroke` metres of closing.
    pub fn first_touch(&self, mesh: &TriMesh, stroke: f64) -> FirstTouch {
        let depth_lo = -self.thickness;
        // The swept slab as a box in pad coordinates, for culling the BVH's nodes.
        let mid = (depth_lo + stroke) / 2.0;
        let box_half = [(stroke - depth_lo) / 2.0, self.half[0], self.half[1]];
        let axes = [self.inward, self.across[0], self.across[1]];
        let node_cost = |mins: PVec, maxs: PVec| -> f64 {
            let c = Vec3::new(mins.x + maxs.x, mins.y + maxs.y, mins.z + maxs.z) / 2.0;
            let h = Vec3::new(maxs.x - mins.x, maxs.y - mins.y, maxs.z - mins.z) / 2.0;
            let lc = self.local(&c);
            let mut reach = [0.0; 3];
            for k in 0..3 {
                reach[k] = axes[k].abs().dot(&h);
            }
            let centre_k = [lc[0] - mid, lc[1], lc[2]];
            // Separated along one of the pad's axes? (The node's own axes need not be
            // tested: a missed cull only costs a leaf test.)
            if (0..3).any(|k| centre_k[k].abs() > box_half[k] + reach[k]) {
                return f64::MAX;
            }
            let least = lc[0] - reach[0];
            if least <= 0.0 { OVERLAP } else { least }
        };
        let leaf_cost = |leaf: u32, _best: f64| -> Option<(f64, Vec3)> {
            let t = mesh.triangle(leaf);
            let corners = [t.a, t.b, t.c].map(|p| self.local(&Vec3::new(p.x, p.y, p.z)));
            let (lo, hi, at) = clipped_depths(&corners, self.half)?;
            if hi < depth_lo || lo > stroke {
                return None;
            }
            if lo <= 0.0 {
                return Some((OVERLAP, self.centre));
            }
            let point =
                self.centre + self.inward * at[0] + self.across[0] * at[1] + self.across[1] * at[2];
            Some((lo, point))
        };
        match mesh.bvh().find_best(
            f64::MAX,
            |node, _| node_cost(node.mins(), node.maxs()),
            leaf_cost,
        ) {
            Some((_, (cost, _))) if cost == OVERLAP => FirstTouch::AtStart,
            Some((_, (depth, point))) => FirstTouch::At(depth, point),
            None => FirstTouch::Nothing,
        }
    }
}

/// A triangle in pad coordinates `[depth, u, v]` clipped to `|u| <= half[0]`,
/// `|v| <= half[1]`: its least and greatest depth, and the corner at the least; `None`
/// when nothing of it is left.
fn clipped_depths(tri: &[[f64; 3]; 3], half: [f64; 2]) -> Option<(f64, f64, [f64; 3])> {
    // Sutherland-Hodgman against the four sides. A triangle gains at most one corner a
    // side (7 in all); the room beyond is for round-off on a sliver, never indexed past.
    const ROOM: usize = 12;
    let mut poly = [[0.0; 3]; ROOM];
    let mut len = 3;
    poly[..3].copy_from_slice(tri);
    let mut next = [[0.0; 3]; ROOM];
    let push = |next: &mut [[f64; 3]; ROOM], out: &mut usize, p: [f64; 3]| {
        if *out < ROOM {
            next[*out] = p;
            *out += 1;
        }
    };
    for (axis, sign) in [(1, 1.0), (1, -1.0), (2, 1.0), (2, -1.0)] {
        let limit = half[axis - 1];
        let inside = |p: &[f64; 3]| sign * p[axis] <= limit;
        let mut out = 0;
        for i in 0..len {
            let (p, q) = (poly[i], poly[(i + 1) % len]);
            let (pin, qin) = (inside(&p), inside(&q));
            if pin {
                push(&mut next, &mut out, p);
            }
            if pin != qin {
                let s = (limit - sign * p[axis]) / (sign * (q[axis] - p[axis]));
                push(
                    &mut next,
                    &mut out,
                    std::array::from_fn(|k| p[k] + s * (q[k] - p[k])),
                );
            }
        }
        if out == 0 {
            return None;
        }
        len = out;
        poly[..len].copy_from_slice(&next[..len]);
    }
    let mut lo = (f64::INFINITY, poly[0]);
    let mut hi = f64::NEG_INFINITY;
    for p in &poly[..len] {
        if p[0] < lo.0 {
            lo = (p[0], *p);
        }
        hi = hi.max(p[0]);
    }
    Some((lo.0, hi, lo.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_inside_the_rectangle_keeps_its_corners() {
        let tri = [[1.0, 0.0, 0.0], [2.0, 0.1, 0.0], [3.0, 0.0, 0.1]];
        let (lo, hi, at) = clipped_depths(&tri, [1.0, 1.0]).unwrap();
        assert_eq!((lo, hi, at), (1.0, 3.0, tri[0]));
    }

    #[test]
    fn a_clipped_triangle_has_its_least_depth_on_the_rectangle() {
        // Depth grows with u; the part inside |u| <= 1 starts at u = -1.
        let tri = [[-4.0, -5.0, 0.0], [6.0, 5.0, -1.0], [6.0, 5.0, 1.0]];
        let (lo, hi, at) = clipped_depths(&tri, [1.0, 1.0]).unwrap();
        assert!(
            (lo - 0.0).abs() < 1e-12 && (hi - 2.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert!((at[1] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_triangle_beside_the_rectangle_is_not_met() {
        let tri = [[1.0, 2.0, 0.0], [1.0, 3.0, 0.0], [1.0, 2.0, 1.0]];
        assert!(clipped_depths(&tri, [1.0, 1.0]).is_none());
    }
}
