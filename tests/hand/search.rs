//! Searches with a hand model: every returned pose checked from the JSON alone, against
//! hand boxes rebuilt here and an inside test of our own; the aperture refusal; frames;
//! determinism; multi-finger hands' fingertip targets and efforts.

use crate::util::hand as hand_common;
mod quality;
use crate::util::search as search_common;

use graspd::force::Vec3;
use graspd::hand::palm::in_workspace;
use graspd::hand::{HandDescription, Pose, builtin as hands};
use graspd::object::PreparedObject;
use hand_common::{box_object, grid, in_local_box, inside, jaw_boxes_local};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use search_common::{
    assert_physically_valid, assert_physically_valid_within, builtins, search, search_on,
};
use serde_json::{Value, json};

fn v3(v: &Value) -> Vec3 {
    Vec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

/// The pose of a grasp, read back from its position and quaternion.
fn pose_of(g: &Value) -> Pose {
    let p = &g["pose"];
    let q = &p["quaternion"];
    let (x, y, z, w) = (
        q[0].as_f64().unwrap(),
        q[1].as_f64().unwrap(),
        q[2].as_f64().unwrap(),
        q[3].as_f64().unwrap(),
    );
    Pose {
        iso: Isometry3::from_parts(
            Translation3::from(v3(&p["position"])),
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
        ),
    }
}

fn robotiq_request(object: &str, cone: Option<(Vec3, f64)>) -> Value {
    let mut r = json!({
        "object": object,
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 3000, "top_k": 5, "seed": 3},
    });
    if let Some((axis, half)) = cone {
        r["filters"] =
            json!({"approach_cone": {"axis": [axis.x, axis.y, axis.z], "half_angle_deg": half}});
    }
    r
}

/// Checks every grasp of a Robotiq answer on `obj`: collision-free against boxes rebuilt
/// from the description, width inside the aperture, contacts on the pads, approach in
/// the cone, and the physics (equilibrium, true cones). Returns the grasp count.
fn check_robotiq(obj: &PreparedObject, answer: &Value, cone: Option<(Vec3, f64)>) -> usize {
    let hand = hands::get("builtin:robotiq-2f-85").unwrap();
    let surface = obj.sample_surface(
        3000,
        &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9),
    );
    let (verts, _) = obj.mesh();
    let grasps = answer["grasps"].as_array().unwrap();
    for g in grasps {
        let pose = pose_of(g);
        let width = g["width"].as_f64().unwrap();
        let open = g["open_width"].as_f64().unwrap();
        assert!(
            width >= hand.min_aperture && width <= hand.max_aperture,
            "{width}"
        );
        assert!(open >= width && open <= hand.max_aperture);
        // The matrix, axes and quaternion agree.
        let m = &g["pose"]["matrix"];
        let approach = v3(&g["approach"]);
        let closing = v3(&g["closing"]);
        for k in 0..3 {
            assert!((m[k][2].as_f64().unwrap() - approach[k]).abs() < 1e-12);
            assert!((m[k][0].as_f64().unwrap() - closing[k]).abs() < 1e-12);
        }
        assert!((pose.approach() - approach).norm() < 1e-12);
        // Contacts where the fingers close: on the pad planes x = -+width/2, inside the pads.
        let contacts = g["contacts"].as_array().unwrap();
        assert_eq!(contacts.len(), 2);
        for (i, c) in contacts.iter().enumerate() {
            let q = pose.to_local(&v3(&c["position"]));
            let side = if i == 0 { -1.0 } else { 1.0 };
            assert!(
                (q.x - side * width / 2.0).abs() < 1e-9,
                "contact {i} at {q}"
            );
            assert!(q.y.abs() <= hand.finger_width / 2.0 + 1e-9, "{q}");
            assert!(q.z.abs() <= hand.pad_length / 2.0 + 1e-9, "{q}");
        }
        if let Some((axis, half)) = cone {
            let angle = approach.angle(&axis.normalize()).to_degrees();
            assert!(
                angle <= half + 1e-9,
                "approach {angle} deg off the cone axis"
            );
        }
        // Collision-free, independently of graspd::hand::collision.
        // The finger boxes start the pads' compliance outside the contacts, as the hand defines.
        let gap = graspd::hand::JawOptions::default().pad_gap;
        for (lo, hi) in jaw_boxes_local(&hand, width, open, gap) {
            for p in grid(&pose, &lo, &hi, 5) {
                assert!(!inside(obj, &p), "box point {p} inside {}", obj.name);
            }
            for p in surface.iter().map(|s| &s.position).chain(verts.iter()) {
                assert!(
                    !in_local_box(&pose, &lo, &hi, p, 1e-7),
                    "surface point {p} in a box"
                );
            }
        }
        // Efforts are the force core's finger forces.
        let efforts = g["efforts"].as_array().unwrap();
        for (c, e) in contacts.iter().zip(efforts) {
            assert!((v3(&c["force"]).norm() - e.as_f64().unwrap()).abs() < 1e-12);
        }
        assert_eq!(
            g["moveit"]["grasp_pose"]["header"]["frame_id"],
            answer["pose_frame"]["frame_id"]
        );
    }
    grasps.len()
}

fn answer_json(request: &Value) -> Value {
    serde_json::to_value(search(request).unwrap()).unwrap()
}

#[test]
fn robotiq_on_box_can_and_mug_returns_collision_free_poses_in_the_cone() {
    let from_above = Some((-Vec3::z(), 60.0));
    for name in ["box", "can", "mug"] {
        let obj = builtins(&format!("builtin:{name}")).unwrap();
        let mut request = robotiq_request(&format!("builtin:{name}"), from_above);
        if name == "mug" {
            // Two point contacts resist no moment about their line, so under gravity
            // that line must cross the vertical through the centre of mass, which the
            // handle moves off the mug's axis: few chords qualify, so look harder.
            request["search"]["candidates"] = json!(5000);
        }
        let response = search(&request).unwrap();
        assert_physically_valid_within(&response, 0.5, graspd::force::RESIDUAL_TOL);
        let answer = serde_json::to_value(&response).unwrap();
        let n = check_robotiq(&obj, &answer, from_above);
        assert!(n >= 1, "{name}: no grasp; hint {}", answer["hint"]);
        // Without the cone, the same checks hold.
        request["filters"] = json!({});
        let free = answer_json(&request);
        check_robotiq(&obj, &free, None);
        assert_eq!(answer["pose_frame"]["frame_id"], "object");
        assert_eq!(answer["pose_frame"]["axes"]["approach"], "+z");
    }
    // Under gravity every mug pose that is returned still passes the same checks.
    let mug = builtins("builtin:mug").unwrap();
    check_robotiq(
        &mug,
        &answer_json(&robotiq_request("builtin:mug", None)),
        None,
    );
}

#[test]
fn a_box_120_mm_across_its_narrow_side_is_refused_for_its_aperture() {
    let obj = box_object([0.2, 0.15, 0.12], "wide box");
    let request = json!({
        "object": "wide",
        "load": {"mass": 1.0},
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 2000},
    });
    let answer = serde_json::to_value(search_on(obj, &request).unwrap()).unwrap();
    assert!(answer["grasps"].as_array().unwrap().is_empty());
    let rejected = &answer["stats"]["rejected"];
    assert!(rejected["aperture"].as_u64().unwrap() > 0);
    assert_eq!(rejected["collision"], 0);
    let hint = answer["hint"].as_str().unwrap();
    assert!(hint.contains("aperture removed"), "{hint}");
    assert!(hint.contains("0.085"), "{hint}");
}

#[test]
fn the_same_request_and_seed_give_the_same_answer_on_any_thread_count() {
    let request = robotiq_request("builtin:mug", Some((-Vec3::z(), 70.0)));
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut v = pool.install(|| answer_json(&request));
        v["stats"]["elapsed_ms"] = json!(0);
        serde_json::to_string(&v).unwrap()
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn filters_workspace_min_score_and_pose_nms_are_enforced() {
    let base = robotiq_request("builtin:can", None);
    let all = answer_json(&base);
    let best = all["grasps"][0]["score"].as_f64().unwrap();
    // A workspace box holding only the upper half of the can.
    let mut boxed = base.clone();
    boxed["filters"] = json!({
        "workspace": {"min": [-1, -1, 0.0], "max": [1, 1, 1]},
        "min_score": best * 0.9,
        "pose_nms": {"translation": 0.02, "rotation_deg": 30},
    });
    let filtered = answer_json(&boxed);
    let grasps = filtered["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty());
    let poses: Vec<Pose> = grasps.iter().map(pose_of).collect();
    for (g, p) in grasps.iter().zip(&poses) {
        assert!(p.position().z >= 0.0);
        assert!(g["score"].as_f64().unwrap() >= best * 0.9);
    }
    for i in 0..poses.len() {
        for j in 0..i {
            let (dt, dr) = graspd::hand::suppress::pose_distance(&poses[i], &poses[j], true);
            assert!(
                dt > 0.02 || dr > 30.0,
                "grasps {j} and {i} within the NMS thresholds"
            );
        }
    }
    let rejected = &filtered["stats"]["rejected"];
    assert!(rejected["workspace"].as_u64().unwrap() + rejected["min_score"].as_u64().unwrap() > 0);
}

#[test]
fn multi_finger_hands_give_fingertip_targets_in_their_workspaces() {
    for (hand_name, object) in [
        ("barrett-bh8", "ball-40mm"),
        ("barrett-bh8", "can"),
        ("allegro", "ball-40mm"),
        ("allegro", "can"),
    ] {
        let hand: HandDescription = hands::get(hand_name).unwrap();
        // The Allegro's three finger workspaces are side by side, 55 mm wide each: on
        // the 40 mm ball all four fingers cannot reach at once, three (with the thumb) can.
        let request = json!({
            "object": format!("builtin:{object}"),
            "hand": {"gripper": format!("builtin:{hand_name}"), "fingers": {"min": 3, "max": hand.finger_count()}},
            "search": {"candidates": 2000, "top_k": 3, "seed": 5},
        });
        let response = search(&request).unwrap();
        assert_physically_valid(&response, hand.mu);
        let answer = serde_json::to_value(&response).unwrap();
        let grasps = answer["grasps"].as_array().unwrap();
        assert!(
            !grasps.is_empty(),
            "{hand_name} on {object}: {}",
            answer["hint"]
        );
        let fingers = &hand.fingertips.as_ref().unwrap().fingers;
        for g in grasps {
            let pose = pose_of(g);
            let contacts = g["contacts"].as_array().unwrap();
            let tips = g["fingertips"].as_array().unwrap();
            assert_eq!(tips.len(), contacts.len());
            let mut used = vec![false; fingers.len()];
            for t in tips {
                let f = t["finger"].as_u64().unwrap() as usize;
                assert!(!used[f], "finger {f} used twice");
                used[f] = true;
                let c = &contacts[t["contact"].as_u64().unwrap() as usize];
                // The target is the contact, in the palm frame, inside that finger's workspace.
                let in_palm = pose.to_local(&v3(&c["position"]));
                assert!((in_palm - v3(&t["position_in_palm"])).norm() < 1e-9);
                assert!(
                    in_workspace(&fingers[f].workspace, &in_palm),
                    "{hand_name}: {in_palm}"
                );
                // Its effort is the force core's force on that contact.
                let e = t["effort"].as_f64().unwrap();
                assert!((v3(&c["force"]).norm() - e).abs() < 1e-12);
                assert_eq!(g["efforts"][f].as_f64().unwrap(), e);
            }
        }
    }
}

#[test]
fn pose_filters_need_a_hand_and_bad_frames_are_named() {
    let cases = [
        (
            json!({"object": "builtin:box", "filters": {"approach_cone": {"axis": [0, 0, -1], "half_angle_deg": 30}}}),
            "/filters/approach_cone",
        ),
        (
            json!({"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
                   "object_pose": {"frame_id": "world", "position": [0, 0, 0], "quaternion": [0, 0, 0, 2]}}),
            "/object_pose/quaternion",
        ),
        (
            json!({"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85", "fingers": 3}}),
            "/hand/fingers",
        ),
        (
            json!({"object": "builtin:box", "hand": {"gripper": "builtin:no-such-hand"}}),
            "/hand/gripper",
        ),
        (
            json!({"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
                   "filters": {"approach_cone": {"axis": [0, 0, 0], "half_angle_deg": 30}}}),
            "/filters/approach_cone/axis",
        ),
        (
            json!({"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
                   "filters": {"workspace": {"min": [0, 0, 1], "max": [1, 1, 0]}}}),
            "/filters/workspace/min/2",
        ),
    ];
    for (request, pointer) in cases {
        let e = search(&request).unwrap_err();
        assert_eq!(e.pointer, pointer, "{}", e.message);
    }
    // An inline description's own errors are named under /hand/gripper.
    let mut inline = serde_json::to_value(hands::get("robotiq-2f-85").unwrap()).unwrap();
    inline["max_aperture"] = json!(-0.1);
    let e = search(&json!({"object": "builtin:box", "hand": {"gripper": inline}})).unwrap_err();
    assert_eq!(e.pointer, "/hand/gripper/max_aperture", "{}", e.message);
}

#[test]
fn an_inline_hand_gives_the_same_answer_as_the_builtin_it_copies() {
    let inline = serde_json::to_value(hands::get("robotiq-2f-85").unwrap()).unwrap();
    let by_name = robotiq_request("builtin:box", None);
    let mut by_value = by_name.clone();
    by_value["hand"]["gripper"] = inline;
    let mut a = answer_json(&by_name);
    let mut b = answer_json(&by_value);
    a["stats"]["elapsed_ms"] = json!(0);
    b["stats"]["elapsed_ms"] = json!(0);
    assert_eq!(a, b);
}

mod frames {
    use super::*;
    use proptest::prelude::*;

    /// The same JSON but for numbers, which may differ by `tol` times their size (at
    /// least 1).
    fn close_json(a: &Value, b: &Value, tol: f64) -> bool {
        match (a, b) {
            (Value::Number(x), Value::Number(y)) => {
                let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
                (x - y).abs() <= tol * x.abs().max(y.abs()).max(1.0)
            }
            (Value::Array(x), Value::Array(y)) => {
                x.len() == y.len() && x.iter().zip(y).all(|(p, q)| close_json(p, q, tol))
            }
            (Value::Object(x), Value::Object(y)) => {
                x.len() == y.len()
                    && x.iter().all(|(k, v)| {
                        // The SOCP's forces are as exact as its interior-point tolerance.
                        let tol = if k == "optimal_force" {
                            tol.max(1e-6)
                        } else {
                            tol
                        };
                        y.get(k).is_some_and(|w| close_json(v, w, tol))
                    })
            }
            _ => a == b,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

        /// Placing the object at `T` in a planning frame (and turning the approach cone,
        /// given in that frame, with it) moves every returned pose by exactly `T`.
        #[test]
        fn object_pose_moves_every_pose_by_exactly_that_pose(
            t in prop::array::uniform3(-2.0f64..2.0),
            axis in prop::array::uniform3(-1.0f64..1.0),
            angle in 0.0f64..3.1,
        ) {
            let axis = Vec3::from(axis);
            prop_assume!(axis.norm() > 0.1);
            let rotation = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let object_pose = Isometry3::from_parts(Translation3::from(Vec3::from(t)), rotation);
            let cone = -Vec3::z();
            let mut plain = robotiq_request("builtin:box", Some((cone, 70.0)));
            plain["search"]["candidates"] = json!(600);
            let base = answer_json(&plain);
            let mut placed = plain.clone();
            let q = rotation.quaternion();
            placed["object_pose"] = json!({"frame_id": "world", "position": t, "quaternion": [q.i, q.j, q.k, q.w]});
            let turned = rotation * cone;
            placed["filters"]["approach_cone"]["axis"] = json!([turned.x, turned.y, turned.z]);
            let moved = answer_json(&placed);
            let (a, b) = (base["grasps"].as_array().unwrap(), moved["grasps"].as_array().unwrap());
            prop_assert!(!a.is_empty());
            prop_assert_eq!(a.len(), b.len());
            for (ga, gb) in a.iter().zip(b) {
                // Same contacts (the physics stays in the object frame), to round-off: a
                // jaw's contacts are where its pads close at the pose as read back in the
                // planning frame, which moves them by an ulp or two ...
                prop_assert!(close_json(&ga["contacts"], &gb["contacts"], 1e-12), "{} vs {}", ga["contacts"], gb["contacts"]);
                // ... and the pose moved by exactly the object pose.
                let expected = object_pose * pose_of(ga).iso;
                let got = pose_of(gb).iso;
                prop_assert!((expected.translation.vector - got.translation.vector).norm() < 1e-12);
                prop_assert!(expected.rotation.angle_to(&got.rotation) < 1e-9);
                prop_assert!((rotation * v3(&ga["approach"]) - v3(&gb["approach"])).norm() < 1e-12);
                prop_assert_eq!(&gb["moveit"]["grasp_pose"]["header"]["frame_id"], "world");
            }
            prop_assert_eq!(&moved["pose_frame"]["frame_id"], "world");
        }
    }
}

/// A hand read from its URDF: each grasp also gives the pose of the URDF's base link
/// (the flange), which composed with the TCP offset is the grasp pose. The fixture puts
/// the TCP 0.16 m along the flange's Z, turned 45 degrees about it.
#[test]
fn a_urdf_hand_answers_its_flange_pose_too() {
    let mut hand = serde_json::to_value(hands::get("robotiq-2f-85").unwrap()).unwrap();
    hand["name"] = json!("urdf-jaw");
    hand["urdf"] = json!({"xml": include_str!("../fixtures/hand_parallel_jaw.urdf"),
                          "base_link": "flange", "tcp_link": "tcp"});
    let mut request = robotiq_request("builtin:box", None);
    request["hand"]["gripper"] = hand;
    let answer = answer_json(&request);
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{}", answer["hint"]);
    let tcp_in_flange = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.16),
        UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_4),
    );
    for g in grasps {
        let base = &g["base_pose"];
        assert_eq!(base["link"], "flange");
        let flange = pose_of(&json!({"pose": base})).iso;
        let composed = flange * tcp_in_flange;
        let tcp = pose_of(g).iso;
        assert!((composed.translation.vector - tcp.translation.vector).norm() < 1e-12);
        assert!(composed.rotation.angle_to(&tcp.rotation) < 1e-9);
    }
}
