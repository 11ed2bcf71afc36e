//! `POST /v1/evaluate` with a hand and poses: each status from a pose built to earn
//! it, checked through the same service call the HTTP handler and the CLI make; poses
//! the search returned check out the same way.

use graspd::service::{self, Form, Limits, Service, evaluate_plan};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};

/// The answer, or the offending field's pointer and the message.
fn evaluate(request: &Value) -> Result<Value, (String, String)> {
    let named = |e: service::Error| match e {
        service::Error::Request(w) => (w.pointer, w.message),
        other => (String::new(), other.to_string()),
    };
    let backend = Service::open(None, Limits::default()).map_err(named)?;
    let job = evaluate_plan(&backend, request.to_string().as_bytes()).map_err(named)?;
    let bytes = job.run(Form::Json).map_err(named)?.json;
    Ok(serde_json::from_slice(&bytes).unwrap())
}

/// A TCP pose `{position, quaternion}` with closing axis `x` and approach `z`.
fn tcp(position: [f64; 3], x: Vector3<f64>, z: Vector3<f64>) -> Value {
    let y = z.cross(&x);
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[x, y, z]));
    json!({"position": position, "quaternion": [q.i, q.j, q.k, q.w]})
}

fn jaw_request(poses: Vec<Value>) -> Value {
    json!({"object": "builtin:box", "hand": "builtin:robotiq-2f-85", "poses": poses})
}

#[test]
fn each_status_of_a_jaw_pose_on_the_box() {
    let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
    let across = tcp([0.0, 0.0, 0.0], y, -z); // across the 60 mm side, from above
    let along = tcp([0.0, 0.0, 0.0], x, -z); // across the 100 mm side: wider than 85 mm
    let side = tcp([0.0, 0.0, 0.0], z, x); // from the side: the palm goes through the box
    // The contact line misses the centre of mass by 30 mm: only the pads' torsion holds it.
    let off_line = tcp([0.03, 0.0, 0.0], y, -z);
    let nothing = tcp([1.0, 0.0, 0.0], y, -z); // nothing between the pads
    let r = evaluate(&jaw_request(vec![
        across.clone(),
        along,
        side,
        off_line.clone(),
        nothing,
    ]))
    .unwrap();
    let status: Vec<&str> = r["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["status"].as_str().unwrap())
        .collect();
    assert_eq!(status, ["ok", "aperture", "collision", "ok", "infeasible"]);
    // The built-in Robotiq's pads are soft: the off-line grasp holds by torsion alone,
    // the two torsions carrying the weight's moment about the pads' line,
    // 0.25 kg · 9.81 · 0.03 m, between them (each about its own normal, ±y).
    let held = &r["results"][3]["contacts"];
    let twist: f64 = (0..2)
        .map(|k| held[k]["torsion"].as_f64().unwrap() * held[k]["normal"][1].as_f64().unwrap())
        .sum();
    assert!((twist.abs() - 0.25 * 9.81 * 0.03).abs() < 1e-9, "{twist}");
    for k in 0..2 {
        let used = held[k]["friction_use"].as_f64().unwrap();
        assert!(used > 0.0 && used <= 1.0, "{used}");
    }
    // As point contacts the same pose cannot hold: nothing resists the twist.
    let mut point = jaw_request(vec![off_line]);
    point["contact_model"] = json!("point");
    let r_point = evaluate(&point).unwrap();
    assert_eq!(
        r_point["results"][0]["status"], "infeasible",
        "{}",
        r_point["results"][0]
    );
    assert!(
        r_point["results"][0]["reason"]
            .as_str()
            .unwrap()
            .contains("collinear")
    );
    let ok = &r["results"][0];
    assert!(ok["reason"].is_null());
    assert!((ok["width"].as_f64().unwrap() - 0.06).abs() < 1e-9);
    let c = ok["contacts"].as_array().unwrap();
    assert!((c[0]["position"][1].as_f64().unwrap() + 0.03).abs() < 1e-9);
    assert!((c[1]["position"][1].as_f64().unwrap() - 0.03).abs() < 1e-9);
    // The fingers together hold the box's weight: 0.25 kg.
    let fz: f64 = c.iter().map(|c| c["force"][2].as_f64().unwrap()).sum();
    assert!((fz - 0.25 * 9.81).abs() < 1e-9, "{fz}");
    for e in ok["efforts"].as_array().unwrap() {
        assert!(e.as_f64().unwrap() > 0.0);
    }
    assert!(
        r["results"][1]["reason"]
            .as_str()
            .unwrap()
            .contains("0.085")
    );
    assert!(r["results"][2]["reason"].as_str().unwrap().contains("palm"));
    assert!(
        r["results"][4]["reason"]
            .as_str()
            .unwrap()
            .contains("nothing")
    );
    assert_eq!(r["counts"]["infeasible"], 1);
    assert_eq!(r["counts"]["ok"], 2);

    // Forces built for more friction than the pads have slip ...
    let mut slipping = jaw_request(vec![across.clone()]);
    slipping["safety"] = json!(0.5);
    let r = evaluate(&slipping).unwrap();
    assert_eq!(r["results"][0]["status"], "slips", "{}", r["results"][0]);
    // ... and a 200 kg box needs more than the 2F-85's 235 N.
    let mut heavy = jaw_request(vec![across]);
    heavy["load"] = json!({"mass": 200.0});
    let r = evaluate(&heavy).unwrap();
    assert_eq!(
        r["results"][0]["status"], "force_limit",
        "{}",
        r["results"][0]
    );
}

#[test]
fn a_pose_in_the_planning_frame_is_checked_where_the_object_stands() {
    let object_pose = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(0.4, -0.1, 0.75),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.7),
    );
    let q = object_pose.rotation;
    let x = q * Vector3::y();
    let z = q * -Vector3::z();
    let t = object_pose.translation.vector;
    let mut request = jaw_request(vec![tcp([t.x, t.y, t.z], x, z)]);
    request["object_pose"] = json!({"frame_id": "world", "position": [t.x, t.y, t.z],
                                     "quaternion": [q.i, q.j, q.k, q.w]});
    let r = evaluate(&request).unwrap();
    assert_eq!(r["results"][0]["status"], "ok", "{}", r["results"][0]);
    assert_eq!(r["pose_frame"]["frame_id"], "world");
    // Contacts come back in the planning frame.
    let p = &r["results"][0]["contacts"][1]["position"];
    let expected = object_pose * nalgebra::Point3::new(0.0, 0.03, 0.0);
    for k in 0..3 {
        assert!((p[k].as_f64().unwrap() - expected[k]).abs() < 1e-9);
    }
}

#[test]
fn poses_the_search_returned_pass_the_pose_check() {
    let search = json!({"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
                        "search": {"candidates": 2000, "top_k": 5}});
    let backend = Service::open(None, Limits::default()).unwrap();
    let out = service::search_run(&backend, search.to_string().as_bytes(), Form::Json).unwrap();
    let answer: Value = serde_json::from_slice(&out.answer.json).unwrap();
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty());
    let poses: Vec<Value> = grasps
        .iter()
        .map(|g| json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}))
        .collect();
    let r = evaluate(&jaw_request(poses)).unwrap();
    for (g, p) in grasps.iter().zip(r["results"].as_array().unwrap()) {
        let s = p["status"].as_str().unwrap();
        // The pads close on the same faces (the box's are parallel), so no collision
        // and the same width; the contacts are on the TCP's line, not the search's.
        assert!(s != "collision" && s != "aperture", "{p}");
        let w = (p["width"].as_f64().unwrap() - g["width"].as_f64().unwrap()).abs();
        assert!(w < 1e-9, "{p}");
    }
}

#[test]
fn multi_finger_poses_are_checked_for_reach() {
    let search = json!({"object": "builtin:ball-40mm", "hand": {"gripper": "builtin:barrett-bh8"},
                        "search": {"candidates": 1500, "top_k": 2, "seed": 2}});
    let backend = Service::open(None, Limits::default()).unwrap();
    let out = service::search_run(&backend, search.to_string().as_bytes(), Form::Json).unwrap();
    let answer: Value = serde_json::from_slice(&out.answer.json).unwrap();
    let g = &answer["grasps"][0];
    let contacts: Vec<Value> = g["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["position"].clone())
        .collect();
    let found = json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"],
                       "contacts": contacts});
    // The same contacts with the palm moved 0.5 m away: out of every finger's reach.
    let mut far = found.clone();
    far["position"][2] = json!(g["pose"]["position"][2].as_f64().unwrap() + 0.5);
    let r = evaluate(
        &json!({"object": "builtin:ball-40mm", "hand": "builtin:barrett-bh8",
                             "poses": [found, far]}),
    )
    .unwrap();
    assert_eq!(r["results"][0]["status"], "ok", "{}", r["results"][0]);
    assert_eq!(r["results"][1]["status"], "reach", "{}", r["results"][1]);
    // Same contacts (projected onto the mesh once more, which may move them by an ulp),
    // same force core: the efforts the search reported.
    let (checked, searched) = (
        r["results"][0]["efforts"].as_array().unwrap(),
        g["efforts"].as_array().unwrap(),
    );
    assert_eq!(checked.len(), searched.len());
    for (a, b) in checked.iter().zip(searched) {
        let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
    }
}

#[test]
fn malformed_poses_are_named_by_pointer() {
    let cases = [
        (
            json!({"object": "builtin:box", "hand": "builtin:robotiq-2f-85", "poses": []}),
            "/poses",
        ),
        (
            json!({"object": "builtin:box", "hand": "builtin:robotiq-2f-85",
                   "poses": [{"position": [0, 0, 0], "quaternion": [0, 0, 0, 0.5]}]}),
            "/poses/0/quaternion",
        ),
        (
            json!({"object": "builtin:box", "hand": "builtin:robotiq-2f-85",
                   "poses": [{"position": [0, 0, 0], "quaternion": [0, 0, 0, 1], "contacts": [[0, 0, 0]]}]}),
            "/poses/0/contacts",
        ),
        (
            json!({"object": "builtin:box", "hand": "builtin:nope",
                   "poses": [{"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]}]}),
            "/hand",
        ),
        (
            json!({"object": "builtin:ball-40mm", "hand": "builtin:barrett-bh8",
                   "poses": [{"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]}]}),
            "/poses/0/contacts",
        ),
    ];
    for (request, pointer) in cases {
        let (at, message) = evaluate(&request).unwrap_err();
        assert_eq!(at, pointer, "{message}");
    }
}
