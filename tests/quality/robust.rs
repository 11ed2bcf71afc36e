//! The robust epsilon: seeded, thread-count independent, sigma 0 is the plain epsilon.

use super::common::*;
use graspd::force::{Contact, Vec3};
use graspd::quality::{QualityParams, RobustParams, evaluate, robust};

const R: f64 = 0.05;

fn sphere(p: &Vec3) -> Option<(Vec3, Vec3)> {
    let n = p.norm();
    (n > 0.0).then(|| (p / n * R, p / n))
}

fn grasp() -> (Vec<Contact>, QualityParams) {
    let cs = vec![
        on_sphere(R, Vec3::new(1.0, 0.1, 0.2), 0.5),
        on_sphere(R, Vec3::new(-0.5, 0.85, -0.1), 0.5),
        soft(on_sphere(R, Vec3::new(-0.45, -0.8, 0.15), 0.5), 0.003),
    ];
    let p = QualityParams {
        reference: Vec3::new(0.002, -0.001, 0.003),
        ..params(8, R)
    };
    (cs, p)
}

fn noisy(seed: u64) -> RobustParams {
    RobustParams {
        samples: 60,
        position_sigma: 0.004,
        normal_sigma_deg: 8.0,
        mu_sigma: 0.15,
        seed,
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn same_seed_same_answer_on_one_and_two_threads() {
    let (cs, p) = grasp();
    let one = pool(1).install(|| robust(&cs, &p, &noisy(5), &sphere));
    let two = pool(2).install(|| robust(&cs, &p, &noisy(5), &sphere));
    assert_eq!(one, two);
    let again = pool(2).install(|| robust(&cs, &p, &noisy(5), &sphere));
    assert_eq!(two, again);
    let other = pool(2).install(|| robust(&cs, &p, &noisy(6), &sphere));
    assert_ne!(two, other, "another seed draws other grasps");
}

#[test]
fn zero_sigma_is_the_plain_epsilon() {
    let (cs, p) = grasp();
    let plain = evaluate(&cs, &p);
    let rp = RobustParams {
        samples: 10,
        position_sigma: 0.0,
        normal_sigma_deg: 0.0,
        mu_sigma: 0.0,
        seed: 1,
    };
    let r = robust(&cs, &p, &rp, &sphere);
    assert_eq!(r.samples, 10);
    assert_eq!(r.force_closure_probability, 1.0);
    assert!(rel_close(r.epsilon_mean, plain.epsilon, 1e-12));
    assert_eq!(r.epsilon_p05, plain.epsilon);
}

#[test]
fn statistics_are_in_range() {
    let (cs, p) = grasp();
    let plain = evaluate(&cs, &p).epsilon;
    for seed in 0..4 {
        let r = robust(&cs, &p, &noisy(seed), &sphere);
        assert_eq!(r.samples, 60);
        assert!((0.0..=1.0).contains(&r.force_closure_probability));
        assert!(
            r.epsilon_p05 >= 0.0 && r.epsilon_p05 <= r.epsilon_mean,
            "{r:?}"
        );
        // Noise spreads epsilon around the plain value; the mean stays of its size.
        assert!(
            r.epsilon_mean > 0.2 * plain && r.epsilon_mean < 2.0 * plain,
            "{r:?} {plain}"
        );
    }
    // Heavy noise loses force closure in some samples.
    let wild = RobustParams {
        samples: 60,
        position_sigma: 0.03,
        normal_sigma_deg: 40.0,
        mu_sigma: 0.4,
        seed: 3,
    };
    let r = robust(&cs, &p, &wild, &sphere);
    assert!(
        r.force_closure_probability < 1.0 && r.force_closure_probability > 0.0,
        "{r:?}"
    );
}

#[test]
fn a_failed_projection_is_not_force_closure_and_bad_sigmas_sample_nothing() {
    let (cs, p) = grasp();
    let lost = |_: &Vec3| None;
    let r = robust(&cs, &p, &noisy(1), &lost);
    assert_eq!(r.force_closure_probability, 0.0);
    assert_eq!(r.epsilon_mean, 0.0);
    let bad = RobustParams {
        normal_sigma_deg: -1.0,
        ..noisy(1)
    };
    assert!(bad.validate().is_err());
    assert_eq!(robust(&cs, &p, &bad, &sphere).samples, 0);
}
