//! Closed forms on a sphere of radius R about the reference, torque scale lambda = R.
//!
//! Two antipodal soft contacts at (0,0,±R), friction mu, m edges, torsional length gamma.
//! With lambda = R every moment arm is 1. Contact 1 (top, inward normal -z) has edge wrenches
//! (mu c, -mu s, -1, mu s, mu c, 0) and contact 2 (bottom, +z) (mu c, mu s, 1, mu s, -mu c, 0),
//! (c, s) = (cos, sin) of the edge angle in each contact's tangent frame (t1 = x, t2 = n × x).
//! In the orthonormal coordinates A = (fx+ty)/√2, A' = (fx-ty)/√2, B = (tx-fy)/√2,
//! B' = (fy+tx)/√2, fz, tz, contact 1 is the regular m-gon of circumradius rho = √2 mu in the
//! (A, B) plane at fz = -1 (A' = B' = 0) plus the torsion points (fz, tz) = (-1, ±g),
//! g = gamma / R; contact 2 is the same m-gon in (A', B') at fz = +1 plus (1, ±g).
//!
//! Epsilon: 1/epsilon is the largest |u| with u·w <= 1 for every wrench w (the polar
//! polytope). The constraints split by block: |u_AB| <= (1 + z)/q, |u_A'B'| <= (1 - z)/q at the
//! vertices of the polar m-gons (q = rho cos(pi/m)), |u_tz| <= (1 - |z|)/g, z = u_fz in
//! [-1, 1]. |u|^2 = (1+z)^2/q^2 + (1-z)^2/q^2 + (1-|z|)^2/g^2 + z^2 is convex on each side of 0,
//! so its maximum is at z = 0 or z = ±1:
//!     epsilon = 1 / sqrt(max(2/q^2 + 1/g^2, 4/q^2 + 1)).
//!
//! Volume: the hull of two convex sets in the hyperplanes fz = ∓1 is sliced at fz = 2t - 1 into
//! (1-t) P1 + t P2, P_i the bipyramids over the m-gons with apexes ±g. For slice points x
//! (gauge a <= 1-t) and y (gauge b <= t) the tz extent is 2 g (1 - a - b). With the m-gon's
//! area A_P and d(area) = 2 A_P r dr, the slice's 5-volume is
//! 8 g A_P^2 ∫_0^{1-t} r ∫_0^t s (1 - r - s) ds dr = (2/3) g A_P^2 t^2 (1-t)^2, and
//!     volume = 2 ∫_0^1 (2/3) g A_P^2 t^2 (1-t)^2 dt = (2/45) g A_P^2,  A_P = (m/2) rho^2 sin(2 pi/m).

use super::common::*;
use graspd::force::{Real, Vec3};
use graspd::quality::{evaluate, force_closure};

fn antipodal(r: Real, mu: Real, gamma: Real) -> Vec<graspd::force::Contact> {
    vec![
        soft(on_sphere(r, Vec3::z(), mu), gamma),
        soft(on_sphere(r, -Vec3::z(), mu), gamma),
    ]
}

fn expected(mu: Real, gamma: Real, r: Real, m: usize) -> (Real, Real) {
    let pi = std::f64::consts::PI;
    let rho = 2f64.sqrt() * mu;
    let q = rho * (pi / m as Real).cos();
    let g = gamma / r;
    let eps = 1.0
        / (2.0 / (q * q) + 1.0 / (g * g))
            .max(4.0 / (q * q) + 1.0)
            .sqrt();
    let area = 0.5 * m as Real * rho * rho * (2.0 * pi / m as Real).sin();
    (eps, 2.0 / 45.0 * g * area * area)
}

#[test]
fn antipodal_soft_pair_matches_the_closed_forms() {
    let r = 0.05;
    for &m in &[3usize, 4, 6, 8, 12] {
        for &mu in &[0.2, 0.5, 1.0] {
            for &gamma in &[0.002, 0.01, 0.05, 0.2] {
                let q = evaluate(&antipodal(r, mu, gamma), &params(m, r));
                let (eps, vol) = expected(mu, gamma, r, m);
                assert!(q.force_closure, "m={m} mu={mu} gamma={gamma}: {q:?}");
                assert!(
                    rel_close(q.epsilon, eps, 1e-9),
                    "m={m} mu={mu} gamma={gamma}: epsilon {} vs {eps}",
                    q.epsilon
                );
                assert!(
                    rel_close(q.volume, vol, 1e-9),
                    "m={m} mu={mu} gamma={gamma}: volume {} vs {vol}",
                    q.volume
                );
                assert!(force_closure(&antipodal(r, mu, gamma), &params(m, r)));
            }
        }
    }
}

/// Both regimes of the closed form occur: the torsion-limited one (small gamma) and the
/// force-limited one (large gamma), so the test above checks each branch.
#[test]
fn both_branches_of_the_antipodal_form_are_exercised() {
    let (small, _) = expected(0.5, 0.002, 0.05, 8);
    let (large, _) = expected(0.5, 0.2, 0.05, 8);
    let q = 2f64.sqrt() * 0.5 * (std::f64::consts::PI / 8.0).cos();
    assert!(small < 1.0 / (4.0 / (q * q) + 1.0).sqrt());
    assert!(rel_close(large, 1.0 / (4.0 / (q * q) + 1.0).sqrt(), 1e-12));
}

/// The antipodal hull is the same whatever the pyramids' orientation about the axis
/// (the polar m-gons' vertex norms do not depend on it): turn the grasp about z, keeping the
/// reference on the axis.
#[test]
fn antipodal_epsilon_does_not_depend_on_the_turn_about_the_axis() {
    let r = 0.05;
    let base = evaluate(&antipodal(r, 0.4, 0.01), &params(8, r));
    for k in 0..12 {
        let rot = nalgebra::Rotation3::from_axis_angle(&Vec3::z_axis(), 0.37 * k as Real);
        let cs: Vec<_> = antipodal(r, 0.4, 0.01)
            .into_iter()
            .map(|mut c| {
                c.position = rot * c.position;
                c.normal = c.normal.map(|n| rot * n);
                c
            })
            .collect();
        let q = evaluate(&cs, &params(8, r));
        assert!(rel_close(q.epsilon, base.epsilon, 1e-9));
    }
}

/// The same pair with the reference moved along the axis to (0, 0, h) and the torque scale
/// lambda = sqrt(R² - h²). The moment arms become k1 = (R - h)/lambda and k2 = (R + h)/lambda
/// with k1 k2 = 1, so the (fx, ty) and (fy, tx) directions of the two contacts,
/// (1, k1), (-1, k1) and (1, -k2), (1, k2), stay orthogonal: contact i is the m-gon of
/// circumradius rho_i = mu sqrt(1 + k_i²) in its own plane, torsion g = gamma/lambda (the
/// normals pass through the reference, so the tangents still start from x). The same polar
/// argument gives
///     1/epsilon² = max(1/q1² + 1/q2² + 1/g², 4/q1² + 1, 4/q2² + 1),  q_i = rho_i cos(pi/m),
/// and the slices give volume = (2/45) g A1 A2 with A_i the m-gons' areas.
#[test]
fn antipodal_soft_pair_with_the_reference_off_centre() {
    let pi = std::f64::consts::PI;
    let r: Real = 0.05;
    for &h in &[0.01, 0.03, -0.02] {
        for &m in &[4usize, 8] {
            for &(mu, gamma) in &[(0.3, 0.004), (0.8, 0.05)] {
                let lambda = (r * r - h * h).sqrt();
                let p = graspd::quality::QualityParams {
                    cone_edges: m,
                    torque_scale: lambda,
                    reference: Vec3::new(0.0, 0.0, h),
                };
                let (k1, k2) = ((r - h) / lambda, (r + h) / lambda);
                let rho = |k: Real| mu * (1.0 + k * k).sqrt();
                let cm = (pi / m as Real).cos();
                let (q1, q2, g) = (rho(k1) * cm, rho(k2) * cm, gamma / lambda);
                let inv2 = (1.0 / (q1 * q1) + 1.0 / (q2 * q2) + 1.0 / (g * g))
                    .max(4.0 / (q1 * q1) + 1.0)
                    .max(4.0 / (q2 * q2) + 1.0);
                let area =
                    |k: Real| 0.5 * m as Real * rho(k).powi(2) * (2.0 * pi / m as Real).sin();
                let q = evaluate(&antipodal(r, mu, gamma), &p);
                assert!(q.force_closure);
                assert!(
                    rel_close(q.epsilon, 1.0 / inv2.sqrt(), 1e-9),
                    "h={h} m={m}: {} vs {}",
                    q.epsilon,
                    1.0 / inv2.sqrt()
                );
                let vol = 2.0 / 45.0 * g * area(k1) * area(k2);
                assert!(
                    rel_close(q.volume, vol, 1e-9),
                    "h={h} m={m}: {} vs {vol}",
                    q.volume
                );
            }
        }
    }
}
