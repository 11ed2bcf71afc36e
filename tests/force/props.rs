//! Property tests of the sub-optimal method over random contact sets (n = 2..8,
//! Methods I and II): equilibrium, friction by construction, invariances, scaling.

use crate::util::force as force_common;

use force_common::{Problem, moment_about_centroid, problem, scale, spread};
use graspd::force::{
    Contact, ContactModel, Evaluation, Interaction, Load, Options, Status, Vec3, evaluate,
    evaluate_with_x_axis,
};
use nalgebra::{Rotation3, Unit};
use proptest::prelude::*;

fn run(p: &Problem) -> Evaluation {
    evaluate(&p.contacts, &p.load, &p.options)
}

/// Every finger force of `a` equals `map(b's)` to `tol` relative to the largest
/// force, widened in proportion for ill-conditioned grasps whose finger forces exceed
/// 100× the load `f` (round-off grows with the internal forces, e.g. a 0.1 N load
/// with a 1.5 N·m twist at mu = 0.1 gives 1000 N fingers).
fn same_forces(
    a: &Evaluation,
    b: &Evaluation,
    f: f64,
    map: impl Fn(usize, &Vec3) -> Vec3,
    tol: f64,
) -> Result<(), TestCaseError> {
    prop_assert_eq!(a.status, b.status);
    let s = scale(a).max(scale(b));
    let tol = tol * (s / (100.0 * f)).max(1.0);
    for (i, fa) in a.fingers().iter().enumerate() {
        let fb = map(i, &b.fingers()[i].force);
        prop_assert!(
            (fa.force - fb).norm() <= tol * s,
            "finger {}: {:?} vs {:?}",
            i,
            fa.force,
            fb
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// The fingers supply the load: their forces, summed here (not the kernel's own
    /// residual), equal the load force, and their moments about the origin the load's
    /// (`r x f + C`), to 1e-9 relative whenever the grasp is feasible (force: of
    /// max(f, max |F_i|); moment: of |M| + that · spread).
    #[test]
    fn the_finger_forces_sum_to_the_load(p in problem(2..=8)) {
        let ev = run(&p);
        prop_assume!(ev.status == Status::Ok);
        let mut force = Vec3::zeros();
        let mut moment = Vec3::zeros();
        for (finger, contact) in ev.fingers().iter().zip(&p.contacts) {
            force += finger.force;
            moment += contact.position.cross(&finger.force);
            prop_assert_eq!(finger.torsion, 0.0, "point contacts exert no torsion");
        }
        let load_moment = p.load.point.cross(&p.load.force) + p.load.couple;
        let f = p.load.force.norm().max(ev.max_finger_force);
        let m = moment_about_centroid(&p.contacts, &p.load).norm();
        let scale_m = m + f * (spread(&p.contacts) + p.contacts[0].position.norm());
        prop_assert!((force - p.load.force).norm() <= 1e-9 * f,
            "the forces sum to {:?}, the load is {:?}", force, p.load.force);
        prop_assert!((moment - load_moment).norm() <= 1e-9 * scale_m,
            "the moments sum to {:?}, the load's is {:?}", moment, load_moment);
        // The kernel's own residuals agree with the sums.
        prop_assert!(ev.residual_force <= 1e-9 * f, "force residual {}", ev.residual_force);
    }

    /// Every finger meets its design mu on its postulated normal, and the tightest
    /// sits exactly on it unless every finger at its bound is at the clamp L_i = 0
    /// (step A already squeezes enough there).
    #[test]
    fn predicted_friction_is_at_most_design_mu(p in problem(3..=8), safety in 1.0f64..3.0) {
        let options = Options { safety, ..p.options };
        let ev = evaluate(&p.contacts, &p.load, &options);
        prop_assume!(ev.status == Status::Ok);
        let mut tightest: f64 = 0.0;
        for (f, c) in ev.fingers().iter().zip(&p.contacts) {
            let design = c.mu / safety;
            let t = f.tan_phi_predicted.expect("finite by construction");
            prop_assert!(t <= design + 1e-9, "tan phi {} > design mu {}", t, design);
            tightest = tightest.max(t / design);
        }
        let at_bound_positive = ev.fingers().iter().any(|f| {
            f.lower_bound > 1e-9 * scale(&ev)
                && (f.interaction_magnitude - f.lower_bound).abs() <= 1e-9 * scale(&ev)
        });
        if at_bound_positive {
            prop_assert!((tightest - 1.0).abs() <= 1e-9, "tightest tan phi / mu = {}", tightest);
        }
    }

    /// World results do not depend on the choice of X_B.
    #[test]
    fn invariant_to_the_body_x_axis(p in problem(2..=8), hint in prop::array::uniform3(-1.0f64..1.0)) {
        let a = run(&p);
        let b = evaluate_with_x_axis(&p.contacts, &p.load, &p.options, Some(Vec3::from(hint)));
        same_forces(&a, &b, p.load.force.norm(), |_, v| *v, 1e-9)?;
    }

    /// A rigid motion of the whole problem moves the forces with it.
    #[test]
    fn invariant_to_rigid_motion(
        p in problem(2..=8),
        axis in prop::array::uniform3(-1.0f64..1.0).prop_filter("axis", |a| Vec3::from(*a).norm() > 0.1),
        angle in -3.1f64..3.1,
        shift in prop::array::uniform3(-5.0f64..5.0),
    ) {
        let rot = Rotation3::from_axis_angle(&Unit::new_normalize(Vec3::from(axis)), angle);
        let t = Vec3::from(shift);
        let moved = Problem {
            contacts: p.contacts.iter().map(|c| Contact {
                position: rot * c.position + t,
                normal: c.normal.map(|n| rot * n),
                mu: c.mu,
                model: ContactModel::Point,
            }).collect(),
            load: Load { force: rot * p.load.force, point: rot * p.load.point + t, couple: rot * p.load.couple },
            options: p.options,
        };
        let a = run(&p);
        let b = run(&moved);
        same_forces(&b, &a, p.load.force.norm(), |_, v| rot * v, 1e-9)?;
        for (fa, fb) in a.fingers().iter().zip(b.fingers()) {
            prop_assert_eq!(fa.slips, fb.slips);
        }
    }

    /// Renumbering the fingers renumbers the results (combinatorial variant).
    #[test]
    fn invariant_to_renumbering(p in problem(2..=8), seed in any::<u64>()) {
        let n = p.contacts.len();
        let mut perm: Vec<usize> = (0..n).collect();
        let mut s = seed;
        for i in (1..n).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            perm.swap(i, (s >> 33) as usize % (i + 1));
        }
        let shuffled = Problem {
            contacts: perm.iter().map(|&i| p.contacts[i]).collect(),
            ..p.clone()
        };
        let a = run(&p);
        let b = run(&shuffled);
        prop_assert_eq!(a.status, b.status);
        let s = scale(&a);
        let widen = (s / (100.0 * p.load.force.norm())).max(1.0);
        for (j, &i) in perm.iter().enumerate() {
            let (fa, fb) = (&a.fingers()[i], &b.fingers()[j]);
            prop_assert!((fa.force - fb.force).norm() <= 1e-9 * widen * s, "finger {}: {:?} vs {:?}", i, fa.force, fb.force);
        }
    }

    /// Forces scale linearly with the load (force and couple scaled by lambda > 0).
    #[test]
    fn linear_in_the_load(p in problem(2..=8), lambda in 0.01f64..100.0) {
        let scaled = Problem {
            load: Load { force: p.load.force * lambda, couple: p.load.couple * lambda, ..p.load },
            ..p.clone()
        };
        let a = run(&p);
        let b = run(&scaled);
        same_forces(&b, &a, p.load.force.norm() * lambda, |_, v| v * lambda, 1e-9)?;
    }

    /// All three variants agree when n − k = 1 (3 contacts, or 4 non-coplanar).
    #[test]
    fn variants_agree_when_one_degree_of_freedom(p in problem(3..=4)) {
        let a = run(&p);
        prop_assume!(a.status == Status::Ok && p.contacts.len() - a.interaction_rank as usize == 1);
        for interaction in [Interaction::Paper, Interaction::Radial] {
            let b = evaluate(&p.contacts, &p.load, &Options { interaction, ..p.options });
            prop_assert_eq!(&a.fingers, &b.fingers);
        }
    }
}

/// The generator is not degenerate: most problems are feasible, both n − k = 1 and
/// n − k > 1 occur, and the "tightest equals mu" branch is exercised.
#[test]
fn the_generator_covers_the_cases() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (mut ok, mut one_dof, mut more_dof, mut at_mu, mut infeasible_n2) = (0, 0, 0, 0, 0);
    let total = 400;
    for _ in 0..total {
        let p = problem(2..=8).new_tree(&mut runner).unwrap().current();
        let ev = run(&p);
        let n = p.contacts.len();
        if ev.status == Status::Ok {
            ok += 1;
            if n - ev.interaction_rank as usize == 1 {
                one_dof += 1
            } else {
                more_dof += 1
            }
            let t = ev
                .fingers()
                .iter()
                .zip(&p.contacts)
                .map(|(f, c)| f.tan_phi_predicted.unwrap() / c.mu)
                .fold(0.0, f64::max);
            if (t - 1.0).abs() < 1e-9 {
                at_mu += 1
            }
        } else if n == 2 && ev.status == Status::Infeasible {
            infeasible_n2 += 1;
        }
    }
    eprintln!(
        "ok {ok}/{total}, n-k=1 {one_dof}, n-k>1 {more_dof}, tightest at mu {at_mu}, infeasible n=2 {infeasible_n2}"
    );
    assert!(ok > total * 3 / 4 && one_dof > 50 && more_dof > 50 && at_mu > ok * 9 / 10);
}
