//! The GraspNet score: the threshold of a monotone force-closure test.

use super::common::*;
use graspd::force::{Contact, ContactModel, Vec3};
use graspd::quality::graspnet::with_mu;
use graspd::quality::{GRASPNET_MUS, force_closure, graspnet_score};
use rand::RngExt;

fn closure_at(cs: &[Contact], mu: f64, p: &graspd::quality::QualityParams) -> bool {
    let scaled: Vec<Contact> = cs.iter().map(|c| with_mu(c, mu)).collect();
    force_closure(&scaled, p)
}

#[test]
fn force_closure_only_grows_with_mu_and_the_score_is_the_threshold() {
    let mut rng = rng(51);
    let p = params(8, 0.05);
    let fine: Vec<f64> = (1..=15).map(|k| 0.1 * k as f64).collect();
    let mut scores = [0usize; 7];
    for i in 0..300 {
        let n = if i % 5 == 0 { 3 } else { 2 };
        let cs = if n == 2 {
            // Near-antipodal soft pairs: the interesting case for GraspNet's jaws.
            let axis = unit_vector(&mut rng);
            let tilt = |rng: &mut rand_chacha::ChaCha8Rng, a: Vec3| {
                (a + unit_vector(rng) * rng.random_range(0.0..1.0)).normalize()
            };
            let a = Contact {
                position: axis * 0.04,
                normal: Some(tilt(&mut rng, axis)),
                mu: 0.5,
                model: ContactModel::Soft { gamma: 0.003 },
            };
            let b = Contact {
                position: -axis * 0.04 + unit_vector(&mut rng) * 0.01,
                normal: Some(tilt(&mut rng, -axis)),
                ..a
            };
            vec![a, b]
        } else {
            random_grasp(&mut rng, 3, 0.5)
        };
        let fc: Vec<bool> = fine.iter().map(|&mu| closure_at(&cs, mu, &p)).collect();
        if let Some(first) = fc.iter().position(|&b| b) {
            assert!(fc[first..].iter().all(|&b| b), "not monotone: {fc:?}");
        }
        let score = graspnet_score(&cs, &p);
        let expect = GRASPNET_MUS
            .iter()
            .copied()
            .find(|&mu| closure_at(&cs, mu, &p));
        assert_eq!(score, expect);
        match score {
            Some(s) => {
                for &mu in GRASPNET_MUS.iter().filter(|&&mu| mu < s) {
                    assert!(!closure_at(&cs, mu, &p));
                }
                scores[GRASPNET_MUS.iter().position(|&m| m == s).unwrap()] += 1;
            }
            None => {
                assert!(!closure_at(&cs, 1.2, &p));
                scores[6] += 1;
            }
        }
    }
    // The sample reaches several scores, not just one end.
    assert!(scores.iter().filter(|&&k| k > 0).count() >= 4, "{scores:?}");
}

#[test]
fn two_point_contacts_score_none_and_gamma_scales_with_mu() {
    let p = params(8, 0.05);
    let cs = [
        on_sphere(0.04, Vec3::x(), 0.5),
        on_sphere(0.04, -Vec3::x(), 0.5),
    ];
    assert_eq!(graspnet_score(&cs, &p), None);
    let soft_pair = [soft(cs[0], 0.004), soft(cs[1], 0.004)];
    assert_eq!(graspnet_score(&soft_pair, &p), Some(0.2));
    let c = with_mu(&soft_pair[0], 1.0);
    assert_eq!(c.mu, 1.0);
    assert_eq!(c.model, ContactModel::Soft { gamma: 0.008 });
    assert_eq!(with_mu(&cs[0], 1.0).model, ContactModel::Point);
}
