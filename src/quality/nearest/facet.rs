//! The facet planes of the nearest-facet method: made from 6 points, or from the two planes
//! at a ridge (the pencil), each carrying a bound on how far it passes from its own vertices.

use crate::force::Real;

pub(super) type V6 = [Real; 6];

/// A point counts as beyond a plane when farther than this (the points are scaled to a
/// largest norm of 1). Points within it are coplanar: the pyramid edges of one contact lie
/// on a 2-D plane, so exact ties are the rule, not the exception.
pub(super) const PLANE_TOL: Real = 1e-12;
/// A new facet whose 6 points are affinely dependent to this relative tolerance is refused
/// (its normal would be unreliable); the caller joggles the points (`quality::joggle`).
const DEGENERATE_TOL: Real = 1e-8;
/// A plane must pass this close to its own 6 vertices (by its bound), or it is made again
/// from the points.
const RESIDUAL_TOL: Real = 1e-13;
/// The unit roundoff.
const U: Real = Real::EPSILON / 2.0;

/// Summed as a tree: three additions deep instead of five (the hot loops wait on it).
#[inline]
pub(super) fn dot(a: &V6, b: &V6) -> Real {
    ((a[0] * b[0] + a[1] * b[1]) + (a[2] * b[2] + a[3] * b[3])) + (a[4] * b[4] + a[5] * b[5])
}

#[inline]
pub(super) fn sub(a: &V6, b: &V6) -> V6 {
    std::array::from_fn(|i| a[i] - b[i])
}

/// `v -= (q.v) q`, twice over the basis: once is not enough for nearly dependent vectors.
pub(super) fn orthogonalise(v: &mut V6, basis: &[V6]) {
    for _ in 0..2 {
        for q in basis {
            let c = dot(q, v);
            for i in 0..6 {
                v[i] -= c * q[i];
            }
        }
    }
}

/// A facet's plane `normal.x = offset`, the normal outward and of unit length, so `offset`
/// is the origin's signed distance (positive inside). `resid` bounds `|normal.v - offset|`
/// over the facet's 6 vertices `v`, rounding included. `depth` is how far the interior
/// point that orients the facets lies beneath it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plane {
    pub normal: V6,
    pub offset: Real,
    pub resid: Real,
    pub depth: Real,
}

impl Plane {
    /// How far `p` is beyond the plane (negative beneath).
    #[inline]
    pub fn beyond(&self, p: &V6) -> Real {
        dot(p, &self.normal) - self.offset
    }
}

/// The plane through the points `verts`, oriented away from the interior point `inner`;
/// `None` when the points are affinely dependent to [`DEGENERATE_TOL`] or `inner` is on it.
pub(super) fn make_facet(pts: &[V6], verts: &[u16; 6], inner: &V6) -> Option<Plane> {
    let p0 = pts[verts[0] as usize];
    let mut basis = [[0.0; 6]; 5];
    for k in 0..5 {
        let d = sub(&pts[verts[k + 1] as usize], &p0);
        let len = dot(&d, &d).sqrt();
        let mut q = d;
        orthogonalise(&mut q, &basis[..k]);
        let r = dot(&q, &q).sqrt();
        if !(r > DEGENERATE_TOL * len) {
            return None;
        }
        basis[k] = q.map(|v| v / r);
    }
    // The coordinate axis least in the facet's span has a residual of at least 1/sqrt(6).
    let k = (0..6)
        .min_by(|&a, &b| {
            let wa: Real = basis.iter().map(|q| q[a] * q[a]).sum();
            let wb: Real = basis.iter().map(|q| q[b] * q[b]).sum();
            wa.total_cmp(&wb)
        })
        .unwrap_or(0);
    let mut n = [0.0; 6];
    n[k] = 1.0;
    orthogonalise(&mut n, &basis);
    let len = dot(&n, &n).sqrt();
    if !(len > 0.1) {
        return None;
    }
    n = n.map(|v| v / len);
    let heights: [Real; 6] = std::array::from_fn(|i| dot(&n, &pts[verts[i] as usize]));
    let mut offset = heights.iter().sum::<Real>() / 6.0;
    // Each height and the difference are within 16 U of exact (norms at most 1).
    let resid = heights
        .iter()
        .fold(0.0, |m: Real, h| m.max((h - offset).abs()))
        + 16.0 * U;
    let side = offset - dot(&n, inner);
    if !(side.abs() > PLANE_TOL) {
        return None;
    }
    if side < 0.0 {
        n = n.map(|v| -v);
        offset = -offset;
    }
    Some(Plane {
        normal: n,
        offset,
        resid,
        depth: side.abs(),
    })
}

/// The plane through a horizon ridge and the new point `s`, from the planes of the two
/// facets at that ridge (every hyperplane through the ridge is a combination of them):
/// `beyond > 0` is how far `s` is beyond the visible facet's plane `a` (as computed),
/// `beneath` how far beneath the kept facet's `b` (slightly negative when within the
/// tolerance beyond it). About 30 flops against several hundred for the plane from the
/// points. `None` when the combination is unreliable or its residual bound exceeds
/// [`RESIDUAL_TOL`] (then the points decide).
///
/// The bound needs no dot product. On the ridge's 5 vertices the exact combination misses
/// by at most `beneath * a.resid + beyond * b.resid`; at `s` it misses by the rounding of
/// the two distances (each within 14 U) and, when `beneath` was clamped to 0, by `beyond`
/// times how far `s` is beyond `b`. Forming the combination adds 4.1 U per unit of weight
/// and normalising about 2 U; the constants below are rounded up.
#[inline]
pub(super) fn pencil_facet(a: &Plane, b: &Plane, beyond: Real, beneath: Real) -> Option<Plane> {
    let over = (-beneath).max(0.0);
    let beneath = beneath.max(0.0);
    let mut n: V6 = std::array::from_fn(|i| beneath * a.normal[i] + beyond * b.normal[i]);
    let offset = beneath * a.offset + beyond * b.offset;
    let len = dot(&n, &n).sqrt();
    // Both weights small: s is nearly on the ridge, and the combination is unreliable.
    if !(len > 1e-6) {
        return None;
    }
    let inv = 1.0 / len;
    let resid =
        (beneath * a.resid + beyond * b.resid + beyond * over + 20.0 * U * (beyond + beneath))
            * inv
            + 8.0 * U;
    if !(resid <= RESIDUAL_TOL) {
        return None;
    }
    for v in &mut n {
        *v *= inv;
    }
    Some(Plane {
        normal: n,
        offset: offset * inv,
        resid,
        // The same combination of the two depths, to rounding: no dot product.
        depth: (beneath * a.depth + beyond * b.depth) * inv,
    })
}

/// The 7 facet planes of the simplex `q` at once, `planes[j]` leaving out `q[j]`, from the
/// inverse of its edge matrix (the gradients of the barycentric coordinates are the facet
/// normals): a sixth of the work of 7 planes from their points. Each residual is measured
/// on the facet's points. `None` when a pivot is small (then the points decide).
pub(super) fn simplex_facets(q: &[V6; 7], inner: &V6) -> Option<[Plane; 7]> {
    // Gauss-Jordan with partial pivoting on [E | I], E's rows the edges q[i + 1] - q[0].
    let mut e: [V6; 6] = std::array::from_fn(|i| sub(&q[i + 1], &q[0]));
    let mut inv: [V6; 6] = std::array::from_fn(|i| std::array::from_fn(|j| (i == j) as u8 as Real));
    let scale = e.iter().fold(0.0, |m: Real, r| m.max(dot(r, r).sqrt()));
    for c in 0..6 {
        let p = (c..6).max_by(|&a, &b| e[a][c].abs().total_cmp(&e[b][c].abs()))?;
        if !(e[p][c].abs() > DEGENERATE_TOL * scale) {
            return None;
        }
        e.swap(c, p);
        inv.swap(c, p);
        let d = 1.0 / e[c][c];
        for j in 0..6 {
            e[c][j] *= d;
            inv[c][j] *= d;
        }
        for r in 0..6 {
            if r != c {
                let f = e[r][c];
                for j in 0..6 {
                    e[r][j] -= f * e[c][j];
                    inv[r][j] -= f * inv[c][j];
                }
            }
        }
    }
    // Barycentric coordinate i + 1 has gradient column i of E^-1; coordinate 0 minus their sum.
    let mut grads = [[0.0; 6]; 7];
    for i in 0..6 {
        for j in 0..6 {
            grads[i + 1][j] = inv[j][i];
            grads[0][j] -= inv[j][i];
        }
    }
    let mut out = [Plane {
        normal: [0.0; 6],
        offset: 0.0,
        resid: 0.0,
        depth: 0.0,
    }; 7];
    for (skip, g) in grads.iter().enumerate() {
        let len = dot(g, g).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        // The coordinate falls outward.
        let n = g.map(|v| -v / len);
        let heights: [Real; 6] =
            std::array::from_fn(|k| dot(&n, &q[if k < skip { k } else { k + 1 }]));
        let offset = heights.iter().sum::<Real>() / 6.0;
        let resid = heights
            .iter()
            .fold(0.0, |m: Real, h| m.max((h - offset).abs()))
            + 16.0 * U;
        let depth = offset - dot(&n, inner);
        if !(depth > PLANE_TOL && resid <= RESIDUAL_TOL) {
            return None;
        }
        out[skip] = Plane {
            normal: n,
            offset,
            resid,
            depth,
        };
    }
    Some(out)
}
