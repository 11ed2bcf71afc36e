//! Multi-finger hands: Barrett and Allegro contact sets on the ball and the can become
//! palm poses whose fingertip targets lie in each finger's workspace (checked here with
//! independent code), with the palm clear of the object; impossible sets are refused.

use crate::util::hand as hand_common;

use graspd::force::Vec3;
use graspd::hand::description::{HandDescription, PadNormal, Workspace};
use graspd::hand::palm::{PalmOptions, plan_palm};
use graspd::hand::{PalmGrasp, Rejection, builtin};
use graspd::object::{PreparedObject, SurfacePoint, builtin as objects};
use hand_common::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Independent check of a planned grasp: targets are the contacts in the palm frame,
/// inside their finger's workspace, pads pushing in, one finger per contact, and the
/// palm box clear of the object.
fn check(hand: &HandDescription, obj: &PreparedObject, contacts: &[SurfacePoint], g: &PalmGrasp) {
    let tips = hand.fingertips.as_ref().unwrap();
    assert_eq!(g.targets.len(), contacts.len());
    let inv = g.pose.iso.inverse();
    let mut used = vec![false; tips.count];
    for (i, t) in g.targets.iter().enumerate() {
        assert_eq!(t.contact, i);
        assert!(!used[t.finger], "finger {} used twice", t.finger);
        used[t.finger] = true;
        let p = (inv * nalgebra::Point3::from(contacts[i].position)).coords;
        let n = inv.rotation * contacts[i].normal;
        assert!((p - t.position).norm() < 1e-12 && (n - t.normal).norm() < 1e-12);
        let finger = &tips.fingers[t.finger];
        let tol = 1e-9;
        match finger.workspace {
            Workspace::Annulus {
                r_min,
                r_max,
                z_min,
                z_max,
                azimuth_deg,
            } => {
                let r = (p.x * p.x + p.y * p.y).sqrt();
                assert!(
                    r >= r_min - tol && r <= r_max + tol,
                    "{} r {r}",
                    finger.name
                );
                assert!(
                    p.z >= z_min - tol && p.z <= z_max + tol,
                    "{} z {}",
                    finger.name,
                    p.z
                );
                if let Some([lo, hi]) = azimuth_deg {
                    let mut a = p.y.atan2(p.x).to_degrees();
                    while a < lo - tol {
                        a += 360.0;
                    }
                    assert!(
                        a <= hi + tol,
                        "{} azimuth {a} not in [{lo}, {hi}]",
                        finger.name
                    );
                }
            }
            Workspace::Box { min, max } => {
                for k in 0..3 {
                    assert!(
                        p[k] >= min[k] - tol && p[k] <= max[k] + tol,
                        "{} {k}: {}",
                        finger.name,
                        p[k]
                    );
                }
            }
        }
        let pad = match finger.pad_normal {
            PadNormal::Fixed(v) => Vec3::new(v[0], v[1], v[2]).normalize(),
            PadNormal::Radial(_) => -Vec3::new(p.x, p.y, 0.0).normalize(),
        };
        assert!(pad.dot(&-n) > 0.0, "{}: pad does not push", finger.name);
    }
    // Palm box (behind the palm face z = 0) clear of the object, checked independently.
    let lo = Vec3::new(-hand.palm.x / 2.0, -hand.palm.y / 2.0, -hand.palm.z);
    let hi = Vec3::new(hand.palm.x / 2.0, hand.palm.y / 2.0, 0.0);
    for p in grid(&g.pose, &lo, &hi, 6) {
        assert!(!inside(obj, &p), "palm point {p} inside {}", obj.name);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for s in obj.sample_surface(4000, &mut rng) {
        assert!(
            !in_local_box(&g.pose, &lo, &hi, &s.position, 1e-7),
            "surface in the palm"
        );
    }
}

/// `n` surface points around the object at height `z`, starting at angle `phase`.
fn ring(obj: &PreparedObject, n: usize, z: f64, phase: f64) -> Vec<SurfacePoint> {
    (0..n)
        .map(|i| {
            let a = phase + std::f64::consts::TAU * i as f64 / n as f64;
            obj.project(&Vec3::new(0.2 * a.cos(), 0.2 * a.sin(), z))
        })
        .collect()
}

#[test]
fn barrett_on_the_ball_and_the_can_reaches_every_contact() {
    let hand = builtin::get("barrett-bh8").unwrap();
    for name in ["ball-40mm", "can"] {
        let obj = objects::get(name).unwrap();
        for (k, phase) in [0.0, 0.4, 1.3, 2.9].into_iter().enumerate() {
            let z = if name == "can" {
                0.03 * (k as f64 - 1.5) / 1.5
            } else {
                0.0
            };
            let contacts = ring(&obj, 3, z, phase);
            let g = plan_palm(
                &hand,
                &obj,
                &contacts,
                &Vec3::zeros(),
                &Vec3::new(0.1, 0.0, -1.0),
                &free_space(),
                &PalmOptions::default(),
            )
            .unwrap_or_else(|e| panic!("{name} phase {phase}: {e:?}"));
            check(&hand, &obj, &contacts, &g);
        }
    }
}

#[test]
fn allegro_on_the_can_reaches_every_contact() {
    let hand = builtin::get("allegro").unwrap();
    let obj = objects::get("can").unwrap();
    // Three fingertips along one side of the can, the thumb opposite.
    let mut contacts: Vec<SurfacePoint> = [0.045, 0.0, -0.045]
        .iter()
        .map(|&z| obj.project(&Vec3::new(0.2, 0.0, z)))
        .collect();
    contacts.push(obj.project(&Vec3::new(-0.2, 0.0, 0.0)));
    let g = plan_palm(
        &hand,
        &obj,
        &contacts,
        &Vec3::zeros(),
        &Vec3::new(0.0, 1.0, 0.0),
        &free_space(),
        &PalmOptions::default(),
    )
    .unwrap();
    check(&hand, &obj, &contacts, &g);
    // The thumb took the opposite contact.
    assert_eq!(
        hand.fingertips.as_ref().unwrap().fingers[g.targets[3].finger].name,
        "thumb"
    );
}

#[test]
fn allegro_on_the_ball_with_a_thumb_and_two_fingers() {
    let hand = builtin::get("allegro").unwrap();
    let obj = objects::get("ball-40mm").unwrap();
    let contacts = ring(&obj, 3, 0.0, 0.2);
    let g = plan_palm(
        &hand,
        &obj,
        &contacts,
        &Vec3::zeros(),
        &Vec3::new(0.0, 0.0, -1.0),
        &free_space(),
        &PalmOptions::default(),
    )
    .unwrap();
    check(&hand, &obj, &contacts, &g);
}

#[test]
fn impossible_contact_sets_are_refused_with_the_reason() {
    let hand = builtin::get("barrett-bh8").unwrap();
    let can = objects::get("can").unwrap();
    let opts = PalmOptions::default();
    let hint = Vec3::new(0.0, 0.0, -1.0);
    // Four contacts for three fingers.
    let four = ring(&can, 4, 0.0, 0.0);
    assert_eq!(
        plan_palm(
            &hand,
            &can,
            &four,
            &Vec3::zeros(),
            &hint,
            &free_space(),
            &opts
        )
        .unwrap_err(),
        Rejection::Fingers { contacts: 4 }
    );
    // Wider than the hand spans: a 300 mm box.
    let big = box_object([0.3, 0.3, 0.3], "big");
    let wide = ring(&big, 3, 0.0, 0.0);
    let r = plan_palm(
        &hand,
        &big,
        &wide,
        &Vec3::zeros(),
        &hint,
        &free_space(),
        &opts,
    )
    .unwrap_err();
    assert_eq!(r.reason(), "aperture");
    // Three contacts in a line along one side of the can: no finger can push on them
    // from a place it reaches.
    let line: Vec<SurfacePoint> = [-0.05, 0.0, 0.05]
        .iter()
        .map(|&z| can.project(&Vec3::new(0.2, 0.0, z)))
        .collect();
    let r = plan_palm(
        &hand,
        &can,
        &line,
        &Vec3::zeros(),
        &hint,
        &free_space(),
        &opts,
    )
    .unwrap_err();
    assert_eq!(r, Rejection::Workspace);
    // A parallel jaw is not a multi-finger hand.
    let jaw = builtin::get("robotiq-2f-85").unwrap();
    assert!(matches!(
        plan_palm(
            &jaw,
            &can,
            &line,
            &Vec3::zeros(),
            &hint,
            &free_space(),
            &opts
        ),
        Err(Rejection::Fingers { .. })
    ));
}

#[test]
fn a_keep_out_under_the_palm_moves_it_or_refuses() {
    let hand = builtin::get("barrett-bh8").unwrap();
    let ball = objects::get("ball-40mm").unwrap();
    let contacts = ring(&ball, 3, 0.0, 0.0);
    // A table 5 mm under the equator: palm below (approach +z) enters it, so the palm goes above.
    let table = graspd::search::params::HalfSpace {
        point: Vec3::new(0.0, 0.0, -0.005),
        normal: Vec3::z(),
    };
    let g = plan_palm(
        &hand,
        &ball,
        &contacts,
        &Vec3::zeros(),
        &Vec3::z(),
        &graspd::hand::Surroundings::keep_out(&[table]),
        &PalmOptions::default(),
    )
    .unwrap();
    assert!(g.pose.approach().z < -0.99, "{}", g.pose.approach());
    check(&hand, &ball, &contacts, &g);
    let both = graspd::search::params::HalfSpace {
        point: Vec3::new(0.0, 0.0, 0.005),
        normal: -Vec3::z(),
    };
    let r = plan_palm(
        &hand,
        &ball,
        &contacts,
        &Vec3::zeros(),
        &Vec3::z(),
        &graspd::hand::Surroundings::keep_out(&[table, both]),
        &PalmOptions::default(),
    )
    .unwrap_err();
    assert_eq!(r.reason(), "keep_out");
}
