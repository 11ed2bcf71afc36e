//! Degenerate and invalid grasps answer epsilon 0 with a reason, never a panic; frictionless
//! contacts are never force closure where the mechanics says so.

use super::common::*;
use graspd::force::{Contact, ContactModel, Real, Vec3};
use graspd::quality::{Quality, QualityParams, evaluate, force_closure, graspnet_score};
use rand::RngExt;

fn reason(cs: &[Contact], p: &QualityParams) -> &'static str {
    let q = evaluate(cs, p);
    assert!(!q.force_closure && q.epsilon == 0.0, "{q:?}");
    assert!(!force_closure(cs, p));
    q.reason.expect("a reason")
}

#[test]
fn each_degenerate_grasp_names_its_reason() {
    let p = params(8, 0.05);
    let c = |x: Real, y: Real, z: Real, n: Vec3| Contact::point(Vec3::new(x, y, z), Some(n), 0.5);
    assert_eq!(reason(&[], &p), "no contacts");
    assert_eq!(
        reason(
            &[
                Contact::point(Vec3::x(), None, 0.5),
                c(0.0, 0.0, 1.0, Vec3::z())
            ],
            &p
        ),
        "no normal"
    );
    assert_eq!(
        reason(&[c(0.0, 0.0, 0.05, Vec3::z())], &p),
        "a single contact"
    );
    let mut single = c(0.0, 0.0, 0.05, Vec3::z());
    single.mu = 0.0;
    assert_eq!(reason(&[single], &p), "a single edge");
    assert_eq!(
        reason(
            &[c(0.0, 0.0, 0.05, Vec3::z()), c(0.0, 0.0, -0.05, -Vec3::z())],
            &p
        ),
        "two point contacts"
    );
    let soft = |mut c: Contact| {
        c.model = ContactModel::Soft { gamma: 0.01 };
        c
    };
    assert_eq!(
        reason(
            &[
                soft(c(0.0, 0.0, 0.05, Vec3::z())),
                soft(c(0.0, 0.0, 0.05, -Vec3::x()))
            ],
            &p
        ),
        "coincident contacts"
    );
    // Three point contacts on one line cannot resist a twist about it.
    let line = [
        c(0.0, 0.0, 0.05, Vec3::z()),
        c(0.0, 0.0, -0.05, -Vec3::z()),
        c(0.0, 0.0, 0.01, Vec3::x()),
    ];
    assert_eq!(reason(&line, &p), "collinear contacts");
    // A planar, frictionless grasp: contacts and normals in z = 0.
    let planar: Vec<Contact> = (0..5)
        .map(|k| {
            let a = k as Real * 1.3;
            let u = Vec3::new(a.cos(), a.sin(), 0.0);
            Contact::point(u * 0.05, Some(u), 0.0)
        })
        .collect();
    assert_eq!(reason(&planar, &p), "coplanar contacts");
}

#[test]
fn invalid_inputs_are_reasons_not_panics() {
    let good = [
        on_sphere(0.05, Vec3::x(), 0.5),
        on_sphere(0.05, Vec3::new(-0.5, 0.8, 0.1), 0.5),
        on_sphere(0.05, Vec3::new(-0.5, -0.8, 0.1), 0.5),
    ];
    let p = params(8, 0.05);
    assert!(evaluate(&good, &p).force_closure);
    let bad_params = [
        (
            QualityParams { cone_edges: 2, ..p },
            "fewer than 3 cone edges",
        ),
        (
            QualityParams {
                torque_scale: 0.0,
                ..p
            },
            "a torque scale that is not positive and finite",
        ),
        (
            QualityParams {
                torque_scale: Real::NAN,
                ..p
            },
            "a torque scale that is not positive and finite",
        ),
        (
            QualityParams {
                reference: Vec3::new(Real::INFINITY, 0.0, 0.0),
                ..p
            },
            "a non-finite reference point",
        ),
    ];
    for (bp, why) in bad_params {
        assert_eq!(reason(&good, &bp), why);
        assert_eq!(bp.validate(), Err(why));
    }
    let mut cases: Vec<(Contact, &str)> = Vec::new();
    let mut c = good[0];
    c.position.x = Real::NAN;
    cases.push((c, "a non-finite contact position"));
    let mut c = good[0];
    c.normal = Some(Vec3::zeros());
    cases.push((c, "a zero or non-finite normal"));
    let mut c = good[0];
    c.mu = -0.1;
    cases.push((c, "a negative or non-finite friction coefficient"));
    let mut c = good[0];
    c.model = ContactModel::Soft { gamma: Real::NAN };
    cases.push((c, "a negative or non-finite torsional friction length"));
    for (c, why) in cases {
        for set in [vec![c, good[1]], vec![c, good[1], good[2]]] {
            assert_eq!(reason(&set, &p), why);
            assert_eq!(graspnet_score(&set, &p), None);
        }
    }
}

/// mu = 0 is accepted and modelled: each contact gives the one wrench along its normal.
/// Up to six frictionless wrenches cannot positively span the 6-D wrench space, and on a
/// sphere every normal passes through the centre, so no number of them resists a torque
/// about it.
#[test]
fn frictionless_contacts_are_never_force_closure() {
    let mut rng = rng(41);
    let p = params(8, 0.05);
    for _ in 0..200 {
        let n = rng.random_range(1..7);
        let mut cs = random_grasp(&mut rng, n, 0.0);
        for c in &mut cs {
            c.mu = 0.0;
        }
        let q: Quality = evaluate(&cs, &p);
        assert!(!q.force_closure && q.epsilon == 0.0, "{q:?}");
        assert!(!force_closure(&cs, &p));
    }
    for n in [7, 12, 30] {
        let cs: Vec<Contact> = (0..n)
            .map(|_| on_sphere(0.05, unit_vector(&mut rng), 0.0))
            .collect();
        let q = evaluate(&cs, &p);
        assert!(!q.force_closure && q.epsilon == 0.0, "{q:?}");
        // The same contacts with friction do close.
        let with: Vec<Contact> = cs.iter().map(|c| Contact { mu: 0.5, ..*c }).collect();
        assert!(evaluate(&with, &p).force_closure);
    }
}

/// Extreme but finite inputs answer without a panic and without NaN.
#[test]
fn extreme_values_do_not_panic() {
    let p = params(8, 0.05);
    for scale in [1e-200, 1e-12, 1e12, 1e200] {
        let cs = [
            on_sphere(scale, Vec3::x(), 0.5),
            on_sphere(scale, Vec3::new(-0.5, 0.8, 0.1), 0.5),
            on_sphere(scale, Vec3::new(-0.5, -0.8, 0.1), 0.5),
        ];
        let q = evaluate(&cs, &p);
        assert!(
            q.epsilon.is_finite() && q.volume.is_finite(),
            "{scale}: {q:?}"
        );
        assert_eq!(force_closure(&cs, &p), q.force_closure);
        let huge_mu = [Contact { mu: 1e150, ..cs[0] }, cs[1], cs[2]];
        let q = evaluate(&huge_mu, &p);
        assert!(q.epsilon.is_finite() && q.volume.is_finite(), "{q:?}");
    }
}

/// The SVD count of `affine_rank`, for comparison with its quick full-rank certificate.
fn svd_rank(w: &[[Real; 6]]) -> usize {
    let n = w.len() as Real;
    let mean: Vec<Real> = (0..6)
        .map(|c| w.iter().map(|p| p[c]).sum::<Real>() / n)
        .collect();
    let m = nalgebra::DMatrix::from_fn(w.len(), 6, |r, c| w[r][c] - mean[c]);
    let sv = m.svd(false, false).singular_values;
    let max = sv.iter().cloned().fold(0.0, Real::max);
    sv.iter()
        .filter(|&&s| s > graspd::quality::hull::RANK_TOL * max)
        .count()
}

#[test]
fn quick_full_rank_certificate_agrees_with_the_svd() {
    // Random sets squashed along one axis by 1 down to 1e-12 (not near the SVD's own
    // threshold of 1e-9, where its rounding decides): the certificate must never answer 6
    // where the SVD counts fewer.
    let mut rng = rng(77);
    for i in 0..400 {
        let k = 7 + i % 20;
        let squash = 10f64.powi(-[0, 1, 2, 3, 4, 5, 6, 7, 11, 12][i % 10]);
        let w: Vec<[Real; 6]> = (0..k)
            .map(|_| {
                let mut p: [Real; 6] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
                p[i % 6] *= squash;
                p
            })
            .collect();
        assert_eq!(
            graspd::quality::hull::affine_rank(&w),
            Some(svd_rank(&w)),
            "squash {squash}"
        );
    }
}
