//! Invariances: a rigid motion of the contacts with the reference leaves every measure
//! unchanged; force_closure agrees with evaluate.

use super::common::*;
use graspd::force::{Contact, Real, Vec3};
use graspd::quality::{QualityParams, evaluate, force_closure};
use proptest::prelude::*;
use rand::RngExt;

fn moved(
    cs: &[Contact],
    p: &QualityParams,
    rot: &nalgebra::Rotation3<Real>,
    shift: Vec3,
) -> (Vec<Contact>, QualityParams) {
    let cs = cs
        .iter()
        .map(|c| Contact {
            position: rot * c.position + shift,
            normal: c.normal.map(|n| rot * n),
            ..*c
        })
        .collect();
    let p = QualityParams {
        reference: rot * p.reference + shift,
        ..*p
    };
    (cs, p)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn rigid_motion_leaves_the_measures_unchanged(seed in any::<u64>()) {
        let mut rng = rng(seed);
        let n = rng.random_range(2..5);
        let cs = random_grasp(&mut rng, n, 0.5);
        let p = QualityParams {
            cone_edges: [3, 4, 8][rng.random_range(0..3)],
            torque_scale: rng.random_range(0.02..0.1),
            reference: unit_vector(&mut rng) * rng.random_range(0.0..0.02),
        };
        let rot = rotation(&mut rng);
        let shift = unit_vector(&mut rng) * rng.random_range(0.0..2.0);
        let (cs2, p2) = moved(&cs, &p, &rot, shift);
        let a = evaluate(&cs, &p);
        let b = evaluate(&cs2, &p2);
        prop_assert_eq!(a.force_closure, b.force_closure, "{:?} {:?}", a, b);
        prop_assert!((a.epsilon - b.epsilon).abs() <= 1e-9 * a.epsilon.max(1e-6), "{:?} {:?}", a, b);
        prop_assert!((a.volume - b.volume).abs() <= 1e-8 * a.volume.max(1e-12), "{:?} {:?}", a, b);
        prop_assert_eq!(force_closure(&cs2, &p2), b.force_closure);
    }
}

#[test]
fn force_closure_agrees_with_evaluate_on_larger_sets() {
    let mut rng = rng(31);
    let mut closed = 0;
    for i in 0..200 {
        let n = 3 + i % 3;
        let cs = random_grasp(&mut rng, n, 0.3);
        let p = params([3, 6, 8][i % 3], 0.05);
        let q = evaluate(&cs, &p);
        assert_eq!(force_closure(&cs, &p), q.force_closure, "{cs:?} {q:?}");
        closed += q.force_closure as usize;
    }
    assert!(closed > 20 && closed < 190, "closed {closed}");
}
