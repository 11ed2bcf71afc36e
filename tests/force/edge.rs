//! The degenerate-input table (docs/method.md, "The degenerate-input table"): every
//! status with its reason, one case a line.

use graspd::force::{
    Contact, ContactModel, Interaction, Load, Method, Options, Status, Vec3, evaluate,
};

fn c(x: f64, y: f64, z: f64) -> Contact {
    Contact {
        position: Vec3::new(x, y, z),
        normal: None,
        mu: 0.5,
        model: ContactModel::Point,
    }
}

fn load(f: [f64; 3], couple: [f64; 3]) -> Load {
    Load {
        force: Vec3::from(f),
        point: Vec3::zeros(),
        couple: Vec3::from(couple),
    }
}

const TRIANGLE: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [-0.5, 0.8, 0.0], [-0.5, -0.8, 0.1]];
const SQUARE: [[f64; 3]; 4] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, -1.0, 0.0],
];

fn pts(p: &[[f64; 3]]) -> Vec<Contact> {
    p.iter().map(|q| c(q[0], q[1], q[2])).collect()
}

/// `case!(name, contacts, load, options, status, reason fragment)`.
macro_rules! case {
    ($name:ident, $contacts:expr, $load:expr, $options:expr, $status:ident, $fragment:expr) => {
        #[test]
        fn $name() {
            let contacts: Vec<Contact> = $contacts;
            let ev = evaluate(&contacts, &$load, &$options);
            assert_eq!(ev.status, Status::$status, "{:?}", ev.reason);
            match $fragment {
                None => assert_eq!(ev.reason, None),
                Some(f) => {
                    let r: &str = ev.reason.expect("a reason");
                    assert!(r.contains(f), "reason {r:?} lacks {f:?}");
                }
            }
        }
    };
}

const Z: [f64; 3] = [0.0, 0.0, 0.0];
const DOWN: [f64; 3] = [0.0, 0.0, -9.81];
const TWIST: [f64; 3] = [0.0, 0.0, 0.5];

case!(
    one_contact,
    pts(&TRIANGLE[..1]),
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("at least 2")
);
case!(
    seventeen_contacts,
    vec![c(1.0, 0.0, 0.0); 17],
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("more than 16")
);
case!(
    nan_position,
    vec![c(f64::NAN, 0.0, 0.0), c(1.0, 0.0, 0.0)],
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("not finite")
);
case!(
    zero_mu,
    vec![
        Contact {
            mu: 0.0,
            ..c(1.0, 0.0, 0.0)
        },
        c(-1.0, 0.0, 0.0)
    ],
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("mu")
);
case!(
    zero_normal,
    vec![
        Contact {
            normal: Some(Vec3::zeros()),
            ..c(1.0, 0.0, 0.0)
        },
        c(-1.0, 0.0, 0.0)
    ],
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("normal")
);
case!(
    zero_safety,
    pts(&TRIANGLE),
    load(DOWN, Z),
    Options {
        safety: 0.0,
        ..Options::default()
    },
    IllPosed,
    Some("safety")
);
case!(
    zero_load_force,
    pts(&TRIANGLE),
    load(Z, TWIST),
    Options::default(),
    IllPosed,
    Some("no wrench axis")
);
case!(
    coincident,
    vec![c(1.0, 2.0, 3.0); 4],
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("coincide")
);
case!(
    contact_at_centroid,
    pts(&[[-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]),
    load(DOWN, Z),
    Options::default(),
    IllPosed,
    Some("centroid")
);
case!(
    overflow,
    pts(&[
        [1e300, 0.0, 0.0],
        [-1e300, 1e300, 0.0],
        [0.0, -1e300, 1e300]
    ]),
    load([1e300, 1e300, 0.0], Z),
    Options::default(),
    IllPosed,
    Some("overflow")
);
case!(
    two_contacts_twisted,
    pts(&[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
    load(DOWN, [0.4, 0.0, 0.0]),
    Options::default(),
    Infeasible,
    Some("collinear")
);
// The same on a line across the load that no body axis runs along: the reason is
// chosen from the moment about the line, both taken in the world frame.
case!(
    two_contacts_twisted_off_axes,
    pts(&[[0.6, 0.8, 0.0], [-0.6, -0.8, 0.0]]),
    load([0.0, 0.3, -1.0], [0.24, 0.32, 0.0]),
    Options::default(),
    Infeasible,
    Some("collinear")
);
case!(
    collinear_three_twisted,
    pts(&[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.3, 0.0, 0.0]]),
    load(DOWN, [0.4, 0.0, 0.0]),
    Options::default(),
    Infeasible,
    Some("collinear")
);
case!(
    on_axis_with_moment,
    pts(&[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, 0.4]]),
    load(DOWN, TWIST),
    Options::default(),
    Infeasible,
    Some("parallel to the load's wrench axis")
);
case!(
    method_ii_two_non_planar,
    pts(&[[1.0, 0.0, 0.5], [-1.0, 0.0, -0.5]]),
    load([0.0, 0.0, 1.0], [0.0, 0.0, 0.2]),
    Options {
        method: Method::II,
        ..Options::default()
    },
    Infeasible,
    Some("method II")
);
case!(
    paper_fails_on_a_square,
    pts(&SQUARE),
    load(DOWN, TWIST),
    Options {
        interaction: Interaction::Paper,
        ..Options::default()
    },
    InteractionFailed,
    Some("pseudo-inverse")
);
case!(
    combinatorial_on_a_square,
    pts(&SQUARE),
    load(DOWN, TWIST),
    Options::default(),
    Ok,
    None::<&str>
);
case!(
    radial_on_a_square,
    pts(&SQUARE),
    load(DOWN, TWIST),
    Options {
        interaction: Interaction::Radial,
        ..Options::default()
    },
    Ok,
    None::<&str>
);
case!(
    pinch,
    pts(&[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
    load(DOWN, Z),
    Options::default(),
    Ok,
    None::<&str>
);
case!(
    pinch_method_ii,
    pts(&[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),
    load(DOWN, Z),
    Options {
        method: Method::II,
        ..Options::default()
    },
    Ok,
    None::<&str>
);

/// Method I handles the two non-planar contacts that Method II cannot (docs/method.md,
/// "Method II and the eq (12) correction").
#[test]
fn method_i_handles_two_non_planar_contacts_without_twist_about_their_line() {
    let contacts = pts(&[[1.0, 0.0, 0.5], [-1.0, 0.0, -0.5]]);
    // Moment about the line (2, 0, 1) is zero: c along z is balanced by a moment
    // component along x.
    let ev = evaluate(
        &contacts,
        &load([0.0, 0.0, 1.0], [-0.1, 0.0, 0.2]),
        &Options::default(),
    );
    assert_eq!(ev.status, Status::Ok, "{:?}", ev.reason);
    assert!(ev.residual_force < 1e-12 && ev.residual_moment < 1e-12);
}

/// The paper's pseudo-inverse direction on this planar square (contacts in order
/// around it) is (1, 0, 1, 0): fingers 2 and 4 get no squeeze, so no positive scale
/// meets their bounds (docs/method.md, "The pseudo-inverse variant and its known
/// failure"). Its failure status keeps the equilibrating forces.
#[test]
fn paper_failure_keeps_the_equilibrating_forces() {
    let opts = Options {
        interaction: Interaction::Paper,
        ..Options::default()
    };
    let ev = evaluate(&pts(&SQUARE), &load(DOWN, TWIST), &opts);
    assert_eq!(ev.status, Status::InteractionFailed);
    assert_eq!(ev.fingers().len(), 4);
    assert!(ev.fingers().iter().all(|f| f.interaction_magnitude == 0.0));
    assert!(
        ev.fingers()
            .iter()
            .all(|f| (f.equilibrating_force.z + 9.81 / 4.0).abs() < 1e-12)
    );
}

/// The paper's pseudo-inverse variant fails in most random grasps with n − k > 1
/// (about 85% of random directions; docs/method.md, "The pseudo-inverse variant and
/// its known failure"); the combinatorial one never does.
#[test]
fn paper_variant_fails_in_most_random_grasps_with_several_degrees_of_freedom() {
    let mut s: u64 = 7;
    let mut rnd = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let (mut tried, mut failed) = (0, 0);
    while tried < 300 {
        let n = 5 + (rnd().abs() * 3.0) as usize;
        let contacts: Vec<Contact> = (0..n).map(|_| c(rnd(), rnd(), rnd())).collect();
        let l = Load {
            force: Vec3::new(rnd(), rnd(), rnd()) * 5.0,
            point: Vec3::new(rnd(), rnd(), rnd()),
            couple: Vec3::new(rnd(), rnd(), rnd()),
        };
        let comb = evaluate(&contacts, &l, &Options::default());
        if comb.status != Status::Ok || n - comb.interaction_rank as usize <= 1 {
            continue;
        }
        tried += 1;
        let paper = evaluate(
            &contacts,
            &l,
            &Options {
                interaction: Interaction::Paper,
                ..Options::default()
            },
        );
        failed += usize::from(paper.status == Status::InteractionFailed);
    }
    eprintln!("paper variant failed in {failed}/{tried} grasps with n - k > 1");
    assert!(failed * 2 > tried, "{failed}/{tried}");
}
