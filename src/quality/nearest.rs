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
/// A plane made from its neighbours' planes must pass this close to its own 6 vertices, or it
/// is made again from the points.
const RESIDUAL_TOL: Real = 1e-13;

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
    /// `neighbours[k]`: the facet across the ridge without `verts[k]`.
    neighbours: [u32; 6],
    alive: bool,
}

/// No facet (a neighbour not yet known).
const NONE: u32 = u32::MAX;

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
        neighbours: [NONE; 6],
        alive: true,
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

/// The plane through a horizon ridge and `s`, from the planes of the two facets at that ridge
/// (every hyperplane through the ridge is a combination of them): `beyond > 0` is how far `s`
/// is beyond the visible facet `a`, `beneath >= 0` how far beneath the kept facet `b`. About
/// 40 flops against several hundred for the plane from the points; `None` when the result
/// does not pass within [`RESIDUAL_TOL`] of its own vertices (then the points decide).
fn pencil_facet(
    pts: &[V6],
    verts: [u32; 6],
    a: &Facet,
    b: &Facet,
    beyond: Real,
    beneath: Real,
) -> Option<Facet> {
    let mut n: V6 = std::array::from_fn(|i| beneath * a.normal[i] + beyond * b.normal[i]);
    let mut offset = beneath * a.offset + beyond * b.offset;
    let len = dot(&n, &n).sqrt();
    // Both weights small: s is nearly on the ridge, and the combination is unreliable.
    if !(len > 1e-6) {
        return None;
    }
    n = n.map(|v| v / len);
    offset /= len;
    if verts
        .iter()
        .any(|&v| !((dot(&n, &pts[v as usize]) - offset).abs() <= RESIDUAL_TOL))
    {
        return None;
    }
    Some(Facet {
        verts,
        normal: n,
        offset,
        neighbours: [NONE; 6],
        alive: true,
    })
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
    // Ridge keys pack 4 vertex indices into 16 bits each.
    if points.len() < 7 || points.len() > u16::MAX as usize {
        return Err("fewer than 7 points, or too many");
    }
    // Scaled to a largest norm of 1, so the tolerances are relative and nothing overflows:
    // by the largest coordinate first, so that the norms cannot overflow either.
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
    let pts: Vec<V6> = points.iter().map(|p| p.map(|v| v / big / norm)).collect();
    if !(scale > 0.0 && scale.is_finite() && pts.iter().flatten().all(|v| v.is_finite())) {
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
    let mut facets: Vec<Facet> = Vec::with_capacity(512);
    for &v in &simplex {
        used[v as usize] = true;
    }
    // Facet `skip` leaves out simplex vertex `skip`; across its vertex `v` lies the facet
    // that leaves out `v`.
    for skip in 0..7 {
        let mut verts: Vec<u32> = (0..7).filter(|&k| k != skip).map(|k| simplex[k]).collect();
        verts.sort_unstable();
        let verts: [u32; 6] = std::array::from_fn(|k| verts[k]);
        let mut f = make_facet(&pts, verts, &inner).ok_or("a flat initial facet")?;
        for k in 0..6 {
            let across = simplex
                .iter()
                .position(|&v| v == verts[k])
                .ok_or("no vertex")?;
            f.neighbours[k] = across as u32;
        }
        facets.push(f);
    }
    let mut visible: Vec<u32> = Vec::with_capacity(128);
    let mut horizon: Vec<(u32, usize)> = Vec::with_capacity(128);
    let mut ridges: Vec<(u64, u32, usize)> = Vec::with_capacity(512);
    // (key, facet, slot, paired); `u64::MAX` is no key (4 distinct 16-bit indices never are).
    const EMPTY: (u64, u32, u8, bool) = (u64::MAX, 0, 0, false);
    let mut table: Vec<(u64, u32, u8, bool)> = Vec::with_capacity(1024);
    // Every step adds an unused point, so this many steps cannot be exceeded.
    for _ in 0..=pts.len() {
        let (fi, near) = facets
            .iter()
            .enumerate()
            .filter(|(_, f)| f.alive)
            .min_by(|a, b| a.1.offset.total_cmp(&b.1.offset))
            .ok_or("no facets")?;
        let (si, reach) = support(&pts, &near.normal)?;
        if reach <= near.offset + PLANE_TOL {
            // The answer's plane from its points, not from the chain of combinations.
            let exact = make_facet(&pts, near.verts, &inner).ok_or("a flat nearest facet")?;
            let (_, reach) = support(&pts, &exact.normal)?;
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
        let s = pts[si];
        let beyond = |f: &Facet| dot(&s, &f.normal) - f.offset;
        // Every facet that sees s goes; the kept facets across their ridges form the horizon.
        visible.clear();
        for (i, f) in facets.iter_mut().enumerate() {
            if f.alive && dot(&s, &f.normal) - f.offset > PLANE_TOL {
                f.alive = false;
                visible.push(i as u32);
            }
        }
        if !visible.contains(&(fi as u32)) {
            return Err("the nearest facet does not see its support point");
        }
        horizon.clear();
        for &v in &visible {
            for k in 0..6 {
                let h = facets[v as usize].neighbours[k];
                if facets.get(h as usize).ok_or("a missing neighbour")?.alive {
                    horizon.push((v, k));
                }
            }
        }
        if horizon.len() < 6 {
            return Err("a horizon too small to close the polytope");
        }
        used[si] = true;
        ridges.clear();
        for &(v, k) in &horizon {
            let gone = facets[v as usize];
            let h = gone.neighbours[k];
            let kept = facets[h as usize];
            let verts = replaced(&gone.verts, k, si as u32);
            let a = beyond(&gone);
            let b = -beyond(&kept);
            let mut f = match pencil_facet(&pts, verts, &gone, &kept, a, b.max(0.0)) {
                Some(f) => f,
                None => make_facet(&pts, verts, &inner).ok_or("a degenerate facet")?,
            };
            // Checking every vertex against every new facet cost 40% of the time and never
            // fired in the tests; the topology checks (one-sided neighbours, unpaired ridges)
            // and the final support check of the answer's plane remain.
            if !(f.offset - dot(&f.normal, &inner) > PLANE_TOL) {
                return Err("a new facet is not supporting");
            }
            let id = facets.len() as u32;
            let at_s = verts.iter().position(|&u| u == si as u32).unwrap_or(0);
            f.neighbours[at_s] = h;
            let back = facets[h as usize]
                .neighbours
                .iter()
                .position(|&u| u == v)
                .ok_or("a one-sided neighbour")?;
            facets[h as usize].neighbours[back] = id;
            for k in 0..6 {
                if k != at_s {
                    ridges.push((ridge_key(&verts, k, at_s), id, k));
                }
            }
            facets.push(f);
        }
        // The new facets' ridges through s pair up among themselves: found by an
        // open-addressing table (sorting them took a quarter of the time).
        let bits = (2 * ridges.len())
            .next_power_of_two()
            .max(16)
            .trailing_zeros();
        table.clear();
        table.resize(1 << bits, EMPTY);
        let mut paired = 0;
        for &(key, id, k) in &ridges {
            let mut at = (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> (64 - bits)) as usize;
            loop {
                let slot = &mut table[at];
                if slot.0 == u64::MAX {
                    *slot = (key, id, k as u8, false);
                    break;
                }
                if slot.0 == key {
                    if slot.3 {
                        return Err("a ridge in more than two new facets");
                    }
                    slot.3 = true;
                    let (other, ko) = (slot.1, slot.2 as usize);
                    facets[id as usize].neighbours[k] = other;
                    facets[other as usize].neighbours[ko] = id;
                    paired += 2;
                    break;
                }
                at = (at + 1) & (table.len() - 1);
            }
        }
        if paired != ridges.len() {
            return Err("unpaired new ridges");
        }
    }
    Err("the iteration cap")
}

/// The point farthest along `normal` and how far.
fn support(pts: &[V6], normal: &V6) -> Result<(usize, Real), &'static str> {
    pts.iter()
        .enumerate()
        .map(|(i, p)| (i, dot(p, normal)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or("no points")
}

/// The ridge through s of a new facet, without `verts[skip]`, as a key: the other 4
/// vertices (s left out, as every such ridge has it), 16 bits each.
fn ridge_key(verts: &[u32; 6], skip: usize, at_s: usize) -> u64 {
    let mut key = 0u64;
    for (k, &v) in verts.iter().enumerate() {
        if k != skip && k != at_s {
            key = (key << 16) | v as u64;
        }
    }
    key
}

/// `verts` (sorted) with `verts[k]` replaced by `v`, still sorted.
fn replaced(verts: &[u32; 6], k: usize, v: u32) -> [u32; 6] {
    let mut out = *verts;
    out[k] = v;
    let mut i = k;
    while i > 0 && out[i - 1] > out[i] {
        out.swap(i - 1, i);
        i -= 1;
    }
    while i < 5 && out[i + 1] < out[i] {
        out.swap(i, i + 1);
        i += 1;
    }
    out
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
