//! Step A: equilibrating forces in the body frame, by the closed forms of the paper
//! (eq (4) for Method I, eqs (10)-(12) for Method II, read and corrected as in
//! docs/method.md, "Method I" and "Method II and the eq (12) correction") and the
//! closed form of eq (8)'s pseudo-inverse. No general pseudo-inverse here: the
//! tests check these against an SVD pseudo-inverse of eqs (2), (8) and (9).
//!
//! All functions take body-frame contacts `p` (origin at their centroid, `Z_B` along
//! the wrench axis), so `Σ x_i = Σ y_i = Σ z_i = 0`, which is what makes the
//! closed forms short.

use super::{Method, Real, Vec3};

/// Contacts within this fraction of the spread (`Σ|p_i|²`) of a line or plane count
/// as on it (squared quantities, so about 1e-9 in distance).
pub const DEGENERATE_TOL: Real = 1e-18;

/// Why step A cannot supply the load.
pub mod reason {
    /// Every contact on one line parallel to the axis, with a moment about the axis.
    pub const ON_AXIS: &str = "every contact lies on one line parallel to the load's wrench axis, \
         so no finger force can supply the moment about the axis";
    /// Method II, collinear non-planar contacts, moment about the axis.
    pub const METHOD_II_COLLINEAR: &str = "method II needs contacts that are not collinear \
         (eq (9) is overdetermined for collinear non-planar contacts): use method I";
}

/// Second moments of the body-frame contacts, `S_ab = Σ a_i b_i`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    pub n: Real,
    pub sxx: Real,
    pub syy: Real,
    pub sxy: Real,
    pub sxz: Real,
    pub syz: Real,
    pub szz: Real,
}

impl Moments {
    /// Computes the second moments of `p`.
    #[inline]
    pub fn of(p: &[Vec3]) -> Moments {
        let mut m = Moments {
            n: p.len() as Real,
            ..Moments::default()
        };
        for q in p {
            m.sxx += q.x * q.x;
            m.syy += q.y * q.y;
            m.sxy += q.x * q.y;
            m.sxz += q.x * q.z;
            m.syz += q.y * q.z;
            m.szz += q.z * q.z;
        }
        m
    }

    /// `nI = Σ (x_i² + y_i²)` of eq (4).
    #[inline]
    pub fn n_i(&self) -> Real {
        self.sxx + self.syy
    }

    /// `Σ |p_i|²`, the scale the degeneracy tolerances are relative to.
    #[inline]
    pub fn spread(&self) -> Real {
        self.sxx + self.syy + self.szz
    }
}

/// Computes the in-plane forces of Method I, eq (4): `F_ix = −c y_i / (nI)`,
/// `F_iy = c x_i / (nI)`, the closed form of eq (2) `G r = (0, 0, c)` by
/// pseudo-inverse. Writes `x, y` of `out` and zeroes `z`.
///
/// Fails when every contact is on the line through the centroid parallel to the
/// axis (`nI ≈ 0`) and `c ≠ 0`.
#[inline]
pub fn method_i_xy(p: &[Vec3], m: &Moments, c: Real, out: &mut [Vec3]) -> Result<(), &'static str> {
    let ni = m.n_i();
    if ni <= DEGENERATE_TOL * m.spread() {
        zero(out);
        return if c == 0.0 {
            Ok(())
        } else {
            Err(reason::ON_AXIS)
        };
    }
    let k = c / ni;
    for (o, q) in out.iter_mut().zip(p) {
        *o = Vec3::new(-k * q.y, k * q.x, 0.0);
    }
    Ok(())
}

/// Computes the in-plane forces of Method II, eqs (10)-(11) (the closed form of eq (9),
/// right-hand side `(0, 0, c, 0, 0)`):
/// `F_ix = c (−y_i S_zz + z_i S_yz) / den`, `F_iy = c (x_i S_zz − z_i S_xz) / den`,
/// `den = nI S_zz − S_yz² − S_xz²`. Planar contacts (`S_zz ≈ 0`) fall back to
/// Method I, which eq (9) then is.
#[inline]
pub fn method_ii_xy(
    p: &[Vec3],
    m: &Moments,
    c: Real,
    out: &mut [Vec3],
) -> Result<(), &'static str> {
    if m.szz <= DEGENERATE_TOL * m.spread() {
        return method_i_xy(p, m, c, out);
    }
    let den = m.n_i() * m.szz - m.syz * m.syz - m.sxz * m.sxz;
    // By Cauchy-Schwarz den >= 0, zero exactly for collinear contacts.
    if den <= 1e-12 * m.n_i() * m.szz {
        zero(out);
        return if c == 0.0 {
            Ok(())
        } else {
            Err(reason::METHOD_II_COLLINEAR)
        };
    }
    let k = c / den;
    for (o, q) in out.iter_mut().zip(p) {
        *o = Vec3::new(
            k * (-q.y * m.szz + q.z * m.syz),
            k * (q.x * m.szz - q.z * m.sxz),
            0.0,
        );
    }
    Ok(())
}

/// Computes the axial forces `F_iz` of eq (8),
/// `[1 …; x_i − x_$ …; y_i − y_$ …] F_z = (f, Σ z_i F_ix, Σ z_i F_iy)`,
/// by the closed form of its pseudo-inverse (minimum-norm `F_z`). Row operations
/// turn the rows into `[1; x_i; y_i]`, orthogonal to each other about the centroid, so
/// `F_iz = f/n + λ_x x_i + λ_y y_i` with `S λ = (Σ z F_x + x_$ f, Σ z F_y + y_$ f)`,
/// `S = [S_xx S_xy; S_xy S_yy]` (pseudo-inverted when the contacts project onto a line).
/// Reads `x, y` of `out`, writes `z`.
#[inline]
pub fn axial_pinv(p: &[Vec3], m: &Moments, xs: Real, ys: Real, f: Real, out: &mut [Vec3]) {
    let (mut bx, mut by) = (0.0, 0.0);
    for (o, q) in out.iter().zip(p) {
        bx += q.z * o.x;
        by += q.z * o.y;
    }
    let (lx, ly) = pinv2_solve(m.sxx, m.sxy, m.syy, bx + xs * f, by + ys * f);
    let f0 = f / m.n;
    for (o, q) in out.iter_mut().zip(p) {
        o.z = f0 + lx * q.x + ly * q.y;
    }
}

/// Computes the axial forces of Method II by eq (12), corrected as in docs/method.md,
/// "Method II and the eq (12) correction" (the paper's form, kept for fidelity and
/// tested equal to [`axial_pinv`], which [`equilibrating`] uses because eq (12)
/// cancels digits when the axis is far away):
/// `F_iz = (f/D)(1 − A x'_i − B y'_i)`, `x' = x − x_$`, `y' = y − y_$`, valid when
/// `Σ z_i F_ix = Σ z_i F_iy = 0` (true of Method II's in-plane forces). Returns
/// `false`, writing nothing, when the contacts project onto a line (a denominator
/// vanishes); [`axial_pinv`] handles that case.
pub fn axial_eq12(p: &[Vec3], xs: Real, ys: Real, f: Real, out: &mut [Vec3]) -> bool {
    let (mut sx, mut sy, mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for q in p {
        let (x, y) = (q.x - xs, q.y - ys);
        sx += x;
        sy += y;
        sxx += x * x;
        syy += y * y;
        sxy += x * y;
    }
    let n = p.len() as Real;
    let cs = sxx * syy - sxy * sxy;
    if !(syy > 0.0) || !(cs > 1e-12 * sxx * syy) {
        return false;
    }
    let a = (sx * syy - sxy * sy) / cs;
    let b = (sy - a * sxy) / syy;
    let d = n - sy * sy / syy - a * (sx - sxy * sy / syy);
    if !(d.abs() > 1e-12 * n) {
        return false;
    }
    let k = f / d;
    for (o, q) in out.iter_mut().zip(p) {
        o.z = k * (1.0 - a * (q.x - xs) - b * (q.y - ys));
    }
    true
}

/// Computes the equilibrating forces of step A in the body frame, writing `out`.
///
/// # Arguments
/// - `p`: body-frame contacts (centroid at the origin).
/// - `xs, ys`: where the wrench axis crosses `z_B = 0`.
/// - `f, c`: the load force and the moment about the axis.
// Always inlined: called once per evaluation, and inside the hot path's copy for a
// given n its loops unroll.
#[inline(always)]
pub fn equilibrating(
    p: &[Vec3],
    xs: Real,
    ys: Real,
    f: Real,
    c: Real,
    method: Method,
    out: &mut [Vec3],
) -> Result<(), &'static str> {
    let m = Moments::of(p);
    match method {
        Method::I => method_i(p, &m, xs, ys, f, c, out)?,
        Method::II => {
            method_ii_xy(p, &m, c, out)?;
            // Eq (12) gives the same F_z (tested), but its A and D are differences of
            // sums that grow with (x_$² + y_$²)², so it loses digits when the axis
            // passes far from the contacts (1e-7 relative at 13 m from a 1 m grasp).
            // The centroid form of eq (8) has no such cancellation, and is cheaper.
            axial_pinv(p, &m, xs, ys, f, out);
        }
    }
    Ok(())
}

/// [`method_i_xy`] then [`axial_pinv`] in one pass over the contacts: with
/// `F_ix = −k y_i`, `F_iy = k x_i` (`k = c / nI`), the right-hand side of eq (8) is
/// `Σ z_i F_ix = −k S_yz`, `Σ z_i F_iy = k S_xz`, known from the moments.
#[inline(always)]
fn method_i(
    p: &[Vec3],
    m: &Moments,
    xs: Real,
    ys: Real,
    f: Real,
    c: Real,
    out: &mut [Vec3],
) -> Result<(), &'static str> {
    let ni = m.n_i();
    let k = if ni <= DEGENERATE_TOL * m.spread() {
        if c != 0.0 {
            zero(out);
            return Err(reason::ON_AXIS);
        }
        0.0
    } else {
        c / ni
    };
    let (lx, ly) = pinv2_solve(m.sxx, m.sxy, m.syy, -k * m.syz + xs * f, k * m.sxz + ys * f);
    let f0 = f / m.n;
    for (o, q) in out.iter_mut().zip(p) {
        *o = Vec3::new(-k * q.y, k * q.x, f0 + lx * q.x + ly * q.y);
    }
    Ok(())
}

/// Solves `[a b; b d] λ = r` by pseudo-inverse: the inverse when well conditioned,
/// the rank-1 pseudo-inverse when the matrix is (nearly) singular, zero when it is zero.
#[inline]
fn pinv2_solve(a: Real, b: Real, d: Real, r0: Real, r1: Real) -> (Real, Real) {
    let tr = a + d;
    let det = a * d - b * b;
    if det > 1e-12 * tr * tr {
        let inv = 1.0 / det;
        ((d * r0 - b * r1) * inv, (a * r1 - b * r0) * inv)
    } else if tr > 0.0 {
        // Rank 1: eigenvector of the larger eigenvalue (≈ tr) at angle θ.
        let theta = 0.5 * (2.0 * b).atan2(a - d);
        let (s, co) = theta.sin_cos();
        let t = (co * r0 + s * r1) / tr;
        (co * t, s * t)
    } else {
        (0.0, 0.0)
    }
}

#[inline]
fn zero(out: &mut [Vec3]) {
    out.iter_mut().for_each(|o| *o = Vec3::zeros());
}
