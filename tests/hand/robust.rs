//! No panics on any input: non-finite, coincident or absurd contacts, hints and
//! (unvalidated) descriptions give a rejection or a finite pose, never a panic or NaN.

use crate::util::hand::free_space;
use graspd::force::Vec3;
use graspd::hand::builtin;
use graspd::hand::jaw::{JawOptions, plan_jaw};
use graspd::hand::palm::{PalmOptions, plan_palm};
use graspd::object::{SurfacePoint, builtin as objects};
use proptest::prelude::*;

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -0.2f64..0.2,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(0.0),
        1 => Just(1e300),
    ]
}

fn any_vec() -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(any_f64()).prop_map(|a| Vec3::new(a[0], a[1], a[2]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn jaw_planning_never_panics(a in any_vec(), b in any_vec(), hint in any_vec(), k in 0usize..20, aperture in any_f64()) {
        let obj = objects::get("mug").unwrap();
        let mut hand = builtin::get("robotiq-2f-85").unwrap();
        hand.max_aperture = aperture.abs();
        let opts = JawOptions { approach_samples: k, ..JawOptions::default() };
        if let Ok(g) = plan_jaw(&hand, &obj, &a, &b, &hint, &free_space(), &opts) {
            prop_assert!(g.pose.is_finite() && g.width.is_finite() && g.open_width.is_finite());
        }
    }

    #[test]
    fn palm_planning_never_panics(
        ps in prop::collection::vec((any_vec(), any_vec()), 0..6),
        centre in any_vec(), hint in any_vec(), r_max in any_f64(), cone in any_f64(),
    ) {
        let obj = objects::get("ball-40mm").unwrap();
        let mut hand = builtin::get("barrett-bh8").unwrap();
        if let Some(t) = hand.fingertips.as_mut() {
            t.pad_cone_deg = cone * 1000.0;
            if let graspd::hand::description::Workspace::Annulus { r_max: r, .. } = &mut t.fingers[0].workspace {
                *r = r_max;
            }
        }
        let contacts: Vec<SurfacePoint> = ps
            .iter()
            .map(|(p, n)| SurfacePoint { position: *p, normal: *n, face: 0 })
            .collect();
        let opts = PalmOptions { azimuth_samples: 6, ..PalmOptions::default() };
        if let Ok(g) = plan_palm(&hand, &obj, &contacts, &centre, &hint, &free_space(), &opts) {
            prop_assert!(g.pose.is_finite());
            prop_assert!(g.targets.iter().all(|t| t.position.iter().all(|v| v.is_finite())));
        }
    }
}
