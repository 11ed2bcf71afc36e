//! Parallel jaw (Robotiq 2F-85): poses from antipodal pairs on the built-in box, can and
//! mug are collision-free by independent checks, open within the aperture and close on
//! their contacts; oversize objects are refused with `aperture`; collisions and keep-outs
//! are caught.

use crate::util::hand as hand_common;

use graspd::force::Vec3;
use graspd::hand::jaw::{ApproachCone, JawOptions, jaw_poses, plan_jaw};
use graspd::hand::{Part, Rejection, builtin};
use graspd::object::{PreparedObject, builtin as objects};
use graspd::search::params::HalfSpace;
use hand_common::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Plans every antipodal pair it finds and checks each accepted pose independently.
/// Returns (accepted, refused) counts.
fn check_object(obj: &PreparedObject, seed: u64, pairs: usize) -> (usize, usize) {
    let hand = builtin::get("builtin:robotiq-2f-85").unwrap();
    let opts = JawOptions::default();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let surface = obj.sample_surface(4000, &mut rng);
    let (verts, _) = obj.mesh();
    let (mut ok, mut refused) = (0, 0);
    for (a, b) in antipodal_pairs(obj, pairs, seed, 10.0) {
        // Approach preferred from above the object (-Z of the object frame).
        let hint = Vec3::new(0.0, 0.0, -1.0);
        let g = match plan_jaw(
            &hand,
            obj,
            &a.position,
            &b.position,
            &hint,
            &free_space(),
            &opts,
        ) {
            Ok(g) => g,
            Err(r) => {
                assert!(
                    matches!(r, Rejection::Collision { .. } | Rejection::Aperture { .. }),
                    "{r:?}"
                );
                if let Rejection::Aperture { width } = r {
                    assert!(width > hand.max_aperture);
                }
                refused += 1;
                continue;
            }
        };
        ok += 1;
        let w = (b.position - a.position).norm();
        assert!((g.width - w).abs() < 1e-12);
        assert!(g.width >= hand.min_aperture && g.width <= hand.max_aperture);
        assert!(g.open_width >= g.width && g.open_width <= hand.max_aperture);
        assert!((g.open_width - (g.width + 0.02).min(hand.max_aperture)).abs() < 1e-15);
        // Frame: X along the pair, Z perpendicular, right-handed.
        let (x, y, z) = (g.pose.closing(), g.pose.lateral(), g.pose.approach());
        assert!((x - (b.position - a.position) / w).norm() < 1e-9);
        assert!(x.dot(&z).abs() < 1e-9 && x.dot(&y).abs() < 1e-9);
        assert!((x.cross(&y) - z).norm() < 1e-9);
        // Contacts sit on the pads: at x = -+w/2, y = z = 0 of the TCP, i.e. between the
        // pads along the closing axis and inside the pad rectangle.
        let (la, lb) = (g.pose.to_local(&a.position), g.pose.to_local(&b.position));
        assert!((la - Vec3::new(-w / 2.0, 0.0, 0.0)).norm() < 1e-9, "{la}");
        assert!((lb - Vec3::new(w / 2.0, 0.0, 0.0)).norm() < 1e-9, "{lb}");
        // Collision-free, independently: grid points of every box outside the mesh, and
        // no surface sample or mesh vertex strictly inside a box.
        for (lo, hi) in jaw_boxes_local(&hand, g.width, g.open_width, opts.pad_gap) {
            for p in grid(&g.pose, &lo, &hi, 6) {
                assert!(!inside(obj, &p), "box point {p} inside {}", obj.name);
            }
            for p in surface.iter().map(|s| &s.position).chain(verts.iter()) {
                assert!(
                    !in_local_box(&g.pose, &lo, &hi, p, 1e-7),
                    "surface point {p} in a box"
                );
            }
        }
    }
    eprintln!("{}: {ok} accepted, {refused} refused", obj.name);
    (ok, refused)
}

#[test]
fn robotiq_on_the_box_is_collision_free_and_within_aperture() {
    let obj = objects::get("box").unwrap();
    let (ok, refused) = check_object(&obj, 1, 60);
    // Across the 40 and 60 mm sides fits; across the 100 mm side must be refused.
    assert!(ok >= 20, "only {ok} accepted ({refused} refused)");
    assert!(refused >= 1, "the 100 mm side should be refused");
}

#[test]
fn robotiq_on_the_can_is_collision_free_and_within_aperture() {
    let obj = objects::get("can").unwrap();
    let (ok, refused) = check_object(&obj, 2, 40);
    assert!(ok >= 15, "only {ok} accepted ({refused} refused)");
}

#[test]
fn robotiq_on_the_mug_is_collision_free_and_within_aperture() {
    let obj = objects::get("mug").unwrap();
    let (ok, refused) = check_object(&obj, 3, 60);
    assert!(ok >= 10, "only {ok} accepted ({refused} refused)");
}

#[test]
fn a_box_120_mm_across_its_narrow_side_is_refused_with_aperture() {
    let obj = box_object([0.2, 0.15, 0.12], "big-box");
    let hand = builtin::get("robotiq-2f-85").unwrap();
    let (a, b) = (Vec3::new(0.0, 0.0, -0.06), Vec3::new(0.0, 0.0, 0.06));
    let r = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &Vec3::x(),
        &free_space(),
        &JawOptions::default(),
    )
    .unwrap_err();
    assert_eq!(r.reason(), "aperture");
    match r {
        Rejection::Aperture { width } => assert!((width - 0.12).abs() < 1e-12),
        other => panic!("{other:?}"),
    }
    // The Franka hand (80 mm) refuses it too, and the 85 mm stroke takes an 84 mm box.
    let franka = builtin::get("franka-hand").unwrap();
    assert!(matches!(
        plan_jaw(
            &franka,
            &obj,
            &a,
            &b,
            &Vec3::x(),
            &free_space(),
            &JawOptions::default()
        ),
        Err(Rejection::Aperture { .. })
    ));
    let small = box_object([0.2, 0.15, 0.084], "84mm");
    let (a, b) = (Vec3::new(0.0, 0.0, -0.042), Vec3::new(0.0, 0.0, 0.042));
    // Approach along the 150 mm side would hit the palm; some other approach is free.
    let g = plan_jaw(
        &hand,
        &small,
        &a,
        &b,
        &Vec3::y(),
        &free_space(),
        &JawOptions::default(),
    );
    assert!(
        g.is_ok() || matches!(g, Err(Rejection::Collision { .. })),
        "{g:?}"
    );
}

#[test]
fn approaching_along_the_long_side_hits_the_palm() {
    // Across the 40 mm (z) faces, approach along x: the box reaches 50 mm towards the
    // palm, whose face is 35 mm behind the TCP. One approach sample: must collide.
    let obj = objects::get("box").unwrap();
    let hand = builtin::get("robotiq-2f-85").unwrap();
    let (a, b) = (Vec3::new(0.0, 0.0, -0.02), Vec3::new(0.0, 0.0, 0.02));
    let one = JawOptions {
        approach_samples: 1,
        ..JawOptions::default()
    };
    let r = plan_jaw(&hand, &obj, &a, &b, &Vec3::x(), &free_space(), &one).unwrap_err();
    assert_eq!(r, Rejection::Collision { part: Part::Palm });
    // Approach along y (30 mm half-size < 35 mm) fits.
    let g = plan_jaw(&hand, &obj, &a, &b, &Vec3::y(), &free_space(), &one).unwrap();
    assert!((g.pose.approach() - Vec3::y()).norm() < 1e-12);
    // With all 12 samples from the x hint, the planner finds the y approach (+-90 deg).
    let g = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &Vec3::x(),
        &free_space(),
        &JawOptions::default(),
    )
    .unwrap();
    assert!(g.pose.approach().y.abs() > 0.99, "{}", g.pose.approach());
}

#[test]
fn a_table_keep_out_forces_an_approach_from_above() {
    let obj = objects::get("box").unwrap();
    let hand = builtin::get("robotiq-2f-85").unwrap();
    // Across the 60 mm (y) faces, the box standing on a table at z = -20 mm.
    let (a, b) = (Vec3::new(0.0, -0.03, 0.0), Vec3::new(0.0, 0.03, 0.0));
    let table = HalfSpace {
        point: Vec3::new(0.0, 0.0, -0.02),
        normal: Vec3::z(),
    };
    let one = JawOptions {
        approach_samples: 1,
        ..JawOptions::default()
    };
    // From below: through the table.
    let r = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &Vec3::z(),
        &graspd::hand::Surroundings::keep_out(&[table]),
        &one,
    )
    .unwrap_err();
    assert!(matches!(r, Rejection::KeepOut { plane: 0, .. }), "{r:?}");
    assert_eq!(r.reason(), "keep_out");
    let g = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &Vec3::z(),
        &graspd::hand::Surroundings::keep_out(&[table]),
        &JawOptions::default(),
    )
    .unwrap();
    assert!(g.pose.approach().z < -0.99, "{}", g.pose.approach());
    for (lo, hi) in jaw_boxes_local(&hand, g.width, g.open_width, 1e-4) {
        for p in grid(&g.pose, &lo, &hi, 2) {
            assert!(p.z > -0.02, "{p} below the table");
        }
    }
}

#[test]
fn approach_samples_are_perpendicular_distinct_and_nearest_the_hint_first() {
    let (a, b) = (Vec3::new(0.01, 0.02, 0.0), Vec3::new(0.05, -0.01, 0.03));
    let hint = Vec3::new(0.2, 0.1, -1.0);
    let poses = jaw_poses(&a, &b, &hint, 12).unwrap();
    assert_eq!(poses.len(), 12);
    let x = (b - a).normalize();
    let h = (hint - x * x.dot(&hint)).normalize();
    let mut last = 2.0;
    for (j, p) in poses.iter().enumerate() {
        assert!((p.position() - (a + b) / 2.0).norm() < 1e-15);
        assert!(p.approach().dot(&x).abs() < 1e-12);
        // Non-increasing alignment with the hint: 0, +30, -30, +60, ...
        let c = p.approach().dot(&h);
        assert!(c <= last + 1e-12, "sample {j}");
        last = c;
        for q in &poses[..j] {
            assert!((q.approach() - p.approach()).norm() > 0.1);
        }
    }
    assert!((poses[0].approach() - h).norm() < 1e-12);
    assert!(jaw_poses(&a, &a, &hint, 4).is_none());
    assert!(jaw_poses(&a, &Vec3::new(f64::NAN, 0.0, 0.0), &hint, 4).is_none());
}

#[test]
fn approaches_outside_the_cone_are_never_taken() {
    let obj = objects::get("box").unwrap();
    let hand = builtin::get("robotiq-2f-85").unwrap();
    // Across the 60 mm (y) faces; allowed: within 20 degrees of straight down.
    let (a, b) = (Vec3::new(0.0, -0.03, 0.0), Vec3::new(0.0, 0.03, 0.0));
    let down = ApproachCone {
        axis: -Vec3::z(),
        half_angle_deg: 20.0,
    };
    let opts = JawOptions {
        approach_cone: Some(down),
        ..JawOptions::default()
    };
    // Even with the hint sideways, the taken approach is inside the cone.
    let g = plan_jaw(&hand, &obj, &a, &b, &Vec3::x(), &free_space(), &opts).unwrap();
    assert!(g.pose.approach().dot(&-Vec3::z()) >= 20f64.to_radians().cos() - 1e-12);
    // A cone around the closing axis holds no approach (all are perpendicular to it).
    let along = ApproachCone {
        axis: Vec3::y(),
        half_angle_deg: 45.0,
    };
    let opts = JawOptions {
        approach_cone: Some(along),
        ..JawOptions::default()
    };
    let r = plan_jaw(&hand, &obj, &a, &b, &Vec3::x(), &free_space(), &opts).unwrap_err();
    assert_eq!(r.reason(), "approach");
    // A cone whose only approaches collide reports the collision: across the 40 mm
    // faces, approaching along the 100 mm side.
    let (a, b) = (Vec3::new(0.0, 0.0, -0.02), Vec3::new(0.0, 0.0, 0.02));
    let side = ApproachCone {
        axis: Vec3::x(),
        half_angle_deg: 10.0,
    };
    let opts = JawOptions {
        approach_cone: Some(side),
        ..JawOptions::default()
    };
    let r = plan_jaw(&hand, &obj, &a, &b, &Vec3::x(), &free_space(), &opts).unwrap_err();
    assert_eq!(r.reason(), "collision");
}

/// Two boxes in one mesh, `(min, max)` corners each.
fn two_boxes(boxes: [([f64; 3], [f64; 3]); 2]) -> std::sync::Arc<PreparedObject> {
    let (v, f) = crate::util::object::boxes(&boxes);
    let obj = crate::util::object::obj(&v, &f);
    std::sync::Arc::new(
        graspd::object::load_mesh(
            &obj,
            graspd::object::MeshFormat::Obj,
            graspd::object::Units::M,
            &graspd::object::Limits::default(),
            "two-boxes",
        )
        .unwrap(),
    )
}

#[test]
fn the_closing_stroke_is_checked_too() {
    // A 30 mm block with a wall 11.5 mm beside it. At the grasp the finger (10 mm
    // thick, here 0.1 mm off the contact) ends at x = 25.1 mm, short of the wall at
    // 26.5 mm; opened 10 mm wider a side before closing, it would reach 35.1 mm, into the wall.
    let hand = builtin::get("robotiq-2f-85").unwrap();
    let obj = two_boxes([
        ([-0.015, -0.05, -0.01], [0.015, 0.05, 0.01]),
        ([0.0265, -0.05, -0.01], [0.03, 0.05, 0.01]),
    ]);
    let (a, b) = (Vec3::new(-0.015, 0.0, 0.0), Vec3::new(0.015, 0.0, 0.0));
    let one = |open_clearance| JawOptions {
        open_clearance,
        approach_samples: 1,
        pad_gap: 1e-4,
        ..JawOptions::default()
    };
    let g = plan_jaw(&hand, &obj, &a, &b, &-Vec3::z(), &free_space(), &one(None)).unwrap();
    assert_eq!(g.open_width, g.width);
    let r = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &-Vec3::z(),
        &free_space(),
        &one(Some(0.01)),
    )
    .unwrap_err();
    assert_eq!(
        r,
        Rejection::Collision {
            part: Part::Finger(1)
        }
    );
    // 1 mm of clearance fits.
    let g = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &-Vec3::z(),
        &free_space(),
        &one(Some(0.001)),
    )
    .unwrap();
    assert!((g.open_width - 0.032).abs() < 1e-15);
}
