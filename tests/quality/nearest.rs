//! The nearest-facet method (src/quality/nearest/) against Qhull (the tests' oracle,
//! `util::qhull`): the same epsilon to 1e-9 relative and the same force closure on many
//! random grasps, the same hull volume from the whole beneath-beyond hull, rare fallbacks,
//! and the joggled method (the fallback) within its joggle of Qhull on every case.

use super::common::*;
use graspd::force::{Contact, Real, Vec3};
use graspd::quality::hull::{INSIDE_TOL, affine_rank};
use graspd::quality::joggle::{JOGGLES, ON_BOUNDARY, origin_joggled, volume_joggled};
use graspd::quality::nearest::{Nearest, hull_volume, origin_to_boundary};
use graspd::quality::{QualityParams, contact_wrenches, epsilon, evaluate, force_closure};
use graspd_test_util::qhull::hull_facts;
use rand::RngExt;

#[derive(Default, Debug)]
struct Tally {
    cases: usize,
    inside: usize,
    outside: usize,
    fallbacks: usize,
    /// Volumes the beneath-beyond hull could not vouch for (then joggled).
    volume_fallbacks: usize,
    /// Joggled answers (epsilon or volume) the method could not give at any joggle.
    joggle_failures: usize,
    /// The largest joggle an epsilon needed.
    joggle: Real,
    /// The largest relative change of a joggled volume from Qhull's.
    joggled_volume_off: Real,
}

/// Compares one grasp; degenerate (rank < 6) sets are skipped, as Qhull never sees them.
fn check(cs: &[Contact], p: &QualityParams, t: &mut Tally) {
    let w = contact_wrenches(cs, p).unwrap();
    if affine_rank(&w) != Some(6) {
        return;
    }
    let q = hull_facts(&w, false).unwrap();
    t.cases += 1;
    let qhull_volume = hull_facts(&w, true).unwrap().volume;
    match hull_volume(&w) {
        Ok(v) => assert!(
            rel_close(v, qhull_volume, 1e-9),
            "volume {v} qhull {qhull_volume}: {cs:?}"
        ),
        Err(_) => t.volume_fallbacks += 1,
    }
    let band = |d: Real| d.abs() <= 3.0 * INSIDE_TOL * q.scale;
    match origin_to_boundary(&w) {
        Ok(Nearest::Inside { epsilon }) => {
            assert!(q.origin_inside() || band(q.min_distance), "{cs:?} {q:?}");
            assert!(
                rel_close(epsilon, q.min_distance, 1e-9),
                "fast {epsilon} qhull {} ({} facets)",
                q.min_distance,
                q.facets
            );
            t.inside += 1;
        }
        Ok(Nearest::Outside) => {
            assert!(!q.origin_inside() || band(q.min_distance), "{cs:?} {q:?}");
            t.outside += 1;
        }
        Err(_) => t.fallbacks += 1,
    }
    // The joggled method (the fallback when the method cannot vouch for an answer), run
    // on every case as the fallback runs it (the smallest joggle that gives an answer):
    // Qhull's answer, moved by no more than the joggle.
    let found = JOGGLES.iter().find_map(|&j| match origin_joggled(&w, j) {
        Err(e) if e != ON_BOUNDARY => None,
        answer => Some((j, answer)),
    });
    match found {
        Some((j, Ok(Nearest::Inside { epsilon }))) => {
            assert!(q.origin_inside() || band(q.min_distance), "{cs:?} {q:?}");
            let off = (epsilon - q.min_distance).abs();
            assert!(
                off <= 4.0 * j * q.scale,
                "joggled ({j}) {epsilon} qhull {}",
                q.min_distance
            );
            t.joggle = t.joggle.max(j);
        }
        Some((j, Ok(Nearest::Outside))) => {
            assert!(
                !q.origin_inside() || q.min_distance <= 4.0 * j * q.scale,
                "{cs:?} {q:?}"
            )
        }
        Some((j, Err(_))) => assert!(
            q.min_distance.abs() <= (3.0 * INSIDE_TOL + 4.0 * j) * q.scale,
            "on the boundary by the joggle ({j}), {} from it by qhull",
            q.min_distance
        ),
        None => t.joggle_failures += 1,
    }
    let found = JOGGLES
        .iter()
        .find_map(|&j| volume_joggled(&w, j).ok().map(|v| (j, v)));
    match found {
        // A thin hull's volume moves by the joggle over its thickness, not over the
        // largest wrench: the relative bound is loose, the observed change is reported.
        Some((j, v)) => {
            let off = (v / qhull_volume - 1.0).abs();
            assert!(off <= 1e-3, "joggled ({j}) volume {v} qhull {qhull_volume}");
            t.joggled_volume_off = t.joggled_volume_off.max(off);
        }
        None => t.joggle_failures += 1,
    }
    // The public paths answer what Qhull answers.
    let e = epsilon(cs, p);
    let full = evaluate(cs, p);
    assert_eq!(e.force_closure, full.force_closure);
    assert_eq!(e.epsilon, full.epsilon);
    assert_eq!(e.reason, full.reason);
    if !band(q.min_distance) {
        assert_eq!(e.force_closure, q.origin_inside(), "{cs:?}");
        assert_eq!(force_closure(cs, p), q.origin_inside(), "{cs:?}");
    }
    if e.force_closure {
        assert!(rel_close(e.epsilon, q.min_distance, 1e-9));
    }
}

/// Contacts around the centre with pushing normals, so that many grasps are force closure.
fn random_inward(rng: &mut rand_chacha::ChaCha8Rng, n: usize, soft_share: Real) -> Vec<Contact> {
    let mut cs = random_grasp(rng, n, soft_share);
    for c in &mut cs {
        let tilt = unit_vector(rng) * rng.random_range(0.0..0.6);
        c.normal = Some((c.position.normalize() + tilt).normalize());
        c.mu = rng.random_range(0.05..1.5);
    }
    cs
}

fn random_params(rng: &mut rand_chacha::ChaCha8Rng) -> QualityParams {
    QualityParams {
        cone_edges: [3, 4, 5, 6, 8, 8, 12][rng.random_range(0..7)],
        torque_scale: rng.random_range(0.01..0.2),
        reference: unit_vector(rng) * rng.random_range(0.0..0.02),
    }
}

fn run(seed: u64, cases: usize, inward: bool) -> Tally {
    let mut rng = rng(seed);
    let mut t = Tally::default();
    for i in 0..cases {
        let n = 2 + i % 4;
        let soft_share = [0.0, 0.5, 1.0][i % 3];
        let cs = if inward {
            random_inward(&mut rng, n, soft_share)
        } else {
            random_grasp(&mut rng, n, soft_share)
        };
        let p = random_params(&mut rng);
        check(&cs, &p, &mut t);
    }
    t
}

fn assert_rare_fallbacks(t: &Tally) {
    assert_eq!(t.joggle_failures, 0, "{t:?}");
    assert!(
        t.fallbacks * 20 < t.cases,
        "fallback in {} of {} cases: {t:?}",
        t.fallbacks,
        t.cases
    );
    assert!(
        t.volume_fallbacks * 20 < t.cases,
        "volume fallback in {} of {} cases: {t:?}",
        t.volume_fallbacks,
        t.cases
    );
}

#[test]
fn nearest_facet_matches_qhull_on_random_grasps() {
    let t = run(101, 600, false);
    eprintln!("random grasps: {t:?}");
    assert!(t.cases > 400, "{t:?}");
    assert!(t.inside > 30 && t.outside > 30, "{t:?}");
    assert_rare_fallbacks(&t);
}

#[test]
fn nearest_facet_matches_qhull_on_force_closure_grasps() {
    let t = run(202, 600, true);
    eprintln!("inward grasps: {t:?}");
    assert!(t.inside > 200, "{t:?}");
    assert_rare_fallbacks(&t);
}

#[test]
fn nearest_facet_matches_qhull_on_the_benchmark_grasp_and_its_perturbations() {
    let mut rng = rng(303);
    let mut t = Tally::default();
    let dirs = [
        Vec3::new(1.0, 0.1, 0.2),
        Vec3::new(-0.5, 0.85, -0.1),
        Vec3::new(-0.45, -0.8, 0.15),
    ];
    for i in 0..300 {
        let jitter = if i == 0 { 0.0 } else { 0.3 };
        let cs: Vec<Contact> = dirs
            .iter()
            .map(|d| {
                let u = (d.normalize() + unit_vector(&mut rng) * jitter * 0.2).normalize();
                let c = on_sphere(0.05, u, 0.5 + jitter * rng.random_range(-1.0..1.0));
                if i % 2 == 1 { soft(c, 0.003) } else { c }
            })
            .collect();
        let p = QualityParams {
            reference: Vec3::new(0.002, -0.001, 0.003),
            ..params(8, 0.05)
        };
        check(&cs, &p, &mut t);
    }
    eprintln!("benchmark grasp: {t:?}");
    assert!(t.inside > 100, "{t:?}");
    assert_rare_fallbacks(&t);
}

#[test]
fn symmetric_grasps_with_exact_ties_still_agree() {
    // Axis-aligned contacts on a sphere about the reference: many coplanar and tied facets.
    let mut t = Tally::default();
    for m in [3, 4, 6, 8] {
        for mu in [0.3, 0.5, 1.0] {
            let dirs = [Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z()];
            for k in 3..=5 {
                let cs: Vec<Contact> = dirs[..k].iter().map(|d| on_sphere(0.05, *d, mu)).collect();
                check(&cs, &params(m, 0.05), &mut t);
                let soft_cs: Vec<Contact> = cs.iter().map(|c| soft(*c, 0.004)).collect();
                check(&soft_cs, &params(m, 0.05), &mut t);
            }
        }
    }
    eprintln!("symmetric grasps: {t:?}");
    assert!(t.cases > 50, "{t:?}");
    assert_eq!(t.joggle_failures, 0, "{t:?}");
}

#[test]
fn at_32_and_63_edges_epsilon_is_qhulls() {
    // A search's best grasp on the built-in can (two side contacts and one under it, mu
    // 0.5), perturbed as the robust ε perturbs it (2 mm, 5 degrees), at many edges per
    // cone (96 and 189 wrenches, each contact's edges on one plane): the public ε is
    // Qhull's, within 4 j s had any hull needed the joggle (none did here; the method's
    // refusals are counted and printed).
    let base = [
        (
            Vec3::new(-0.01023, 0.03135, -0.03044),
            Vec3::new(-0.3181, 0.9481, 0.0),
        ),
        (
            Vec3::new(0.01196, -0.03073, -0.03148),
            Vec3::new(0.3707, -0.9288, 0.0),
        ),
        (
            Vec3::new(-0.0016, 0.00033, -0.061),
            Vec3::new(0.0, 0.0, -1.0),
        ),
    ];
    let bound = 4.0 * JOGGLES[JOGGLES.len() - 1];
    let mut rng = rng(404);
    for edges in [32, 63] {
        let (mut closed, mut refused, mut worst) = (0, 0, 0.0 as Real);
        for _ in 0..12 {
            let cs: Vec<Contact> = base
                .iter()
                .map(|(p, n)| {
                    let tilt = unit_vector(&mut rng) * rng.random_range(0.0..0.087);
                    Contact::point(
                        p + unit_vector(&mut rng) * 0.002,
                        Some((n + tilt).normalize()),
                        0.5,
                    )
                })
                .collect();
            let p = QualityParams {
                cone_edges: edges,
                torque_scale: 0.0694,
                reference: Vec3::zeros(),
            };
            let w = contact_wrenches(&cs, &p).unwrap();
            let q = hull_facts(&w, false).unwrap();
            if origin_to_boundary(&w).is_err() {
                refused += 1;
            }
            let e = epsilon(&cs, &p);
            if q.min_distance.abs() > bound * q.scale {
                assert_eq!(e.force_closure, q.origin_inside(), "{edges} edges: {cs:?}");
            }
            if e.force_closure {
                let off = (e.epsilon - q.min_distance).abs() / q.scale;
                assert!(
                    off <= bound,
                    "{edges} edges: {} vs qhull {}",
                    e.epsilon,
                    q.min_distance
                );
                worst = worst.max(off);
                closed += 1;
            }
        }
        eprintln!(
            "{edges} edges: {closed} of 12 in force closure, {refused} refused by the method \
             (joggled), worst |ε - qhull| / s = {worst:e}"
        );
        assert!(closed > 6, "{closed}");
    }
}
