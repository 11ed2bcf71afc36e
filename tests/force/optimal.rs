//! The optimal baselines against the sub-optimal method: the LP optimum is never
//! above the combinatorial step B's, and equals it when n − k = 1; the SOCP
//! never needs a larger finger force than the sub-optimal forces when those lie in
//! the same friction cones.

use crate::util::force as force_common;
mod soft;

use force_common::{moment_about_centroid, problem};
use graspd::force::optimal::OptimalStatus;
use graspd::force::{Contact, ContactModel, Load, Options, Status, Vec3, evaluate, optimal};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn lp_is_at_most_the_sub_optimal_interaction(p in problem(3..=8)) {
        let ev = evaluate(&p.contacts, &p.load, &p.options);
        prop_assume!(ev.status == Status::Ok);
        let opt = optimal::solve(&p.contacts, &p.load, &p.options, &ev);
        let lp = opt.lp_max_interaction.expect("the LP is always feasible");
        let sub = ev.max_interaction;
        prop_assert!(lp <= sub * (1.0 + 1e-6) + 1e-9, "lp {} > sub-optimal {}", lp, sub);
        if p.contacts.len() - ev.interaction_rank as usize == 1 {
            prop_assert!((lp - sub).abs() <= 1e-5 * sub.max(1e-9), "n-k=1: lp {} vs {}", lp, sub);
        }
        let ratio = opt.interaction_ratio.unwrap_or(1.0);
        prop_assert!(ratio >= 1.0 - 1e-6, "ratio {}", ratio);
    }

    /// The SOCP is solved over the cones of the normals it reports (true where given,
    /// postulated elsewhere) at the design mu; whenever the sub-optimal forces lie in
    /// those cones they are a feasible point, so the optimum is no larger. Its own
    /// forces balance the load and lie in the cones.
    #[test]
    fn socp_is_at_most_the_sub_optimal_finger_force(p in problem(3..=8)) {
        let ev = evaluate(&p.contacts, &p.load, &p.options);
        prop_assume!(ev.status == Status::Ok);
        let opt = optimal::solve(&p.contacts, &p.load, &p.options, &ev);
        let in_cones = ev.fingers().iter().zip(&p.contacts).all(|(f, c)| match c.normal {
            Some(_) => f.tan_phi_actual.is_some_and(|t| t <= c.mu * (1.0 + 1e-9)),
            None => true,
        });
        if in_cones {
            prop_assert!(matches!(opt.socp_status, OptimalStatus::Optimal | OptimalStatus::AlmostOptimal),
                "{:?}", opt.socp_status);
            let socp = opt.socp_max_finger_force.unwrap();
            prop_assert!(socp <= ev.max_finger_force * (1.0 + 1e-6),
                "socp {} > sub-optimal {}", socp, ev.max_finger_force);
        }
        if let Some(forces) = &opt.socp_forces {
            check_socp_forces(&p.contacts, &p.load, forces)?;
            let sum = opt.socp_sum_normal.unwrap();
            let normal_sum: f64 = forces.iter().zip(&p.contacts).map(|(f, c)| -f.dot(&normal(c, &p.contacts))).sum();
            prop_assert!(sum <= normal_sum * (1.0 + 1e-6) + 1e-9, "min-sum {} > {}", sum, normal_sum);
        }
    }
}

fn normal(c: &Contact, all: &[Contact]) -> Vec3 {
    let centroid = all.iter().map(|c| c.position).sum::<Vec3>() / all.len() as f64;
    c.normal.unwrap_or((c.position - centroid).normalize())
}

fn check_socp_forces(
    contacts: &[Contact],
    load: &Load,
    forces: &[Vec3],
) -> Result<(), TestCaseError> {
    let centroid = contacts.iter().map(|c| c.position).sum::<Vec3>() / contacts.len() as f64;
    let f = load.force.norm();
    let sum: Vec3 = forces.iter().sum();
    let moment: Vec3 = forces
        .iter()
        .zip(contacts)
        .map(|(fi, c)| (c.position - centroid).cross(fi))
        .sum();
    prop_assert!((sum - load.force).norm() <= 1e-6 * f, "socp force residual");
    let m = moment_about_centroid(contacts, load);
    prop_assert!(
        (moment - m).norm() <= 1e-6 * (m.norm() + f * 2.0),
        "socp moment residual"
    );
    let biggest = forces.iter().fold(0.0f64, |a, v| a.max(v.norm()));
    for (fi, c) in forces.iter().zip(contacts) {
        let n = normal(c, contacts);
        let fnorm = -fi.dot(&n);
        let ft = (fi + n * fnorm).norm();
        prop_assert!(
            ft <= c.mu * fnorm + 1e-6 * biggest,
            "cone: {} > {} * {}",
            ft,
            c.mu,
            fnorm
        );
    }
    Ok(())
}

/// Example: two opposed contacts cannot resist a moment about their line; the SOCP
/// says infeasible and the sub-optimal method says why.
#[test]
fn two_contacts_under_a_twist_about_their_line() {
    let contacts = [-1.0, 1.0].map(|x| Contact {
        position: Vec3::new(x, 0.0, 0.0),
        normal: Some(Vec3::new(x, 0.0, 0.0)),
        mu: 0.5,
        model: ContactModel::Point,
    });
    let load = Load {
        force: Vec3::new(0.0, 0.0, -1.0),
        point: Vec3::zeros(),
        couple: Vec3::new(0.3, 0.0, 0.0),
    };
    let ev = evaluate(&contacts, &load, &Options::default());
    assert_eq!(ev.status, Status::Infeasible);
    assert!(ev.reason.unwrap().contains("collinear"), "{:?}", ev.reason);
    let opt = optimal::solve(&contacts, &load, &Options::default(), &ev);
    assert_eq!(opt.socp_status, OptimalStatus::Infeasible);
    assert_eq!(opt.socp_max_finger_force, None);
}

/// A pinch holding a weight: the SOCP optimum is the textbook one,
/// `|F| = (W/2) sqrt(1 + 1/mu²)`, and the sub-optimal method finds the same.
#[test]
fn pinch_matches_the_textbook_optimum() {
    let mu = 0.5;
    let contacts = [-1.0, 1.0].map(|x| Contact {
        position: Vec3::new(0.05 * x, 0.0, 0.0),
        normal: Some(Vec3::new(x, 0.0, 0.0)),
        mu,
        model: ContactModel::Point,
    });
    let load = Load {
        force: Vec3::new(0.0, 0.0, 9.81),
        point: Vec3::zeros(),
        couple: Vec3::zeros(),
    };
    let ev = evaluate(&contacts, &load, &Options::default());
    assert_eq!(ev.status, Status::Ok, "{:?}", ev.reason);
    let want = 9.81 / 2.0 * (1.0 + 1.0 / (mu * mu)).sqrt();
    assert!(
        (ev.max_finger_force - want).abs() < 1e-9,
        "{} vs {want}",
        ev.max_finger_force
    );
    let opt = optimal::solve(&contacts, &load, &Options::default(), &ev);
    let socp = opt.socp_max_finger_force.unwrap();
    assert!((socp - want).abs() < 1e-5 * want, "{socp} vs {want}");
    assert!((opt.finger_force_ratio.unwrap() - 1.0).abs() < 1e-5);
    // Sum of normal forces: W / mu.
    assert!((opt.socp_sum_normal.unwrap() - 9.81 / mu).abs() < 1e-5 * 9.81 / mu);
}

/// The properties above are not vacuous: the SOCP solves, the sub-optimal forces lie
/// in the true cones in a few cases with true normals, and the LP is strictly better
/// than the combinatorial vertex in some n − k > 1 cases.
#[test]
fn the_baseline_properties_are_exercised() {
    use proptest::strategy::{Strategy, ValueTree};
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (mut solved, mut true_in_cones, mut lp_strict, mut ratios) = (0, 0, 0, vec![]);
    for _ in 0..200 {
        let p = problem(3..=8).new_tree(&mut runner).unwrap().current();
        let ev = evaluate(&p.contacts, &p.load, &p.options);
        if ev.status != Status::Ok {
            continue;
        }
        let opt = optimal::solve(&p.contacts, &p.load, &p.options, &ev);
        solved += usize::from(opt.socp_status == OptimalStatus::Optimal);
        if p.contacts[0].normal.is_some() && ev.fingers().iter().all(|f| f.slips == Some(false)) {
            true_in_cones += 1;
        }
        if opt.lp_max_interaction.unwrap() < ev.max_interaction * (1.0 - 1e-4) {
            lp_strict += 1;
        }
        if let Some(r) = opt.finger_force_ratio {
            ratios.push(r);
        }
    }
    ratios.sort_by(f64::total_cmp);
    let median = ratios.get(ratios.len() / 2).copied().unwrap_or(0.0);
    eprintln!(
        "socp optimal {solved}, true normals in cones {true_in_cones}, lp strictly better {lp_strict}, median finger-force ratio {median:.2}"
    );
    // With true normals the sub-optimal forces rarely fit the cones (the paper's own
    // warning with Example (b): docs/method.md, "Friction: predicted and actual"; about
    // 3 in 100 here); without them (half the cases) they always do.
    assert!(solved > 100 && true_in_cones >= 2 && lp_strict > 10 && median > 1.0);
}
