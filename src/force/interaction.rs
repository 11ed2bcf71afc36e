//! Step B: interaction forces along the postulated normals `e_i` (eqs (15)-(20)).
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
    pub fn k(&self) -> usize {
        match self {
            Rank::One { .. } => 1,
            Rank::Two { .. } => 2,
            Rank::Three => 3,
        }
    }
}

/// Finds `k = rank [e_1 … e_n]` for unit vectors `e` (non-empty), with [`RANK_TOL`].
pub fn rank(e: &[Vec3]) -> Rank {
    let e0 = e[0];
    let mut best = (0.0, Vec3::zeros());
    for ej in &e[1..] {
        let x = e0.cross(ej);
        let s = x.norm_squared();
        if s > best.0 {
            best = (s, x);
        }
    }
    if best.0 <= RANK_TOL * RANK_TOL {
        return Rank::One { dir: e0 };
    }
    let normal = best.1 / best.0.sqrt();
    if e.iter().all(|ei| ei.dot(&normal).abs() <= RANK_TOL) {
        Rank::Two { normal }
    } else {
        Rank::Three
    }
}

/// Returns the lower bound of eq (20), `L_i = max(F_if / mu_i + a_i, 0)`, with
/// `a_i = F_eq,i · e_i` and `F_if = |F_eq,i − a_i e_i|` (the general form of
/// eqs (17)-(18), which Method II needs).
pub fn lower_bound(f_eq: &Vec3, e: &Vec3, mu_design: Real) -> Real {
    let a = f_eq.dot(e);
    let tangential = (f_eq - e * a).norm();
    (tangential / mu_design + a).max(0.0)
}

/// Scales the direction `d` (positive entries) by the smallest factor meeting every
/// bound, `s = max_i L_i / d_i`: the `n − k = 1` elimination and the radial variant.
pub fn scale_direction(d: &[Real], lower: &[Real], out: &mut [Real]) {
    let s = d
        .iter()
        .zip(lower)
        .fold(0.0, |s: Real, (di, li)| s.max(li / di));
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
                    let ya = t.cross(&e[b]).dot(normal) / det;
                    let yb = e[a].cross(&t).dot(normal) / det;
                    consider([a, b, 0], [ya, yb, 0.0], 2);
                }
            }
        }
        Rank::Three => {
            for a in 0..n {
                for b in a + 1..n {
                    let bxc_row = e[b];
                    for c in b + 1..n {
                        let bc = bxc_row.cross(&e[c]);
                        let det = e[a].dot(&bc);
                        if det.abs() <= 1e-12 {
                            continue;
                        }
                        let ya = t.dot(&bc) / det;
                        let yb = t.dot(&e[c].cross(&e[a])) / det;
                        let yc = t.dot(&e[a].cross(&e[b])) / det;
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
