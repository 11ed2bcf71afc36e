//! The closed forms of step A equal the pseudo-inverse solutions of eqs (2), (8) and
//! (9), computed here by nalgebra's SVD pseudo-inverse (tests only; the hot path
//! never forms a pseudo-inverse).

use graspd::force::Vec3;
use graspd::force::equilibrating::{Moments, axial_eq12, axial_pinv, method_i_xy, method_ii_xy};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// Body-frame contacts: random points moved so their centroid is the origin.
fn centred(raw: &[[f64; 3]]) -> Vec<Vec3> {
    let pts: Vec<Vec3> = raw.iter().map(|p| Vec3::from(*p)).collect();
    let c = pts.iter().sum::<Vec3>() / pts.len() as f64;
    pts.iter().map(|p| p - c).collect()
}

/// `A⁺` by nalgebra's SVD, when it can be trusted. At its default tolerance the SVD
/// can stop early and return a wrong decomposition (here on `G` of eq (2) for two
/// contacts, reconstruction error 0.08; dimforge/nalgebra#1172), and on
/// rank-deficient matrices it is sometimes off by 1e-8, so the decompositions of `A`
/// and `Aᵀ` at several tolerances are tried and the pseudo-inverse that best
/// satisfies `A A⁺ A = A` is returned if it does so to 1e-10.
fn svd_pinv(a: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let mut best: Option<(f64, DMatrix<f64>)> = None;
    for transpose in [false, true] {
        for eps in [1e-13, 1e-14, 1e-12, 1e-11] {
            let m = if transpose { a.transpose() } else { a.clone() };
            let Some(svd) = m.try_svd(true, true, eps, 0) else {
                continue;
            };
            let Ok(p) = svd.pseudo_inverse(1e-12) else {
                continue;
            };
            let p = if transpose { p.transpose() } else { p };
            let err = (a * &p * a - a).norm();
            if best.as_ref().is_none_or(|(e, _)| err < *e) {
                best = Some((err, p));
            }
        }
    }
    best.filter(|(err, _)| *err <= 1e-10 * a.norm().max(1.0))
        .map(|(_, p)| p)
}

/// `A⁺ = Aᵀ (A Aᵀ)⁺`, the pseudo-inverse through the symmetric eigen-decomposition of
/// the small `A Aᵀ` (eigenvalues below 1e-12 of the largest dropped).
fn eigen_pinv(a: &DMatrix<f64>) -> DMatrix<f64> {
    let e = nalgebra::SymmetricEigen::new(a * a.transpose());
    let lmax = e.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let inv = e
        .eigenvalues
        .map(|l| if l > 1e-12 * lmax { 1.0 / l } else { 0.0 });
    a.transpose() * &e.eigenvectors * DMatrix::from_diagonal(&inv) * e.eigenvectors.transpose()
}

/// `A⁺ b` by both pseudo-inverses (the SVD one when trusted), and the tolerance a
/// comparison with them deserves: round-off grows like `κ² ε` with the condition
/// number `κ` of `A` (the eigen route squares it), so `max(1e-9, 1e-14 κ²)`.
fn pinv_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> (DVector<f64>, f64) {
    let x = eigen_pinv(a) * b;
    let e = nalgebra::SymmetricEigen::new(a * a.transpose());
    let (lmin, lmax) = e
        .eigenvalues
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    let kappa2 = if lmin > 1e-12 * lmax {
        lmax / lmin
    } else {
        1.0
    };
    let tol = (1e-14 * kappa2).max(1e-9);
    if let Some(p) = svd_pinv(a) {
        let y = p * b;
        let scale = x.amax().max(1e-300);
        assert!(
            (&x - &y).amax() <= tol * scale,
            "pseudo-inverses disagree: {x} vs {y}"
        );
    }
    (x, tol)
}

fn min_singular(a: &DMatrix<f64>) -> f64 {
    // Singular values from the eigenvalues of A Aᵀ (3 × 3 or 5 × 5), which do not
    // depend on the SVD's convergence.
    let e = nalgebra::SymmetricEigen::new(a * a.transpose());
    e.eigenvalues
        .iter()
        .fold(f64::INFINITY, |m, v| m.min(v.max(0.0).sqrt()))
}

/// A pseudo-inverse solution, the tolerance it deserves and the smallest singular
/// value of its matrix.
struct Solved {
    x: DVector<f64>,
    tol: f64,
    smin: f64,
}

fn solved(a: &DMatrix<f64>, b: &DVector<f64>) -> Solved {
    let (x, tol) = pinv_solve(a, b);
    Solved {
        x,
        tol,
        smin: min_singular(a),
    }
}

fn assert_close(got: &[f64], want: &Solved, what: &str) -> Result<(), TestCaseError> {
    let want_x = want.x.as_slice();
    let scale = want_x.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
    for (i, (g, w)) in got.iter().zip(want_x).enumerate() {
        prop_assert!(
            (g - w).abs() <= want.tol * scale,
            "{what}[{i}]: closed {g} vs pinv {w}"
        );
    }
    Ok(())
}

/// Eq (2): `G r = (0, 0, c)`, `G = [1 0 …; 0 1 …; −y_i x_i …]`.
fn eq2(p: &[Vec3], c: f64) -> Solved {
    let n = p.len();
    let g = DMatrix::from_fn(3, 2 * n, |r, j| {
        let (i, comp) = (j / 2, j % 2);
        match (r, comp) {
            (0, 0) | (1, 1) => 1.0,
            (2, 0) => -p[i].y,
            (2, 1) => p[i].x,
            _ => 0.0,
        }
    });
    solved(&g, &DVector::from_vec(vec![0.0, 0.0, c]))
}

/// Eq (9): eq (2) plus the rows `Σ z_i F_ix = 0`, `Σ z_i F_iy = 0`.
fn eq9(p: &[Vec3], c: f64) -> Solved {
    let n = p.len();
    let g = DMatrix::from_fn(5, 2 * n, |r, j| {
        let (i, comp) = (j / 2, j % 2);
        match (r, comp) {
            (0, 0) | (1, 1) => 1.0,
            (2, 0) => -p[i].y,
            (2, 1) => p[i].x,
            (3, 0) | (4, 1) => p[i].z,
            _ => 0.0,
        }
    });
    let w = DVector::from_vec(vec![0.0, 0.0, c, 0.0, 0.0]);
    solved(&g, &w)
}

/// Eq (8): `[1 …; x_i − x_$ …; y_i − y_$ …] F_z = (f, Σ z_i F_ix, Σ z_i F_iy)`.
fn eq8(p: &[Vec3], xs: f64, ys: f64, f: f64, fxy: &[Vec3]) -> Solved {
    let n = p.len();
    let a = DMatrix::from_fn(3, n, |r, i| match r {
        0 => 1.0,
        1 => p[i].x - xs,
        _ => p[i].y - ys,
    });
    let bx: f64 = p.iter().zip(fxy).map(|(q, o)| q.z * o.x).sum();
    let by: f64 = p.iter().zip(fxy).map(|(q, o)| q.z * o.y).sum();
    solved(&a, &DVector::from_vec(vec![f, bx, by]))
}

fn xy(v: &[Vec3]) -> Vec<f64> {
    v.iter().flat_map(|o| [o.x, o.y]).collect()
}

fn zs(v: &[Vec3]) -> Vec<f64> {
    v.iter().map(|o| o.z).collect()
}

fn points(n: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Vec<[f64; 3]>> {
    prop::collection::vec(prop::array::uniform3(-1.0f64..1.0), n)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Eq (4) is eq (2) by pseudo-inverse, and eq (8)'s closed form is its
    /// pseudo-inverse (full row rank: contacts not collinear in projection).
    #[test]
    fn method_i_equals_pseudo_inverse(
        raw in points(2..=8), xs in -2.0f64..2.0, ys in -2.0f64..2.0,
        f in 0.1f64..10.0, c in -5.0f64..5.0,
    ) {
        let p = centred(&raw);
        let m = Moments::of(&p);
        let mut out = vec![Vec3::zeros(); p.len()];
        // Proptest likes exact zeros: contacts on the axis-parallel line through the
        // centroid are the failure case tested below.
        prop_assume!(m.n_i() > 1e-6);
        method_i_xy(&p, &m, c, &mut out).unwrap();
        assert_close(&xy(&out), &eq2(&p, c), "eq (2)")?;
        let want = eq8(&p, xs, ys, f, &out);
        // n = 2 or collinear projections make eq (8) rank deficient: there the
        // system is inconsistent in general and the grasp infeasible, so only the
        // full-rank case is compared.
        if p.len() >= 3 && want.smin > 1e-3 {
            axial_pinv(&p, &m, xs, ys, f, &mut out);
            assert_close(&zs(&out), &want, "eq (8)")?;
        }
    }

    /// Eqs (10)-(11) are eq (9) by pseudo-inverse; eq (12) (as corrected) and the
    /// closed form of eq (8) both equal eq (8)'s pseudo-inverse with rhs `(f, 0, 0)`.
    #[test]
    fn method_ii_equals_pseudo_inverse(
        raw in points(3..=8), xs in -2.0f64..2.0, ys in -2.0f64..2.0,
        f in 0.1f64..10.0, c in -5.0f64..5.0,
    ) {
        let p = centred(&raw);
        let m = Moments::of(&p);
        let want = eq9(&p, c);
        prop_assume!(want.smin > 1e-3);
        let mut out = vec![Vec3::zeros(); p.len()];
        method_ii_xy(&p, &m, c, &mut out).unwrap();
        assert_close(&xy(&out), &want, "eq (9)")?;
        let want_z = eq8(&p, xs, ys, f, &out);
        prop_assume!(want_z.smin > 1e-3);
        prop_assert!(axial_eq12(&p, xs, ys, f, &mut out));
        assert_close(&zs(&out), &want_z, "eq (12)")?;
        axial_pinv(&p, &m, xs, ys, f, &mut out);
        assert_close(&zs(&out), &want_z, "eq (8) closed form, method II")?;
    }

    /// Planar contacts: eq (9) loses its two extra rows and Method II is Method I.
    #[test]
    fn method_ii_is_method_i_for_planar_contacts(raw in points(3..=8), c in -5.0f64..5.0) {
        let flat: Vec<[f64; 3]> = raw.iter().map(|p| [p[0], p[1], 0.0]).collect();
        let p = centred(&flat);
        let m = Moments::of(&p);
        let (mut a, mut b) = (vec![Vec3::zeros(); p.len()], vec![Vec3::zeros(); p.len()]);
        method_i_xy(&p, &m, c, &mut a).unwrap();
        method_ii_xy(&p, &m, c, &mut b).unwrap();
        prop_assert_eq!(&a, &b);
        assert_close(&xy(&b), &eq9(&p, c), "eq (9), planar")?;
    }
}

/// Contacts whose projections are collinear (consistent right-hand side): the
/// rank-1 branch of eq (8)'s closed form is still the pseudo-inverse solution.
#[test]
fn eq8_rank_deficient_consistent_case() {
    // Projections on the x axis, axis through the centroid, no in-plane forces.
    let p = centred(&[[-1.0, 0.0, 0.3], [0.2, 0.0, -0.1], [0.8, 0.0, 0.5]]);
    let m = Moments::of(&p);
    let mut out = vec![Vec3::zeros(); 3];
    let want = eq8(&p, 0.0, 0.0, 2.0, &out);
    axial_pinv(&p, &m, 0.0, 0.0, 2.0, &mut out);
    for (g, w) in zs(&out).iter().zip(want.x.iter()) {
        assert!((g - w).abs() < 1e-12, "{g} vs {w}");
    }
}

/// Every contact on the axis-parallel line through the centroid with `c ≠ 0`.
#[test]
fn method_i_on_axis_fails_with_reason() {
    let p = centred(&[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, 0.5]]);
    let m = Moments::of(&p);
    let mut out = vec![Vec3::zeros(); 3];
    let err = method_i_xy(&p, &m, 1.0, &mut out).unwrap_err();
    assert!(err.contains("parallel to the load's wrench axis"));
    assert!(method_i_xy(&p, &m, 0.0, &mut out).is_ok());
}
