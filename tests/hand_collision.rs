//! The hand's box-mesh test agrees with parry's own composite intersection test (plus
//! containment) on random boxes around the mug and the can: the faster culling never
//! misses an overlap and never invents one.

mod hand_common;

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
