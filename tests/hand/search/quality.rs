//! Issue 11's search behaviour, read from the JSON answers: soft jaw pads, quality on
//! every grasp, the objectives, the defaults, two-contact stability, and grasps that go
//! back to the pose check as `ok`.

use graspd::force::{Contact, ContactModel, Vec3};
use graspd::quality::{self, QualityParams};
use graspd::service::{Form, Limits, Service, evaluate_plan, search_run};
use serde_json::{Value, json};
use std::sync::Arc;

fn backend() -> Arc<Service> {
    Service::open(None, Limits::default()).unwrap()
}

fn search(request: &Value) -> Value {
    let out = search_run(&backend(), request.to_string().as_bytes(), Form::Json).unwrap();
    serde_json::from_slice(&out.answer.json).unwrap()
}

fn evaluate(request: &Value) -> Value {
    let job = evaluate_plan(&backend(), request.to_string().as_bytes()).unwrap();
    serde_json::from_slice(&job.run(Form::Json).unwrap().json).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn v3(v: &Value) -> Vec3 {
    Vec3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

/// The force core's contacts of a returned grasp, as the answer states them: each
/// soft contact with its own `gamma` (a jaw pad's patch's), else `model`.
fn contacts_of(g: &Value, mu: f64, model: ContactModel) -> Vec<Contact> {
    g["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Contact {
            position: v3(&c["position"]),
            normal: Some(v3(&c["normal"])),
            mu,
            model: match (model, c["gamma"].as_f64()) {
                (ContactModel::Soft { .. }, Some(gamma)) => ContactModel::Soft { gamma },
                _ => model,
            },
        })
        .collect()
}

/// Every returned grasp's `quality` equals what the quality library computes from the
/// grasp's contacts and the answer's stated conventions, to the bit: another program
/// can recompute it.
fn assert_quality_recomputes(answer: &Value) {
    let conv = &answer["quality"];
    let params = QualityParams {
        cone_edges: conv["cone_edges"].as_u64().unwrap() as usize,
        torque_scale: f(&conv["torque_scale"]),
        reference: v3(&conv["reference"]),
    };
    let mu = f(&answer["hand"]["mu"]);
    let model = match answer["hand"]["torsion_gamma"].as_f64() {
        Some(gamma) => ContactModel::Soft { gamma },
        None => ContactModel::Point,
    };
    for g in answer["grasps"].as_array().unwrap() {
        let q = quality::evaluate(&contacts_of(g, mu, model), &params);
        assert_eq!(
            g["quality"]["force_closure"], q.force_closure,
            "{}",
            g["quality"]
        );
        assert_eq!(f(&g["quality"]["epsilon"]), q.epsilon);
        assert_eq!(f(&g["quality"]["volume"]), q.volume);
    }
}

fn jaw_search(object: &str, hand: &str, extra_hand: Value, candidates: u64) -> Value {
    let mut hand_block = json!({"gripper": hand});
    if let (Some(h), Some(x)) = (hand_block.as_object_mut(), extra_hand.as_object()) {
        h.extend(x.clone());
    }
    search(&json!({
        "object": object,
        "hand": hand_block,
        "search": {"candidates": candidates, "top_k": 5, "seed": 1},
    }))
}

#[test]
fn built_in_jaws_have_soft_pads_and_their_grasps_are_force_closure() {
    for hand in ["builtin:robotiq-2f-85", "builtin:franka-hand"] {
        let r = jaw_search("builtin:mug", hand, json!({}), 3000);
        assert_eq!(r["hand"]["contact_model"], "soft", "{hand}");
        let gamma = f(&r["hand"]["torsion_gamma"]);
        assert!((gamma - 2.0 / 3.0 * 0.5 * 0.005).abs() < 1e-15, "{gamma}");
        let grasps = r["grasps"].as_array().unwrap();
        assert!(!grasps.is_empty(), "{hand}: {} {}", r["hint"], r["stats"]);
        // Two soft antipodal pads with friction and a patch resist every wrench.
        for g in grasps {
            assert_eq!(g["quality"]["force_closure"], true, "{}", g["quality"]);
            assert!(f(&g["quality"]["epsilon"]) > 0.0);
            for c in g["contacts"].as_array().unwrap() {
                let used = f(&c["friction_use"]);
                assert!(used > 0.0 && used <= 1.0 + 1e-9, "{used}");
                assert!((f(&c["margin"]) - 0.5 * (1.0 - used)).abs() < 1e-12);
            }
        }
        assert_quality_recomputes(&r);
    }
}

/// The torsion is what holds: as point contacts, the returned grasps' contacts carry
/// the same load only when their line passes through the centre of mass's vertical,
/// and most do not.
#[test]
fn a_jaw_grasp_holds_by_torsion_where_point_pads_cannot() {
    let r = jaw_search("builtin:mug", "builtin:robotiq-2f-85", json!({}), 3000);
    let mut only_by_torsion = 0;
    for g in r["grasps"].as_array().unwrap() {
        let contacts: Vec<Value> = g["contacts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| json!({"position": c["position"], "normal": c["normal"], "mu": 0.5, "model": "point"}))
            .collect();
        let load = json!({"force": r["wrench"]["force"], "couple": r["wrench"]["moment"]});
        let point = evaluate(&json!({"contacts": contacts, "load": load, "safety": 1.5}));
        let torsions: f64 = g["contacts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| f(&c["torsion"]).abs())
            .sum();
        if point["status"] == "infeasible" {
            assert!(torsions > 0.0);
            only_by_torsion += 1;
        }
    }
    assert!(only_by_torsion >= 1, "no grasp needed its pads' torsion");
}

#[test]
fn point_pads_do_not_balance_above_their_line() {
    let r = jaw_search(
        "builtin:mug",
        "builtin:robotiq-2f-85",
        json!({"contact_model": "point"}),
        6000,
    );
    assert_eq!(r["hand"]["contact_model"], "point");
    assert!(r["hand"]["torsion_gamma"].is_null());
    let rejected = &r["stats"]["rejected"];
    assert!(rejected["unstable"].as_u64().unwrap() > 0, "{rejected}");
    for g in r["grasps"].as_array().unwrap() {
        let h = f(&g["scores"]["com_above_contact_line"]);
        assert!(
            h <= 1e-4,
            "grasp {} balances {h} m above its line",
            g["rank"]
        );
        // Recomputed: the height of the centre of mass above the pads' line, along up.
        let (a, b) = (
            v3(&g["contacts"][0]["position"]),
            v3(&g["contacts"][1]["position"]),
        );
        let com = v3(&r["object"]["com"]);
        let u = (b - a).normalize();
        let off = (com - a) - u * (com - a).dot(&u);
        assert!((off.z - h).abs() < 1e-12, "{} vs {h}", off.z);
    }
    // No "add fingers" for a two-finger hand model.
    let heavy = search(&json!({"object": "builtin:mug", "load": {"mass": 500.0},
        "hand": {"gripper": "builtin:robotiq-2f-85", "contact_model": "point"},
        "search": {"candidates": 500, "seed": 1}}));
    assert!(heavy["grasps"].as_array().unwrap().is_empty());
    let hint = heavy["hint"].as_str().unwrap();
    assert!(!hint.contains("add fingers"), "{hint}");
}

#[test]
fn defaults_follow_the_hand() {
    let bare =
        search(&json!({"object": "builtin:can", "search": {"candidates": 1500, "top_k": 5}}));
    assert_eq!(f(&bare["hand"]["min_spacing"]), 0.01);
    assert_eq!(f(&bare["hand"]["max_finger_force"]), 100.0);
    for g in bare["grasps"].as_array().unwrap() {
        let ps: Vec<Vec3> = g["contacts"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| v3(&c["position"]))
            .collect();
        for i in 0..ps.len() {
            for j in i + 1..ps.len() {
                assert!(
                    (ps[i] - ps[j]).norm() >= 0.01,
                    "fingers {i} and {j} closer than 10 mm"
                );
            }
        }
        assert!(f(&g["max_finger_force"]) <= 100.0);
    }
    let barrett = search(
        &json!({"object": "builtin:can", "hand": {"gripper": "builtin:barrett-bh8"},
        "search": {"candidates": 500, "top_k": 1}}),
    );
    assert_eq!(f(&barrett["hand"]["min_spacing"]), 0.025);
    assert_eq!(barrett["hand"]["contact_model"], "point");
    let robotiq = jaw_search("builtin:can", "builtin:robotiq-2f-85", json!({}), 500);
    assert_eq!(f(&robotiq["hand"]["min_spacing"]), 0.0);
    assert_eq!(f(&robotiq["hand"]["max_finger_force"]), 235.0);
}

/// The combined score of objective `both`, recomputed from the separate scores and ε
/// with the documented terms (docs/search.md).
#[test]
fn both_ranks_by_the_documented_mean_and_closure_by_epsilon() {
    let r = jaw_search("builtin:box", "builtin:robotiq-2f-85", json!({}), 2000);
    assert_eq!(r["objective"], "both");
    for g in r["grasps"].as_array().unwrap() {
        let s = &g["scores"];
        let (a, b) = (
            v3(&g["contacts"][0]["position"]),
            v3(&g["contacts"][1]["position"]),
        );
        let half = (b - a).norm() / 2.0;
        let terms = [
            (f(&s["friction_margin"]) / 0.5).clamp(0.0, 1.0),
            1.0 / (1.0 + f(&s["axis_offset"])),
            1.0 / (1.0 + f(&s["force_ratio"])),
            f(&s["normal_misalignment_deg"]).to_radians().cos().max(0.0),
            0.5 * (1.0 - (f(&s["com_above_contact_line"]) / half).tanh()),
            f(&g["quality"]["epsilon"]).min(1.0),
        ];
        // The share of perturbed poses that hold, a term with a parallel jaw.
        let robustness = f(&g["robustness"]);
        let want = (terms.iter().sum::<f64>() + robustness) / (terms.len() + 1) as f64;
        assert!(
            (f(&g["score"]) - want).abs() < 1e-12,
            "{} vs {want}",
            g["score"]
        );
    }
    let closure = search(
        &json!({"object": "builtin:can", "search": {"candidates": 1500, "top_k": 5, "objective": "closure"}}),
    );
    assert_eq!(closure["objective"], "closure");
    let grasps = closure["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{}", closure["hint"]);
    let mut last = f64::INFINITY;
    for g in grasps {
        let eps = f(&g["quality"]["epsilon"]);
        assert!(eps > 0.0 && g["quality"]["force_closure"] == true);
        assert!((f(&g["score"]) - eps.min(1.0)).abs() < 1e-15);
        assert!(eps <= last + 1e-15, "not ranked by epsilon");
        last = eps;
    }
    assert_quality_recomputes(&closure);
}

/// Search → pose check: every returned jaw grasp, its pose sent back in the same
/// planning frame, checks `ok`, on every built-in object the jaw can open around.
#[test]
fn returned_jaw_grasps_check_ok_as_poses() {
    let frame = json!({"frame_id": "world", "position": [0.4, -0.1, 0.75], "quaternion": [0.0, 0.0, 0.38268343236508984, 0.9238795325112867]});
    for hand in ["builtin:robotiq-2f-85", "builtin:franka-hand"] {
        for object in [
            "builtin:box",
            "builtin:can",
            "builtin:mug",
            "builtin:ball-40mm",
            "builtin:screwdriver",
            "builtin:hex-nut",
        ] {
            let r = search(
                &json!({"object": object, "object_pose": frame, "hand": {"gripper": hand},
                "search": {"candidates": 2000, "top_k": 5, "seed": 1}}),
            );
            let grasps = r["grasps"].as_array().unwrap();
            if grasps.is_empty() {
                continue;
            }
            let poses: Vec<Value> = grasps
                .iter()
                .map(|g| json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}))
                .collect();
            let check = evaluate(
                &json!({"object": object, "object_pose": frame, "hand": hand, "poses": poses}),
            );
            for (g, res) in grasps.iter().zip(check["results"].as_array().unwrap()) {
                assert_eq!(
                    res["status"], "ok",
                    "{hand} on {object}, grasp {}: {}",
                    g["rank"], res["reason"]
                );
            }
        }
    }
}
