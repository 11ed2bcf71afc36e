//! The paper's Examples (a) and (b) reproduce to ±0.01 (docs/method.md, "Reproducing
//! the printed examples").

use graspd::force::optimal::OptimalStatus;
use graspd::force::{
    Contact, ContactModel, Evaluation, Interaction, Load, Method, Options, Status, Vec3, evaluate,
    optimal,
};

const TOL: f64 = 0.01;

fn close(a: Vec3, b: [f64; 3]) -> bool {
    (a - Vec3::from(b)).amax() <= TOL
}

macro_rules! assert_vec {
    ($got:expr, $want:expr, $what:expr) => {
        assert!(
            close($got, $want),
            "{}: got {:?}, paper {:?}",
            $what,
            $got,
            $want
        );
    };
}

/// Example (a), hex nut: the exact regular hexagon of radius 0.025 m (alternate
/// corners; the printed 0.0216 is 0.025 cos 30°), +10 N along z, +1 N·m about z.
fn example_a() -> (Vec<Contact>, Load) {
    let r = 0.025;
    let s = r * (30f64).to_radians().cos();
    let pts = [[s, -r / 2.0, 0.0], [-s, -r / 2.0, 0.0], [0.0, r, 0.0]];
    let contacts = pts
        .iter()
        .map(|p| {
            let p = Vec3::from(*p);
            Contact {
                position: p,
                normal: Some(p.normalize()),
                mu: 0.25,
                model: ContactModel::Point,
            }
        })
        .collect();
    let load = Load {
        force: Vec3::new(0.0, 0.0, 10.0),
        point: Vec3::zeros(),
        couple: Vec3::new(0.0, 0.0, 1.0),
    };
    (contacts, load)
}

/// Example (b), unit sphere: true normals radial from its centre.
fn example_b() -> (Vec<Contact>, Load) {
    let k = 1.0 / 3f64.sqrt();
    let pts = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [-k, -k, -k],
    ];
    let contacts = pts
        .iter()
        .map(|p| Contact {
            position: Vec3::from(*p),
            normal: Some(Vec3::from(*p)),
            mu: 0.25,
            model: ContactModel::Point,
        })
        .collect();
    let load = Load {
        force: Vec3::new(1.0, 1.0, 1.0),
        point: Vec3::new(0.5, 1.0, 0.5),
        couple: Vec3::new(0.0, 0.0, 1.0),
    };
    (contacts, load)
}

fn run(contacts: &[Contact], load: &Load, method: Method) -> Evaluation {
    let options = Options {
        method,
        ..Options::default()
    };
    let ev = evaluate(contacts, load, &options);
    assert_eq!(ev.status, Status::Ok, "{:?}", ev.reason);
    ev
}

#[test]
fn example_a_reproduces_every_printed_value() {
    let (contacts, load) = example_a();
    for method in [Method::I, Method::II] {
        let ev = run(&contacts, &load, method);
        let f = ev.fingers();
        // Equilibrating forces F2, F3 (the printed "−13.33j" of F3 is a typo for i).
        assert_vec!(f[1].equilibrating_force, [6.6667, -11.5470, 3.3333], "F2");
        assert_vec!(f[2].equilibrating_force, [-13.3333, 0.0, 3.3333], "F3");
        assert_vec!(
            f[0].equilibrating_force,
            [6.6667, 11.5470, 3.3333],
            "F1 (by symmetry)"
        );
        // Interaction forces F1I, F3I.
        assert_vec!(f[0].interaction_force, [-47.6095, 27.4874, 0.0], "F1I");
        assert_vec!(f[2].interaction_force, [0.0, -54.9747, 0.0], "F3I");
        for (i, fi) in f.iter().enumerate() {
            assert!(
                (fi.interaction_magnitude - 54.9747).abs() < TOL,
                "F{}I",
                i + 1
            );
            let p = fi.tan_phi_predicted.unwrap();
            let a = fi.tan_phi_actual.unwrap();
            assert!((p - 0.25).abs() < 1e-9, "predicted tan phi {i}: {p}");
            assert!((a - 0.25).abs() < 1e-9, "actual tan phi {i}: {a}");
            assert_eq!(fi.slips, Some(false));
        }
        let axis = ev.axis.unwrap();
        assert!((axis.force - 10.0).abs() < 1e-12 && (axis.moment - 1.0).abs() < 1e-12);
        assert!((axis.pitch - 0.1).abs() < 1e-12);
        assert!(ev.residual_force < 1e-12 && ev.residual_moment < 1e-12);
        assert_eq!(ev.interaction_rank, 2);
    }
}

#[test]
fn example_a_optimal_baselines() {
    let (contacts, load) = example_a();
    let options = Options::default();
    let ev = evaluate(&contacts, &load, &options);
    let opt = optimal::solve(&contacts, &load, &options, &ev);
    // n − k = 1: the LP optimum is the sub-optimal answer.
    let lp = opt.lp_max_interaction.unwrap();
    assert!(
        (lp - ev.max_interaction).abs() < 1e-5 * lp,
        "lp {lp} vs {}",
        ev.max_interaction
    );
    // The sub-optimal forces sit on the true cones, so the SOCP can only do better.
    let socp = opt.socp_max_finger_force.unwrap();
    assert_eq!(opt.socp_status, OptimalStatus::Optimal);
    assert!(
        socp <= ev.max_finger_force * (1.0 + 1e-6),
        "{socp} > {}",
        ev.max_finger_force
    );
    assert_eq!(
        opt.normals_source,
        graspd::force::optimal::ConeNormals::True
    );
}

/// The printed table: predicted 0.25, 0.16, 0.08, 0.00; actual 0.43, 0.32, 0.23, 0.00.
/// Finger 3's predicted value computes to 0.089, not the printed 0.08 (most likely a
/// slip in the paper: docs/method.md, "Reproducing the printed examples"); every other
/// entry reproduces to ±0.01.
#[test]
fn example_b_reproduces_the_printed_table() {
    let (contacts, load) = example_b();
    let ev = run(&contacts, &load, Method::I);
    let axis = ev.axis.unwrap();
    assert!(
        (axis.moment - 1.0 / 3f64.sqrt()).abs() < 1e-12,
        "c = C·u = 1/√3"
    );
    assert!((axis.pitch - 1.0 / 3.0).abs() < 1e-12);
    let predicted = [0.25, 0.16, 0.089, 0.00];
    let printed_predicted = [0.25, 0.16, 0.08, 0.00];
    let actual = [0.43, 0.32, 0.23, 0.00];
    for (i, f) in ev.fingers().iter().enumerate() {
        let p = f.tan_phi_predicted.unwrap();
        let a = f.tan_phi_actual.unwrap();
        assert!(
            (p - predicted[i]).abs() < TOL / 2.0,
            "finger {} predicted {p}",
            i + 1
        );
        assert!((a - actual[i]).abs() < TOL, "finger {} actual {a}", i + 1);
        if i != 2 {
            assert!(
                (p - printed_predicted[i]).abs() < TOL,
                "finger {} printed",
                i + 1
            );
        }
    }
    let p3 = ev.fingers()[2].tan_phi_predicted.unwrap();
    assert!(
        (p3 - 0.08).abs() > 0.008,
        "finger 3 predicted {p3}: the printed 0.08 is off"
    );
    // Fingers 1-3 slip at mu = 0.25 on the true normals, the paper's warning.
    let slips: Vec<_> = ev.fingers().iter().map(|f| f.slips.unwrap()).collect();
    assert_eq!(slips, [true, true, false, false]);
    assert!(ev.residual_force < 1e-12 && ev.residual_moment < 1e-12);
}

/// Method II on Example (b), where the axis misses the centroid by 0.24 m: its in-plane
/// forces are Method I's there (`S_xz = S_yz = 0`) and its axial forces solve eq (8) (eq
/// (12) as corrected), so it gives the same forces and the printed actual friction again,
/// and the forces, summed here, supply the load. Eq (12) as printed would miss the load by
/// 0.077 N (docs/method.md, "Method II and the eq (12) correction").
#[test]
fn example_b_method_ii_gives_the_printed_table_too() {
    let (contacts, load) = example_b();
    let one = run(&contacts, &load, Method::I);
    let two = run(&contacts, &load, Method::II);
    let actual = [0.43, 0.32, 0.23, 0.00];
    let mut force = Vec3::zeros();
    let mut moment = Vec3::zeros();
    for (i, (a, b)) in one.fingers().iter().zip(two.fingers()).enumerate() {
        assert!(
            (a.force - b.force).norm() < 1e-9,
            "finger {}: {:?} vs {:?}",
            i + 1,
            a.force,
            b.force
        );
        let t = b.tan_phi_actual.unwrap();
        assert!((t - actual[i]).abs() < TOL, "finger {} actual {t}", i + 1);
        force += b.force;
        moment += contacts[i].position.cross(&b.force);
    }
    assert!((force - load.force).norm() < 1e-9, "{force:?}");
    let want = load.point.cross(&load.force) + load.couple;
    assert!((moment - want).norm() < 1e-9, "{moment:?} vs {want:?}");
}

#[test]
fn example_b_all_variants_agree_when_n_minus_k_is_one() {
    let (contacts, load) = example_b();
    let base = run(&contacts, &load, Method::I);
    assert_eq!(base.interaction_rank, 3);
    for interaction in [Interaction::Paper, Interaction::Radial] {
        let ev = evaluate(
            &contacts,
            &load,
            &Options {
                interaction,
                ..Options::default()
            },
        );
        assert_eq!(ev.fingers, base.fingers);
    }
}
