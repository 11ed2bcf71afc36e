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

/// `A⁺ b` by SVD. nalgebra's default SVD tolerance (5 ε) can stop early and return a
/// wrong decomposition (here on `G` of eq (2) for two contacts, reconstruction error
/// 0.08; dimforge/nalgebra#1172), so the tolerance is 1e-13 and the decomposition is
/// checked before use.
fn svd(a: &DMatrix<f64>) -> nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn> {
    let svd = a
        .clone()
        .try_svd(true, true, 1e-13, 0)
        .expect("svd converges");
    let err = (svd.clone().recompose().unwrap() - a).norm();
    assert!(
        err <= 1e-12 * a.norm().max(1.0),
        "svd reconstruction error {err}"
    );
    svd
}

fn pinv_solve(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    svd(a).pseudo_inverse(1e-12).unwrap() * b
}

fn min_singular(a: &DMatrix<f64>) -> f64 {
    svd(a).singular_values.min()
}

fn assert_close(got: &[f64], want: &[f64], what: &str) -> Result<(), TestCaseError> {
    let scale = want.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        prop_assert!(
            (g - w).abs() <= 1e-9 * scale,
            "{what}[{i}]: closed {g} vs pinv {w}"
        );
    }
    Ok(())
}

/// Eq (2): `G r = (0, 0, c)`, `G = [1 0 …; 0 1 …; −y_i x_i …]`.
fn eq2(p: &[Vec3], c: f64) -> DVector<f64> {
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
    pinv_solve(&g, &DVector::from_vec(vec![0.0, 0.0, c]))
}

/// Eq (9): eq (2) plus the rows `Σ z_i F_ix = 0`, `Σ z_i F_iy = 0`.
fn eq9(p: &[Vec3], c: f64) -> (DVector<f64>, f64) {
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
    (pinv_solve(&g, &w), min_singular(&g))
}

/// Eq (8): `[1 …; x_i − x_$ …; y_i − y_$ …] F_z = (f, Σ z_i F_ix, Σ z_i F_iy)`.
fn eq8(p: &[Vec3], xs: f64, ys: f64, f: f64, fxy: &[Vec3]) -> (DVector<f64>, f64) {
    let n = p.len();
    let a = DMatrix::from_fn(3, n, |r, i| match r {
        0 => 1.0,
        1 => p[i].x - xs,
        _ => p[i].y - ys,
    });
    let bx: f64 = p.iter().zip(fxy).map(|(q, o)| q.z * o.x).sum();
    let by: f64 = p.iter().zip(fxy).map(|(q, o)| q.z * o.y).sum();
    (
        pinv_solve(&a, &DVector::from_vec(vec![f, bx, by])),
        min_singular(&a),
    )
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
        assert_close(&xy(&out), eq2(&p, c).as_slice(), "eq (2)")?;
        let (want, smin) = eq8(&p, xs, ys, f, &out);
        // n = 2 or collinear projections make eq (8) rank deficient: there the
        // system is inconsistent in general and the grasp infeasible, so only the
        // full-rank case is compared.
        if p.len() >= 3 && smin > 1e-3 {
            axial_pinv(&p, &m, xs, ys, f, &mut out);
            assert_close(&zs(&out), want.as_slice(), "eq (8)")?;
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
        let (want, smin) = eq9(&p, c);
        prop_assume!(smin > 1e-3);
        let mut out = vec![Vec3::zeros(); p.len()];
        method_ii_xy(&p, &m, c, &mut out).unwrap();
        assert_close(&xy(&out), want.as_slice(), "eq (9)")?;
        let (want_z, smin8) = eq8(&p, xs, ys, f, &out);
        prop_assume!(smin8 > 1e-3);
        prop_assert!(axial_eq12(&p, xs, ys, f, &mut out));
        assert_close(&zs(&out), want_z.as_slice(), "eq (12)")?;
        axial_pinv(&p, &m, xs, ys, f, &mut out);
        assert_close(&zs(&out), want_z.as_slice(), "eq (8) closed form, method II")?;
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
        assert_close(&xy(&b), eq9(&p, c).0.as_slice(), "eq (9), planar")?;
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
    let (want, _) = eq8(&p, 0.0, 0.0, 2.0, &out);
    axial_pinv(&p, &m, 0.0, 0.0, 2.0, &mut out);
    for (g, w) in zs(&out).iter().zip(want.iter()) {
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
