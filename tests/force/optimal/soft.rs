//! Soft contacts (docs/contact-models.md): torsion about each normal carries the moment
//! about the contacts' line that point forces cannot; every check here sums the
//! fingers' forces and torsions itself and tests each finger's soft limit by hand.

use super::force_common::{contacts, load, moment_about_centroid};
use graspd::force::optimal::OptimalStatus;
use graspd::force::{
    Contact, ContactModel, Evaluation, Load, Options, Status, Vec3, evaluate, friction, optimal,
};
use proptest::prelude::*;

/// A parallel jaw on a 60 mm box: pads at x = ±30 mm with outward normals ±x, a
/// weight `w` hanging `offset` metres along y from the pads' line (so its moment is
/// about that line), mu 0.5 and the given model on both pads.
fn jaw(w: f64, offset: f64, model: ContactModel) -> ([Contact; 2], Load) {
    let contacts = [1.0, -1.0].map(|x| Contact {
        position: Vec3::new(0.03 * x, 0.0, 0.0),
        normal: Some(Vec3::new(x, 0.0, 0.0)),
        mu: 0.5,
        model,
    });
    // The fingers supply the force that holds the weight up, at the centre of mass.
    let load = Load {
        force: Vec3::new(0.0, 0.0, w),
        point: Vec3::new(0.0, offset, 0.0),
        couple: Vec3::zeros(),
    };
    (contacts, load)
}

/// Σ F_i and Σ (p_i − c) × F_i + Σ tau_i n_i against the load, from the fingers alone.
fn equilibrium_error(contacts: &[Contact], load: &Load, ev: &Evaluation) -> (f64, f64) {
    let centroid = contacts.iter().map(|c| c.position).sum::<Vec3>() / contacts.len() as f64;
    let mut sum_f = Vec3::zeros();
    let mut sum_m = Vec3::zeros();
    for (c, f) in contacts.iter().zip(ev.fingers()) {
        let axis = torsion_axis(c, contacts);
        sum_f += f.force;
        sum_m += (c.position - centroid).cross(&f.force) + axis * f.torsion;
    }
    (
        (sum_f - load.force).norm(),
        (sum_m - moment_about_centroid(contacts, load)).norm(),
    )
}

fn torsion_axis(c: &Contact, all: &[Contact]) -> Vec3 {
    let centroid = all.iter().map(|c| c.position).sum::<Vec3>() / all.len() as f64;
    c.normal
        .map(|n| n.normalize())
        .unwrap_or_else(|| (c.position - centroid).normalize())
}

/// `sqrt((F_t / mu)² + (tau / gamma)²) / F_n` on the true normal, computed here.
fn usage_by_hand(c: &Contact, force: &Vec3, torsion: f64) -> f64 {
    let n = c.normal.unwrap().normalize();
    let fn_ = -force.dot(&n);
    let ft = (force + n * fn_).norm();
    let gamma = c.model.gamma();
    let twist = if torsion == 0.0 { 0.0 } else { torsion / gamma };
    (ft / c.mu).hypot(twist) / fn_
}

#[test]
fn point_pads_cannot_hold_an_off_line_weight_and_soft_pads_can() {
    let (point, load) = jaw(4.905, 0.01, ContactModel::Point);
    let ev = evaluate(&point, &load, &Options::default());
    assert_eq!(ev.status, Status::Infeasible);
    assert!(ev.reason.unwrap().contains("collinear"));
    assert!(ev.fingers().iter().all(|f| f.torsion == 0.0));

    // gamma = 0 is a soft pad that resists no twist: the same verdict.
    let (zero, _) = jaw(4.905, 0.01, ContactModel::Soft { gamma: 0.0 });
    assert_eq!(
        evaluate(&zero, &load, &Options::default()).status,
        Status::Infeasible
    );

    let gamma = 2.0 / 3.0 * 0.5 * 0.01; // a 10 mm pad
    let (soft, load) = jaw(4.905, 0.01, ContactModel::Soft { gamma });
    let ev = evaluate(&soft, &load, &Options::default());
    assert_eq!(ev.status, Status::Ok, "{:?}", ev.reason);
    let (ef, em) = equilibrium_error(&soft, &load, &ev);
    assert!(ef < 1e-12 && em < 1e-12, "residuals {ef} {em}");
    // By symmetry each pad carries half the weight and half the moment w·offset; with
    // safety 1 the squeeze puts both exactly at their limit:
    // F_n = sqrt((w / 2 mu)² + (w offset / 2 gamma)²).
    let want_fn = (4.905 / 2.0 / 0.5f64).hypot(4.905 * 0.01 / 2.0 / gamma);
    for (c, f) in soft.iter().zip(ev.fingers()) {
        assert!(
            (f.torsion.abs() - 4.905 * 0.01 / 2.0).abs() < 1e-12,
            "{}",
            f.torsion
        );
        assert!(
            (f.normal_force - want_fn).abs() < 1e-9 * want_fn,
            "{} vs {want_fn}",
            f.normal_force
        );
        assert!((usage_by_hand(c, &f.force, f.torsion) - 1.0).abs() < 1e-9);
        let grip = friction::grip(f.tan_phi_actual, f.normal_force, f.torsion, c.mu, gamma);
        assert!((grip.usage.unwrap() - 1.0).abs() < 1e-9 && f.slips == Some(false));
    }
    // The SOCP over the soft cones finds the same symmetric optimum.
    let opt = optimal::solve(&soft, &load, &Options::default(), &ev);
    assert_eq!(opt.socp_status, OptimalStatus::Optimal);
    let ratio = opt.finger_force_ratio.unwrap();
    assert!((ratio - 1.0).abs() < 1e-4, "ratio {ratio}");
    let torsions = opt.socp_torsions.unwrap();
    assert!((torsions[0] * 1.0 + torsions[1] * -1.0 - 4.905 * 0.01).abs() < 1e-5);

    // A safety factor builds the forces for mu / s and gamma / s: usage 1 / s.
    let safe = Options {
        safety: 1.5,
        ..Options::default()
    };
    let ev = evaluate(&soft, &load, &safe);
    for (c, f) in soft.iter().zip(ev.fingers()) {
        assert!((usage_by_hand(c, &f.force, f.torsion) - 1.0 / 1.5).abs() < 1e-9);
    }
}

#[test]
fn a_weight_beyond_what_the_pad_can_twist_still_balances_but_costs_squeeze() {
    let gamma = 2.0 / 3.0 * 0.5 * 0.005;
    let near = evaluate(
        &jaw(5.0, 0.001, ContactModel::Soft { gamma }).0,
        &jaw(5.0, 0.001, ContactModel::Point).1,
        &Options::default(),
    );
    let far = evaluate(
        &jaw(5.0, 0.02, ContactModel::Soft { gamma }).0,
        &jaw(5.0, 0.02, ContactModel::Point).1,
        &Options::default(),
    );
    assert_eq!((near.status, far.status), (Status::Ok, Status::Ok));
    // The farther the weight from the pads' line, the harder they must squeeze.
    assert!(far.max_finger_force > 5.0 * near.max_finger_force);
}

/// With contacts that are not collinear, point forces carry every moment: a soft
/// model changes nothing, to the bit.
#[test]
fn soft_models_leave_non_collinear_grasps_bit_for_bit() {
    let pts = [
        [0.03, 0.0, 0.0],
        [-0.015, 0.026, 0.0],
        [-0.015, -0.026, 0.01],
    ];
    let make = |model| {
        pts.map(|p| {
            let p = Vec3::from(p);
            Contact {
                position: p,
                normal: Some(p.normalize()),
                mu: 0.4,
                model,
            }
        })
    };
    let load = Load {
        force: Vec3::new(0.3, -0.2, 9.0),
        point: Vec3::new(0.001, 0.002, 0.0),
        couple: Vec3::new(0.01, 0.0, 0.02),
    };
    let a = evaluate(&make(ContactModel::Point), &load, &Options::default());
    let b = evaluate(
        &make(ContactModel::Soft { gamma: 0.004 }),
        &load,
        &Options::default(),
    );
    assert_eq!(a, b);
}

/// Random two-contact soft grasps under random loads: every `Ok` answer balances the
/// load (summed here), every finger meets its design soft limit on its postulated
/// normal, and whenever the forces also meet the real limits on the true normals the
/// SOCP over the same cones needs no larger a finger force.
fn two_soft() -> impl Strategy<Value = (Vec<Contact>, Load, f64)> {
    (contacts(2..=2, true), load(), 0.0005f64..0.02).prop_map(|(mut cs, load, gamma)| {
        cs.iter_mut()
            .for_each(|c| c.model = ContactModel::Soft { gamma });
        (cs, load, gamma)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn soft_pairs_balance_and_stay_within_their_limits((cs, load, gamma) in two_soft()) {
        let ev = evaluate(&cs, &load, &Options::default());
        prop_assume!(ev.status == Status::Ok);
        let scale = ev.max_finger_force.max(load.force.norm());
        let (ef, em) = equilibrium_error(&cs, &load, &ev);
        let spread = (cs[0].position - cs[1].position).norm();
        prop_assert!(ef <= 1e-9 * scale && em <= 1e-9 * scale * spread.max(1.0), "{} {}", ef, em);
        let centroid = (cs[0].position + cs[1].position) / 2.0;
        for (c, f) in cs.iter().zip(ev.fingers()) {
            let e = (c.position - centroid).normalize();
            let fn_ = -f.force.dot(&e);
            let ft = (f.force + e * fn_).norm();
            // The torsion acts about the true normal; on the postulated one the design
            // limit is met with that torsion's size.
            let need = (ft / c.mu).hypot(f.torsion / gamma);
            prop_assert!(need <= fn_ * (1.0 + 1e-9) + 1e-12 * scale, "{} > {}", need, fn_);
        }
        let holds = cs.iter().zip(ev.fingers()).all(|(c, f)| usage_by_hand(c, &f.force, f.torsion) <= 1.0 + 1e-9);
        let opt = optimal::solve(&cs, &load, &Options::default(), &ev);
        if holds {
            prop_assert!(matches!(opt.socp_status, OptimalStatus::Optimal | OptimalStatus::AlmostOptimal), "{:?}", opt.socp_status);
            let socp = opt.socp_max_finger_force.unwrap();
            prop_assert!(socp <= ev.max_finger_force * (1.0 + 1e-6), "{} > {}", socp, ev.max_finger_force);
        }
        if let (Some(forces), Some(torsions)) = (&opt.socp_forces, &opt.socp_torsions) {
            // The SOCP's own answer balances the load with its torsions and meets the
            // soft limits on the normals it used.
            let mut sum_m = Vec3::zeros();
            for ((c, f), t) in cs.iter().zip(forces).zip(torsions) {
                sum_m += (c.position - centroid).cross(f) + torsion_axis(c, &cs) * *t;
                prop_assert!(usage_by_hand(c, f, *t) <= 1.0 + 1e-4, "socp usage {}", usage_by_hand(c, f, *t));
            }
            let m = moment_about_centroid(&cs, &load);
            prop_assert!((sum_m - m).norm() <= 1e-6 * (m.norm() + scale), "socp moment");
        }
    }
}
