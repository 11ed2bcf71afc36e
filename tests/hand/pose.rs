//! Poses: quaternion, matrix and axes agree; poses transform exactly under a rigid
//! motion of the object (contacts, hint and mesh moved by T give T * pose), for the
//! approach samples, a planned parallel-jaw grasp and a planned Barrett grasp.

use crate::util::hand as hand_common;
use crate::util::hand::free_space;

use graspd::force::Vec3;
use graspd::hand::jaw::{JawOptions, jaw_poses, plan_jaw};
use graspd::hand::palm::{PalmOptions, plan_palm};
use graspd::hand::{Pose, builtin};
use graspd::object::{PreparedObject, SurfacePoint, builtin as objects};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use proptest::prelude::*;

fn rigid() -> impl Strategy<Value = Isometry3<f64>> {
    (
        prop::array::uniform4(-1.0f64..1.0),
        prop::array::uniform3(-0.5f64..0.5),
    )
        .prop_filter("quaternion too short", |(q, _)| {
            q.iter().map(|v| v * v).sum::<f64>() > 0.05
        })
        .prop_map(|(q, t)| {
            let r = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
            Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), r)
        })
}

fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
    prop::array::uniform3(-r..r).prop_map(|a| Vec3::new(a[0], a[1], a[2]))
}

/// The largest entry difference of the two 4x4 matrices.
fn gap(a: &Pose, b: &Pose) -> f64 {
    let (ma, mb) = (a.matrix(), b.matrix());
    (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .map(|(r, c)| (ma[r][c] - mb[r][c]).abs())
        .fold(0.0, f64::max)
}

fn moved(t: &Isometry3<f64>, p: &SurfacePoint) -> SurfacePoint {
    SurfacePoint {
        position: (t * nalgebra::Point3::from(p.position)).coords,
        normal: t.rotation * p.normal,
        face: p.face,
    }
}

/// `obj`'s mesh moved by `t`, prepared afresh.
fn moved_object(obj: &PreparedObject, t: &Isometry3<f64>) -> PreparedObject {
    let (v, f) = obj.mesh();
    let v = v
        .iter()
        .map(|p| {
            let q = t * nalgebra::Point3::from(*p);
            [q.x, q.y, q.z]
        })
        .collect();
    graspd::object::load_triangles(
        v,
        f.to_vec(),
        graspd::object::Units::M,
        &graspd::object::Limits::default(),
        "moved",
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn quaternion_matrix_and_axes_agree(t in rigid(), p in vec3(1.0)) {
        let pose = Pose { iso: t };
        let [x, y, z, w] = pose.quaternion_xyzw();
        prop_assert!(((x * x + y * y + z * z + w * w) - 1.0).abs() < 1e-12);
        prop_assert!(w >= 0.0);
        // The rotation matrix of (x, y, z, w), written out independently.
        let r = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ];
        let m = pose.matrix();
        for i in 0..3 {
            for j in 0..3 {
                prop_assert!((m[i][j] - r[i][j]).abs() < 1e-12);
            }
            prop_assert!((m[i][3] - pose.position()[i]).abs() < 1e-15);
            prop_assert!((m[i][0] - pose.closing()[i]).abs() < 1e-12);
            prop_assert!((m[i][1] - pose.lateral()[i]).abs() < 1e-12);
            prop_assert!((m[i][2] - pose.approach()[i]).abs() < 1e-12);
        }
        prop_assert_eq!(m[3], [0.0, 0.0, 0.0, 1.0]);
        prop_assert!((pose.closing().cross(&pose.lateral()) - pose.approach()).norm() < 1e-12);
        prop_assert!((pose.to_local(&pose.to_parent(&p)) - p).norm() < 1e-12);
        // from_xz rebuilds the same pose from its own X and Z axes.
        let again = Pose::from_xz(pose.position(), pose.closing(), pose.approach());
        prop_assert!(gap(&again, &pose) < 1e-12);
    }

    #[test]
    fn approach_samples_move_with_the_object(
        t in rigid(), a in vec3(0.1), b in vec3(0.1), hint in vec3(1.0), k in 1usize..16,
    ) {
        let x = b - a;
        prop_assume!(x.norm() > 1e-3 && hint.cross(&x.normalize()).norm() > 0.05);
        let base = jaw_poses(&a, &b, &hint, k).unwrap();
        let ta = (t * nalgebra::Point3::from(a)).coords;
        let tb = (t * nalgebra::Point3::from(b)).coords;
        let after = jaw_poses(&ta, &tb, &(t.rotation * hint), k).unwrap();
        prop_assert_eq!(base.len(), after.len());
        for (p, q) in base.iter().zip(&after) {
            prop_assert!(gap(&p.transformed(&t), q) < 1e-12, "gap {}", gap(&p.transformed(&t), q));
        }
    }
}

proptest! {
    // Each case prepares a moved mesh: fewer cases.
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn planned_grasps_move_with_the_object(t in rigid(), seed in 0u64..1000) {
        let can = objects::get("can").unwrap();
        let moved_can = moved_object(&can, &t);
        // A level hint: the first sample across a side pair is then level, where the
        // 33 mm can clears the palm (35 mm behind the TCP); a steep one may not fit.
        let hint = Vec3::new(1.0, 0.5, 0.0);
        let th = t.rotation * hint;
        // Parallel jaw on an antipodal pair.
        let robotiq = builtin::get("robotiq-2f-85").unwrap();
        let opts = JawOptions::default();
        let mut planned = 0;
        for (a, b) in hand_common::antipodal_pairs(&can, 6, seed, 5.0) {
            let (ma, mb) = (moved(&t, &a), moved(&t, &b));
            let base = plan_jaw(&robotiq, &can, &a.position, &b.position, &hint, &free_space(), &opts);
            let after = plan_jaw(&robotiq, &moved_can, &ma.position, &mb.position, &th, &free_space(), &opts);
            match (base, after) {
                (Ok(p), Ok(q)) => {
                    planned += 1;
                    prop_assert_eq!(p.approach_index, q.approach_index);
                    prop_assert!((p.width - q.width).abs() < 1e-12);
                    prop_assert!(gap(&p.pose.transformed(&t), &q.pose) < 1e-9);
                }
                (Err(e), Err(f)) => prop_assert_eq!(e.reason(), f.reason()),
                (p, q) => prop_assert!(false, "{:?} vs {:?}", p, q),
            }
        }
        prop_assert!(planned >= 1, "no pair planned: the check is vacuous");
        // Barrett on three contacts around the can at mid-height.
        let barrett = builtin::get("barrett-bh8").unwrap();
        let contacts: Vec<SurfacePoint> = (0..3)
            .map(|i| {
                let a = std::f64::consts::TAU * (i as f64 / 3.0 + seed as f64 / 1000.0);
                can.project(&Vec3::new(0.05 * a.cos(), 0.05 * a.sin(), 0.01))
            })
            .collect();
        let mc: Vec<SurfacePoint> = contacts.iter().map(|c| moved(&t, c)).collect();
        let centre = Vec3::zeros();
        let tc = t.translation.vector;
        let phint = Vec3::new(0.0, 0.0, -1.0);
        let base = plan_palm(&barrett, &can, &contacts, &centre, &phint, &free_space(), &PalmOptions::default());
        let after = plan_palm(&barrett, &moved_can, &mc, &tc, &(t.rotation * phint), &free_space(), &PalmOptions::default());
        let (p, q) = (base.unwrap(), after.unwrap());
        prop_assert!(gap(&p.pose.transformed(&t), &q.pose) < 1e-9);
        for (u, v) in p.targets.iter().zip(&q.targets) {
            prop_assert_eq!((u.finger, u.contact), (v.finger, v.contact));
            prop_assert!((u.position - v.position).norm() < 1e-9);
        }
    }
}

#[test]
fn suppression_keeps_the_best_of_near_poses_and_knows_the_jaw_symmetry() {
    use graspd::hand::suppress::{pose_distance, suppress};
    let at = |x: f64, turn_deg: f64| Pose {
        iso: Isometry3::from_parts(
            Translation3::new(x, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vec3::z_axis(), turn_deg.to_radians()),
        ),
    };
    let (dt, dr) = pose_distance(&at(0.0, 0.0), &at(0.003, 30.0), false);
    assert!((dt - 0.003).abs() < 1e-15 && (dr - 30.0).abs() < 1e-9);
    // Half a turn about the approach axis: different frames, the same jaw grasp.
    assert!((pose_distance(&at(0.0, 0.0), &at(0.0, 180.0), false).1 - 180.0).abs() < 1e-9);
    assert!(pose_distance(&at(0.0, 0.0), &at(0.0, 180.0), true).1 < 1e-9);
    assert!((pose_distance(&at(0.0, 0.0), &at(0.0, 170.0), true).1 - 10.0).abs() < 1e-9);
    let poses = [
        at(0.0, 0.0),
        at(0.004, 10.0),
        at(0.02, 0.0),
        at(0.001, 90.0),
        at(0.0, 180.0),
    ];
    assert_eq!(suppress(&poses, 0.005, 15.0, false), vec![0, 2, 3, 4]);
    assert_eq!(suppress(&poses, 0.005, 15.0, true), vec![0, 2, 3]);
    assert_eq!(suppress(&poses, 0.0, 0.0, false), vec![0, 1, 2, 3, 4]);
}
