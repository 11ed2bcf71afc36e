//! Step B: interaction forces along the postulated normals `e_i` (eqs (15)-(20);
//! docs/method.md, "Interaction forces" and "The pseudo-inverse variant and its known
//! failure").
//!
//! Finger i's interaction force is `−F_iI e_i` with `F_iI ≥ L_i ≥ 0` (a squeeze),
//! subject to eq (16) `E F_I = 0`, `E = [e_1 … e_n]`, of rank `k`. Because the
//! origin is the centroid, `d = (|p_i|)` always solves eq (16) with positive entries.

use super::{Real, Vec3};

/// Two postulated normals closer than this sine of an angle to a common line (or a
/// third this close to their plane) count as dependent when finding `k = rank E`.
pub const RANK_TOL: Real = 1e-9;

/// Why the paper's pseudo-inverse variant found no interaction forces.
pub const PAPER_FAILED: &str = "the paper's pseudo-inverse interaction direction (F_1I = 1) has \
     a non-positive entry, so no positive scale meets the friction bounds of eq (20); \
     use the combinatorial variant";

/// The rank of `E` and what spans it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rank {
    /// Collinear contacts: every `e_i = ±dir`.
    One { dir: Vec3 },
    /// Coplanar contacts: every `e_i ⊥ normal`.
    Two { normal: Vec3 },
    /// Contacts span space.
    Three,
}

impl Rank {
    /// `k`.
    #[inline]
    pub fn k(&self) -> usize {
        match self {
            Rank::One { .. } => 1,
            Rank::Two { .. } => 2,
            Rank::Three => 3,
        }
    }
}

/// Finds `k = rank [e_1 … e_n]` for unit vectors `e` (non-empty), with [`RANK_TOL`].
/// Assumes the `e_i` are postulated normals about the contacts' centroid, so that
/// `n <= 3` contacts are coplanar with it and only collinearity needs a test (with
/// three, `e_1 ∥ e_2` puts the third on their line too).
#[inline]
pub fn rank(e: &[Vec3]) -> Rank {
    match rank_unnormalised(e) {
        Rank::Two { normal } => Rank::Two {
            normal: unit_normal(&normal),
        },
        r => r,
    }
}

/// [`rank`] with the plane's normal of [`Rank::Two`] left unnormalised (the cross
/// product of two of the `e_i`): the `n − k = 1` path never needs it, so it costs no
/// square root and division there. [`unit_normal`] finishes it.
#[inline]
pub fn rank_unnormalised(e: &[Vec3]) -> Rank {
    let e0 = e[0];
    if e.len() <= 2 {
        return Rank::One { dir: e0 };
    }
    let candidates = if e.len() == 3 { &e[1..2] } else { &e[1..] };
    let mut best = (0.0, Vec3::zeros());
    for ej in candidates {
        let x = e0.cross(ej);
        let s = x.norm_squared();
        if s > best.0 {
            best = (s, x);
        }
    }
    if best.0 <= RANK_TOL * RANK_TOL {
        return Rank::One { dir: e0 };
    }
    let (s, x) = best;
    // |e_i · x / |x|| <= RANK_TOL, squared.
    let tol2 = RANK_TOL * RANK_TOL * s;
    if e.len() == 3 || e.iter().all(|ei| ei.dot(&x).powi(2) <= tol2) {
        Rank::Two { normal: x }
    } else {
        Rank::Three
    }
}

/// The unit normal of a [`rank_unnormalised`] plane normal.
#[inline]
pub fn unit_normal(x: &Vec3) -> Vec3 {
    x * (1.0 / x.norm())
}

/// An equilibrating force resolved on its postulated normal: `a_i = F_eq,i · e_i`,
/// `F_if = |F_eq,i − a_i e_i|` (the general form of eqs (17)-(18), which Method II
/// needs), and the lower bound of eq (20), `L_i = max(F_if / mu_i + a_i, 0)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Resolved {
    pub along: Real,
    pub tangential: Real,
    pub lower: Real,
}

/// Resolves `f_eq` on the unit `e` for the design friction `mu_design`, given as
/// `1 / mu_design` (contacts often share one mu: one division).
#[inline]
pub fn resolve_inv(f_eq: &Vec3, e: &Vec3, inv_mu_design: Real) -> Resolved {
    let along = f_eq.dot(e);
    let tangential = (f_eq - e * along).norm();
    Resolved {
        along,
        tangential,
        lower: (tangential * inv_mu_design + along).max(0.0),
    }
}

/// [`resolve_inv`] for a Method I equilibrating force at the body-frame contact `p`
/// (`|p| = 1 / inv_d`, `e = p inv_d`): its in-plane part `(−k y, k x)` (eq (4)) is
/// perpendicular to `(x, y)`, so `a = F_z z / d` and
/// `F_if² = F_x² + F_y² + (F_z / d)² (x² + y²)`, the scalar form of eqs (17)-(18).
/// Equal to [`resolve_inv`] up to round-off (and without its cancellation of the
/// in-plane terms); a shorter chain of dependent operations before the square root.
#[inline]
pub fn resolve_method_i(f_eq: &Vec3, p: &Vec3, inv_d: Real, inv_mu_design: Real) -> Resolved {
    let fz_d = f_eq.z * inv_d;
    let along = fz_d * p.z;
    let rho2 = p.x * p.x + p.y * p.y;
    let tangential = (f_eq.x * f_eq.x + f_eq.y * f_eq.y + fz_d * fz_d * rho2).sqrt();
    Resolved {
        along,
        tangential,
        lower: (tangential * inv_mu_design + along).max(0.0),
    }
}

/// Scales the direction `d` (positive entries) by the smallest factor meeting every
/// bound, `s = max_i L_i / d_i`: the `n − k = 1` elimination and the radial variant.
/// Given the reciprocals `inv_d_i = 1 / d_i` too, so that it needs no division.
#[inline]
pub fn scale_direction_inv(d: &[Real], inv_d: &[Real], lower: &[Real], out: &mut [Real]) {
    let s = inv_d
        .iter()
        .zip(lower)
        .fold(0.0, |s: Real, (inv, li)| super::fmax(s, li * inv));
    for (o, di) in out.iter_mut().zip(d) {
        *o = s * di;
    }
}

/// The combinatorial variant: for every set of `n − k` fingers at their bounds, solve
/// the other `k` from eq (16); keep the solutions meeting every bound and write the
/// one with the smallest maximum (ties: the smallest sum). Returns `false`, writing
/// nothing, if no vertex was valid (only by round-off; the feasible set is a pointed
/// polyhedron, so a vertex exists).
///
/// With `y = F_I − L` on the free set R, eq (16) reads `E_R y = −Σ_i L_i e_i`, so
/// each vertex is a 1×1, 2×2 or 3×3 solve.
pub fn combinatorial(e: &[Vec3], lower: &[Real], rank: &Rank, out: &mut [Real]) -> bool {
    let n = e.len();
    let w = e
        .iter()
        .zip(lower)
        .fold(Vec3::zeros(), |acc, (ei, li)| acc + ei * *li);
    let t = -w;
    let scale = lower.iter().fold(t.norm(), |s: Real, l| s.max(*l));
    let tol = 1e-10 * scale;
    let mut best: Option<(Real, Real, [usize; 3], [Real; 3])> = None;
    let mut consider = |idx: [usize; 3], y: [Real; 3], k: usize| {
        if y[..k].iter().any(|v| !(*v >= -tol)) {
            return;
        }
        let y = y.map(|v| v.max(0.0));
        let mut max: Real = 0.0;
        for (i, l) in lower.iter().enumerate() {
            let extra = (0..k).find(|j| idx[*j] == i).map_or(0.0, |j| y[j]);
            max = max.max(l + extra);
        }
        let sum: Real = y[..k].iter().sum();
        let better = match &best {
            None => true,
            Some((bm, bs, _, _)) => {
                let eps = 1e-12 * bm.max(scale);
                max < bm - eps || (max <= bm + eps && sum < *bs)
            }
        };
        if better {
            best = Some((max, sum, idx, y));
        }
    };
    match rank {
        Rank::One { .. } => {
            for a in 0..n {
                consider([a, 0, 0], [t.dot(&e[a]), 0.0, 0.0], 1);
            }
        }
        Rank::Two { normal } => {
            for a in 0..n {
                for b in a + 1..n {
                    let det = e[a].cross(&e[b]).dot(normal);
                    if det.abs() <= 1e-12 {
                        continue;
                    }
                    let inv = 1.0 / det;
                    let ya = t.cross(&e[b]).dot(normal) * inv;
                    let yb = e[a].cross(&t).dot(normal) * inv;
                    consider([a, b, 0], [ya, yb, 0.0], 2);
                }
            }
        }
        Rank::Three => {
            for a in 0..n {
                for b in a + 1..n {
                    let ab = e[a].cross(&e[b]);
                    for c in b + 1..n {
                        let bc = e[b].cross(&e[c]);
                        let det = e[a].dot(&bc);
                        if det.abs() <= 1e-12 {
                            continue;
                        }
                        // Cramer's rule with triple products.
                        let inv = 1.0 / det;
                        let ya = t.dot(&bc) * inv;
                        let yb = t.dot(&e[c].cross(&e[a])) * inv;
                        let yc = t.dot(&ab) * inv;
                        consider([a, b, c], [ya, yb, yc], 3);
                    }
                }
            }
        }
    }
    let Some((_, _, idx, y)) = best else {
        return false;
    };
    out[..n].copy_from_slice(lower);
    for j in 0..rank.k() {
        out[idx[j]] += y[j];
    }
    true
}

/// The paper's variant for `n − k > 1`: `F_1I = 1`, the others the minimum-norm
/// solution of `[e_2 … e_n] v = −e_1` (pseudo-inverse), then scaled by the smallest
/// factor meeting every bound. Fails when an entry is not positive where it must be.
pub fn paper(e: &[Vec3], lower: &[Real], out: &mut [Real]) -> Result<(), &'static str> {
    let n = e.len();
    // Minimum-norm solution v = Eᵀ (E Eᵀ)⁺ b over the columns 2..n.
    let mut m = nalgebra::Matrix3::<Real>::zeros();
    for ei in &e[1..] {
        m += ei * ei.transpose();
    }
    let eig = nalgebra::SymmetricEigen::new(m);
    let lmax = eig
        .eigenvalues
        .iter()
        .fold(0.0, |a: Real, v| a.max(v.abs()));
    let b = -e[0];
    let mut z = Vec3::zeros();
    for j in 0..3 {
        let l = eig.eigenvalues[j];
        if l.abs() > 1e-12 * lmax {
            let vj: Vec3 = eig.eigenvectors.column(j).into();
            z += vj * (vj.dot(&b) / l);
        }
    }
    let mut v = [0.0; super::MAX_CONTACTS];
    v[0] = 1.0;
    for i in 1..n {
        v[i] = e[i].dot(&z);
    }
    let vmax = v[..n].iter().fold(0.0, |a: Real, x| a.max(x.abs()));
    let eps = 1e-12 * vmax;
    let mut s: Real = 0.0;
    for i in 0..n {
        if v[i] < -eps || (v[i] <= eps && lower[i] > 0.0) {
            return Err(PAPER_FAILED);
        }
        if v[i] > eps {
            s = s.max(lower[i] / v[i]);
        }
    }
    for i in 0..n {
        out[i] = s * v[i].max(0.0);
    }
    Ok(())
}
