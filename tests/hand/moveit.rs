//! The moveit_msgs/Grasp mirror: field names and nesting as in the message, the pose and
//! frame carried through, efforts from the force core, never NaN in the JSON.

use crate::util::hand::free_space;
use graspd::force::Vec3;
use graspd::hand::builtin;
use graspd::hand::jaw::{JawOptions, plan_jaw};
use graspd::hand::moveit::{Grasp, GraspMsgInput};
use graspd::object::builtin as objects;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

fn input(efforts: Vec<f64>, quality: f64) -> GraspMsgInput<'static> {
    GraspMsgInput {
        id: "grasp-0".into(),
        frame_id: "world",
        tcp_frame_id: "robotiq_tcp",
        hand: "robotiq-2f-85",
        open_width: 0.085,
        width: 0.0,
        efforts,
        quality,
        object_id: Some("builtin:box".into()),
    }
}

#[test]
fn a_planned_jaw_grasp_becomes_a_moveit_grasp() {
    let hand = builtin::get("robotiq-2f-85").unwrap();
    let obj = objects::get("box").unwrap();
    let (a, b) = (Vec3::new(0.01, -0.03, 0.0), Vec3::new(0.01, 0.03, 0.0));
    let jaw = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &-Vec3::z(),
        &free_space(),
        &JawOptions::default(),
    )
    .unwrap();
    // The object stands in the planning frame at this pose; the grasp is reported there.
    let object_pose = Isometry3::from_parts(
        Translation3::new(0.5, -0.2, 0.8),
        UnitQuaternion::from_euler_angles(0.1, -0.3, 1.2),
    );
    let mut in_world = jaw;
    in_world.pose = jaw.pose.transformed(&object_pose);
    let msg = Grasp::from_jaw(&in_world, input(vec![12.5, 12.5], 0.73));
    let v = serde_json::to_value(&msg).unwrap();
    for key in [
        "id",
        "pre_grasp_posture",
        "grasp_posture",
        "grasp_pose",
        "grasp_quality",
        "pre_grasp_approach",
        "post_grasp_retreat",
        "post_place_retreat",
        "max_contact_force",
        "allowed_touch_objects",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["grasp_pose"]["header"]["frame_id"], "world");
    let p = &v["grasp_pose"]["pose"];
    let t = in_world.pose.position();
    assert_eq!(p["position"]["x"].as_f64().unwrap(), t.x);
    let q = in_world.pose.quaternion_xyzw();
    assert_eq!(p["orientation"]["w"].as_f64().unwrap(), q[3]);
    assert_eq!(p["orientation"]["x"].as_f64().unwrap(), q[0]);
    // The TCP in the world is the contacts' midpoint moved by the object pose.
    let mid = object_pose * nalgebra::Point3::from((a + b) / 2.0);
    assert!((t - mid.coords).norm() < 1e-12);
    // One pseudo-joint per finger, each pad half the 60 mm opening from the TCP.
    assert_eq!(
        v["grasp_posture"]["points"][0]["positions"],
        serde_json::json!([0.03, 0.03])
    );
    assert_eq!(
        v["grasp_posture"]["points"][0]["effort"],
        serde_json::json!([12.5, 12.5])
    );
    // Pre-grasp: 10 mm clearance a side.
    let open = v["pre_grasp_posture"]["points"][0]["positions"][1]
        .as_f64()
        .unwrap();
    assert!((open - 0.04).abs() < 1e-15, "{open}");
    assert_eq!(
        v["grasp_posture"]["joint_names"],
        serde_json::json!(["robotiq-2f-85/finger_0", "robotiq-2f-85/finger_1"])
    );
    assert!(
        v["pre_grasp_posture"]["points"][0]["effort"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    assert_eq!(v["max_contact_force"].as_f64().unwrap(), 12.5);
    assert_eq!(v["grasp_quality"].as_f64().unwrap(), 0.73);
    assert_eq!(
        v["pre_grasp_approach"]["direction"]["header"]["frame_id"],
        "robotiq_tcp"
    );
    assert_eq!(
        v["pre_grasp_approach"]["direction"]["vector"]["z"]
            .as_f64()
            .unwrap(),
        1.0
    );
    assert_eq!(
        v["post_grasp_retreat"]["direction"]["vector"]["z"]
            .as_f64()
            .unwrap(),
        -1.0
    );
    assert_eq!(
        v["pre_grasp_approach"]["min_distance"].as_f64().unwrap(),
        0.05
    );
    assert_eq!(
        v["pre_grasp_approach"]["desired_distance"]
            .as_f64()
            .unwrap(),
        0.1
    );
    assert_eq!(
        v["allowed_touch_objects"],
        serde_json::json!(["builtin:box"])
    );
    assert_eq!(
        v["grasp_pose"]["header"]["stamp"],
        serde_json::json!({"sec": 0, "nanosec": 0})
    );
    // Round trip.
    let back: Grasp = serde_json::from_value(v).unwrap();
    assert_eq!(back, msg);
}

#[test]
fn non_finite_numbers_never_reach_the_json() {
    let hand = builtin::get("robotiq-2f-85").unwrap();
    let obj = objects::get("box").unwrap();
    let (a, b) = (Vec3::new(0.0, 0.0, -0.02), Vec3::new(0.0, 0.0, 0.02));
    let jaw = plan_jaw(
        &hand,
        &obj,
        &a,
        &b,
        &Vec3::y(),
        &free_space(),
        &JawOptions::default(),
    )
    .unwrap();
    let msg = Grasp::from_jaw(&jaw, input(vec![f64::NAN, 3.0], f64::INFINITY));
    let text = serde_json::to_string(&msg).unwrap();
    assert!(!text.contains("null") && !text.contains("NaN"), "{text}");
    assert_eq!(msg.grasp_quality, 0.0);
    assert_eq!(msg.max_contact_force, 3.0);
    assert_eq!(msg.grasp_posture.points[0].effort, vec![0.0, 3.0]);
}
