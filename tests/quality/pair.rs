//! The exact two-contact force-closure test against the hull, on many random pairs.

use super::common::*;
use graspd::force::{Contact, ContactModel, Real, Vec3};
use graspd::quality::{QualityParams, evaluate, force_closure};
use rand::RngExt;

/// A pair around an antipodal one: the normals tilted and the second contact moved so that
/// about half the pairs are force closure; mixed models, and the reference anywhere.
fn random_pair(rng: &mut rand_chacha::ChaCha8Rng) -> (Vec<Contact>, QualityParams) {
    let axis = unit_vector(rng);
    let half = rng.random_range(0.01..0.08);
    let p1 = axis * half + unit_vector(rng) * rng.random_range(0.0..0.01);
    let p2 = -axis * half + unit_vector(rng) * rng.random_range(0.0..0.03);
    let n1 = (axis + unit_vector(rng) * rng.random_range(0.0..0.8)).normalize();
    let n2 = (-axis + unit_vector(rng) * rng.random_range(0.0..0.8)).normalize();
    let model = |rng: &mut rand_chacha::ChaCha8Rng| match rng.random_range(0..4) {
        0 => ContactModel::Point,
        _ => ContactModel::Soft {
            gamma: rng.random_range(0.0005..0.05),
        },
    };
    let mut a = Contact::point(p1, Some(n1), rng.random_range(0.1..1.2));
    a.model = model(rng);
    let mut b = Contact::point(p2, Some(n2), rng.random_range(0.1..1.2));
    b.model = model(rng);
    // An inside grasp now and then: both normals flipped (the fingers push outwards).
    if rng.random_range(0..8) == 0 {
        a.normal = a.normal.map(|n| -n);
        b.normal = b.normal.map(|n| -n);
    }
    let params = QualityParams {
        cone_edges: [3, 4, 5, 8, 12][rng.random_range(0..5)],
        torque_scale: rng.random_range(0.01..0.2),
        reference: unit_vector(rng) * rng.random_range(0.0..0.05),
    };
    (vec![a, b], params)
}

#[test]
fn exact_pair_test_agrees_with_the_hull() {
    let mut rng = rng(11);
    let (mut closed, mut open, mut near) = (0, 0, 0);
    for i in 0..3000 {
        let (cs, params) = random_pair(&mut rng);
        let hull = evaluate(&cs, &params);
        let fast = force_closure(&cs, &params);
        if hull.force_closure && hull.epsilon < 1e-9 {
            near += 1; // on the boundary to round-off: either answer is right
            continue;
        }
        assert_eq!(
            fast, hull.force_closure,
            "pair {i}: fast {fast}, hull {hull:?}, {cs:?}, {params:?}"
        );
        if fast { closed += 1 } else { open += 1 }
    }
    assert!(
        closed > 500 && open > 500,
        "closed {closed}, open {open}, near {near}"
    );
}

/// Pairs that are force closure only through torsion balancing the couple of two forces that
/// are not along the contact line: the line is outside a pyramid, yet the hull says force
/// closure, and so must the exact test.
#[test]
fn torsion_can_close_a_pair_whose_line_leaves_a_cone() {
    let mut rng = rng(12);
    let mut found = 0;
    for _ in 0..6000 {
        let (cs, params) = random_pair(&mut rng);
        if cs.iter().any(|c| c.model.gamma() == 0.0) {
            continue;
        }
        let d = (cs[1].position - cs[0].position).normalize();
        let n1 = -cs[0].normal.unwrap();
        let n2 = -cs[1].normal.unwrap();
        // Outside the circular cone is outside the inscribed pyramid too.
        let outside = |n: Vec3, dir: Vec3, mu: Real| n.dot(&dir) < (1.0 / (1.0 + mu * mu)).sqrt();
        let out1 = outside(n1, d, cs[0].mu) && outside(n1, -d, cs[0].mu);
        let out2 = outside(n2, -d, cs[1].mu) && outside(n2, d, cs[1].mu);
        if (out1 || out2) && evaluate(&cs, &params).epsilon > 1e-7 {
            assert!(force_closure(&cs, &params), "{cs:?} {params:?}");
            found += 1;
        }
    }
    assert!(found > 0, "no such pair found");
}

#[test]
fn two_point_contacts_are_never_force_closure() {
    let mut rng = rng(13);
    for _ in 0..500 {
        let (mut cs, params) = random_pair(&mut rng);
        for c in &mut cs {
            c.model = ContactModel::Point;
        }
        assert!(!force_closure(&cs, &params));
        let q = evaluate(&cs, &params);
        assert!(!q.force_closure);
        assert_eq!(q.epsilon, 0.0);
        assert_eq!(q.reason, Some("two point contacts"));
    }
}

#[test]
fn antipodal_soft_pair_is_force_closure_only_with_torsion() {
    let r = 0.04;
    for &mu in &[0.05, 0.3, 1.0] {
        for &m in &[3usize, 8] {
            let p = params(m, r);
            let with = [
                soft(on_sphere(r, Vec3::x(), mu), 0.003),
                soft(on_sphere(r, -Vec3::x(), mu), 0.003),
            ];
            assert!(force_closure(&with, &p));
            assert!(evaluate(&with, &p).epsilon > 0.0);
            let without = [
                soft(on_sphere(r, Vec3::x(), mu), 0.0),
                soft(on_sphere(r, -Vec3::x(), mu), 0.0),
            ];
            assert!(!force_closure(&without, &p));
            let q = evaluate(&without, &p);
            assert!(!q.force_closure);
            assert_eq!(q.reason, Some("two point contacts"));
            let points = [on_sphere(r, Vec3::x(), mu), on_sphere(r, -Vec3::x(), mu)];
            assert_eq!(
                evaluate(&points, &p),
                q,
                "gamma = 0 soft is a point contact"
            );
        }
    }
}
