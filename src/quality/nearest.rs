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

use super::hull::INSIDE_TOL;
use super::wrench::Wrench;
use crate::force::Real;

/// A point counts as beyond a plane when farther than this (the points are scaled to a
/// largest norm of 1). Points within it are coplanar: the pyramid edges of one contact lie
/// on a 2-D plane, so exact ties are the rule, not the exception.
const PLANE_TOL: Real = 1e-12;
/// A new facet whose 6 points are affinely dependent to this relative tolerance is refused
/// (its normal would be unreliable); the caller falls back to Qhull.
const DEGENERATE_TOL: Real = 1e-8;
/// A polytope vertex beyond a new facet by more than this means the horizon was wrong.
const CONVEX_TOL: Real = 1e-9;

/// Where the origin is, decided without the whole hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Nearest {
    /// Strictly inside (by more than twice [`INSIDE_TOL`] of the largest point norm):
    /// `epsilon` is the distance to the nearest facet plane of the hull.
    Inside { epsilon: Real },
    /// Outside (by more than twice [`INSIDE_TOL`]): some facet plane of the hull separates it.
    Outside,
}

type V6 = [Real; 6];

#[inline]
fn dot(a: &V6, b: &V6) -> Real {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

#[inline]
fn sub(a: &V6, b: &V6) -> V6 {
    std::array::from_fn(|i| a[i] - b[i])
}

/// `v -= (q.v) q`, twice over the basis: once is not enough for nearly dependent vectors.
fn orthogonalise(v: &mut V6, basis: &[V6]) {
    for _ in 0..2 {
        for q in basis {
            let c = dot(q, v);
            for i in 0..6 {
                v[i] -= c * q[i];
            }
        }
    }
}

/// One facet of the polytope: its 6 vertex indices (sorted) and its plane `normal.x = offset`
/// with the outward unit normal, so `offset` is the origin's signed distance (positive inside).
#[derive(Clone, Copy)]
struct Facet {
    verts: [u32; 6],
    normal: V6,
    offset: Real,
}

/// The facet through `verts`, oriented away from the interior point `inner`; `None` when the
/// points are affinely dependent to [`DEGENERATE_TOL`].
fn make_facet(pts: &[V6], verts: [u32; 6], inner: &V6) -> Option<Facet> {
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
    let mut offset = verts
        .iter()
        .map(|&v| dot(&n, &pts[v as usize]))
        .sum::<Real>()
        / 6.0;
    let side = offset - dot(&n, inner);
    if !(side.abs() > PLANE_TOL) {
        return None;
    }
    if side < 0.0 {
        n = n.map(|v| -v);
        offset = -offset;
    }
    Some(Facet {
        verts,
        normal: n,
        offset,
    })
}

/// 7 affinely independent points, chosen greedily far from each other's span (a well-shaped
/// simplex keeps the first facets' planes accurate).
fn initial_simplex(pts: &[V6]) -> Option<[u32; 7]> {
    let n = pts.len() as Real;
    let mut mean = [0.0; 6];
    for p in pts {
        for i in 0..6 {
            mean[i] += p[i] / n;
        }
    }
    let far = |from: &V6, basis: &[V6]| -> Option<(usize, Real)> {
        pts.iter()
            .enumerate()
            .map(|(i, p)| {
                let mut d = sub(p, from);
                orthogonalise(&mut d, basis);
                (i, dot(&d, &d).sqrt())
            })
            .max_by(|a, b| a.1.total_cmp(&b.1))
    };
    let (first, _) = far(&mean, &[])?;
    let p0 = pts[first];
    let mut out = [first as u32; 7];
    let mut basis: Vec<V6> = Vec::with_capacity(6);
    let mut reach = 0.0;
    for k in 1..7 {
        let (i, r) = far(&p0, &basis)?;
        if k == 1 {
            reach = r;
        }
        // The rank was checked, but the caller may not have: refuse a flat set here too.
        if !(r > 1e-9 * reach && r > 0.0) {
            return None;
        }
        let mut d = sub(&pts[i], &p0);
        orthogonalise(&mut d, &basis);
        let len = dot(&d, &d).sqrt();
        basis.push(d.map(|v| v / len));
        out[k] = i as u32;
    }
    Some(out)
}

/// The ridge of a facet without vertex `skip`.
fn ridge(verts: &[u32; 6], skip: usize) -> [u32; 5] {
    let mut r = [0; 5];
    let mut j = 0;
    for (k, &v) in verts.iter().enumerate() {
        if k != skip {
            r[j] = v;
            j += 1;
        }
    }
    r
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
    if points.len() < 7 || points.len() > u32::MAX as usize {
        return Err("fewer than 7 points");
    }
    let scale = points
        .iter()
        .map(|p| p.iter().map(|v| v * v).sum::<Real>().sqrt())
        .fold(0.0, Real::max);
    if !(scale > 0.0 && scale.is_finite()) {
        return Err("a zero or non-finite scale");
    }
    // Scaled to a largest norm of 1, so the tolerances are relative and nothing overflows.
    let pts: Vec<V6> = points.iter().map(|p| p.map(|v| v / scale)).collect();
    if !pts.iter().flatten().all(|v| v.is_finite()) {
        return Err("a non-finite point");
    }
    let simplex = initial_simplex(&pts).ok_or("no 6-D simplex")?;
    let mut inner = [0.0; 6];
    for &v in &simplex {
        for i in 0..6 {
            inner[i] += pts[v as usize][i] / 7.0;
        }
    }
    let mut used = vec![false; pts.len()];
    let mut vertices: Vec<u32> = Vec::with_capacity(pts.len());
    let mut facets: Vec<Facet> = Vec::with_capacity(128);
    for &v in &simplex {
        used[v as usize] = true;
        vertices.push(v);
    }
    for skip in 0..7 {
        let mut verts = [0u32; 6];
        let mut j = 0;
        for (k, &v) in simplex.iter().enumerate() {
            if k != skip {
                verts[j] = v;
                j += 1;
            }
        }
        verts.sort_unstable();
        facets.push(make_facet(&pts, verts, &inner).ok_or("a flat initial facet")?);
    }
    let mut ridges: Vec<[u32; 5]> = Vec::with_capacity(256);
    // Every step adds an unused point, so this many steps cannot be exceeded.
    for _ in 0..=pts.len() {
        let near = facets
            .iter()
            .min_by(|a, b| a.offset.total_cmp(&b.offset))
            .ok_or("no facets")?;
        let (si, reach) = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (i, dot(p, &near.normal)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .ok_or("no points")?;
        if reach <= near.offset + PLANE_TOL {
            let d = near.offset;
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
        let s = pts[si];
        // Remove every facet that sees s; the ridges seen once form the horizon.
        ridges.clear();
        facets.retain(|f| {
            if dot(&s, &f.normal) - f.offset > PLANE_TOL {
                for k in 0..6 {
                    ridges.push(ridge(&f.verts, k));
                }
                false
            } else {
                true
            }
        });
        ridges.sort_unstable();
        let mut i = 0;
        let mut horizon = 0;
        while i < ridges.len() {
            let mut j = i + 1;
            while j < ridges.len() && ridges[j] == ridges[i] {
                j += 1;
            }
            match j - i {
                1 => {
                    ridges[horizon] = ridges[i];
                    horizon += 1;
                }
                2 => {}
                _ => return Err("a ridge in more than two facets"),
            }
            i = j;
        }
        if horizon < 6 {
            return Err("a horizon too small to close the polytope");
        }
        used[si] = true;
        vertices.push(si as u32);
        for r in &ridges[..horizon] {
            let mut verts = [0u32; 6];
            verts[..5].copy_from_slice(r);
            verts[5] = si as u32;
            verts.sort_unstable();
            let f = make_facet(&pts, verts, &inner).ok_or("a degenerate facet")?;
            // Every vertex must stay on the inner side, or the horizon was not a cycle of
            // the visible region's boundary (rounding on near-coplanar points).
            if vertices
                .iter()
                .any(|&v| dot(&pts[v as usize], &f.normal) - f.offset > CONVEX_TOL)
            {
                return Err("a new facet is not supporting");
            }
            facets.push(f);
        }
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
