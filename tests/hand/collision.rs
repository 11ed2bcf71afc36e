//! The hand's box-mesh test agrees with parry's own composite intersection test (plus
//! containment) on random boxes around the mug and the can: the faster culling never
//! misses an overlap and never invents one.

use crate::util::hand as hand_common;

use graspd::force::Vec3;
use graspd::hand::Pose;
use graspd::hand::collision::{HandBox, Part, Rejection, check_boxes};
use graspd::object::builtin as objects;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use parry3d_f64::math::{Pose as PPose, Rotation as PRot, Vector as PVec};
use parry3d_f64::shape::Cuboid;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn box_test_agrees_with_parry(
        q in prop::array::uniform4(-1.0f64..1.0),
        t in prop::array::uniform3(-0.09f64..0.09),
        h in prop::array::uniform3(0.001f64..0.06),
        which in 0usize..2,
    ) {
        prop_assume!(q.iter().map(|v| v * v).sum::<f64>() > 0.05);
        let obj = objects::get(["mug", "can"][which]).unwrap();
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
        let pose = Pose { iso: Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), r) };
        let b = HandBox { part: Part::Palm, pose, half: Vec3::new(h[0], h[1], h[2]) };
        let ours = check_boxes(&obj, &[b], &[]);
        let rq = r.quaternion();
        let ppose = PPose::from_parts(PVec::new(t[0], t[1], t[2]), PRot::from_xyzw(rq.i, rq.j, rq.k, rq.w));
        let cuboid = Cuboid::new(PVec::new(h[0], h[1], h[2]));
        let theirs = parry3d_f64::query::intersection_test(&ppose, &cuboid, &PPose::IDENTITY, obj.trimesh())
            .unwrap()
            .intersecting
            || hand_common::inside(&obj, &pose.position());
        prop_assert_eq!(ours == Err(Rejection::Collision { part: Part::Palm }), theirs, "{:?}", ours);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The pad sweep (a clip of each nearby triangle) against parry's GJK shape cast of
    /// the same slab along the same stroke: the same first depth, or both overlapping at
    /// the start, or both meeting nothing.
    #[test]
    fn pad_sweep_agrees_with_parrys_shape_cast(
        q in prop::array::uniform4(-1.0f64..1.0),
        t in prop::array::uniform3(-0.09f64..0.09),
        h in prop::array::uniform3(0.001f64..0.03),
        which in 0usize..2,
    ) {
        use graspd::hand::sweep::{FirstTouch, PadFace};
        use parry3d_f64::query::{ShapeCastOptions, ShapeCastStatus, cast_shapes};
        prop_assume!(q.iter().map(|v| v * v).sum::<f64>() > 0.05);
        let obj = objects::get(["mug", "can"][which]).unwrap();
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
        let (inward, across) = (r * Vec3::x(), [r * Vec3::y(), r * Vec3::z()]);
        // Aimed at the object from up to 9 cm away, so that most strokes meet it.
        let start = Vec3::new(t[0], t[1], t[2]) / 3.0 - inward * (0.09 * t[0].abs() / 0.09 + 0.01);
        let stroke = 0.1;
        let face = PadFace { centre: start, inward, across, half: [h[1], h[2]], thickness: 2.0 * h[0] };
        let ours = face.first_touch(obj.trimesh(), stroke);
        let c = start - inward * h[0];
        let rq = r.quaternion();
        let pose = PPose::from_parts(PVec::new(c.x, c.y, c.z), PRot::from_xyzw(rq.i, rq.j, rq.k, rq.w));
        let theirs = cast_shapes(
            &pose,
            PVec::new(inward.x, inward.y, inward.z),
            &Cuboid::new(PVec::new(h[0], h[1], h[2])),
            &PPose::IDENTITY,
            PVec::ZERO,
            obj.trimesh(),
            ShapeCastOptions::with_max_time_of_impact(stroke),
        )
        .unwrap();
        match (ours, theirs) {
            (FirstTouch::AtStart, Some(hit)) => {
                prop_assert_eq!(hit.status, ShapeCastStatus::PenetratingOrWithinTargetDist)
            }
            (FirstTouch::At(depth, point), Some(hit)) => {
                prop_assert!(hit.status != ShapeCastStatus::PenetratingOrWithinTargetDist);
                prop_assert!((depth - hit.time_of_impact).abs() < 1e-9, "{} {}", depth, hit.time_of_impact);
                // The touch lies on the face's rectangle, `depth` along the stroke.
                let local = point - start;
                prop_assert!((local.dot(&inward) - depth).abs() < 1e-9);
                prop_assert!(local.dot(&across[0]).abs() <= h[1] + 1e-9);
                prop_assert!(local.dot(&across[1]).abs() <= h[2] + 1e-9);
            }
            (FirstTouch::Nothing, None) => {}
            (ours, theirs) => prop_assert!(false, "ours {:?}, parry's {:?}", ours, theirs.map(|h| (h.status, h.time_of_impact))),
        }
    }
}
