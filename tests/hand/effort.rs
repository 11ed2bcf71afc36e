//! Finger efforts come from the force core and are checked against the hand's limit.

use crate::util::hand::free_space;
use graspd::force::{Contact, Load, Options, Vec3, evaluate};
use graspd::hand::effort::{check_efforts, contact_efforts, finger_efforts};
use graspd::hand::palm::{PalmOptions, plan_palm};
use graspd::hand::{Rejection, builtin};
use graspd::object::builtin as objects;

#[test]
fn barrett_efforts_are_the_force_cores_finger_forces() {
    let hand = builtin::get("barrett-bh8").unwrap();
    let can = objects::get("can").unwrap();
    let contacts: Vec<_> = (0..3)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 3.0 + 0.3;
            can.project(&Vec3::new(0.2 * a.cos(), 0.2 * a.sin(), 0.0))
        })
        .collect();
    let g = plan_palm(
        &hand,
        &can,
        &contacts,
        &Vec3::zeros(),
        &-Vec3::z(),
        &free_space(),
        &PalmOptions::default(),
    )
    .unwrap();
    let fc: Vec<Contact> = contacts
        .iter()
        .map(|c| c.contact(hand.mu, hand.contact_model()))
        .collect();
    // The can's weight (0.37 kg) at its centre.
    let load = Load {
        force: Vec3::new(0.0, 0.0, -0.37 * 9.81),
        point: Vec3::zeros(),
        couple: Vec3::zeros(),
    };
    let eval = evaluate(&fc, &load, &Options::default());
    let per_contact = contact_efforts(&eval);
    assert_eq!(per_contact.len(), 3);
    // The fingers together hold the weight (the triangle inequality: the efforts sum to
    // at least it), and each pushes: none is zero or non-finite.
    assert!(
        per_contact.iter().sum::<f64>() >= 0.37 * 9.81 - 1e-9,
        "{per_contact:?}"
    );
    assert!(
        per_contact.iter().all(|e| e.is_finite() && *e > 0.0),
        "{per_contact:?}"
    );
    // Each contact's effort goes to exactly one finger of the three: the same efforts,
    // in some order, none lost, none twice.
    let per_finger = finger_efforts(&g, &per_contact, 3);
    let sorted = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v
    };
    assert_eq!(sorted(&per_finger), sorted(&per_contact), "{per_finger:?}");
    assert!(check_efforts(&hand, &per_finger).is_ok(), "{per_finger:?}");
    let mut weak = hand.clone();
    weak.max_force = 0.5;
    let r = check_efforts(&weak, &per_finger).unwrap_err();
    assert_eq!(r.reason(), "force_limit");
    assert!(matches!(r, Rejection::ForceLimit { force, .. } if force > 0.5));
    assert!(check_efforts(&hand, &[f64::NAN]).is_err());
}
