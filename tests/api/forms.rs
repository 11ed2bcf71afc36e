//! One syntax for one thing, and errors in plain words (issue 27): a hand is a string
//! id, `{"gripper": id}` or a description on every route; `quality: true` is the
//! defaults wherever quality is taken; a pose check missing its `poses` is told so, not
//! blamed for its `hand`; serde's Rust words never reach a client.

use crate::util;
use graspd::service::Config;
use serde_json::{Value, json};
use util::TestServer;
use util::contract::Contract;

const ROBOTIQ: &str = "builtin:robotiq-2f-85";

fn post(s: &TestServer, c: &Contract, path: &str, body: &Value) -> (u16, Value) {
    let r = s.post_json(path, &body.to_string());
    c.check("POST", path, &r);
    (r.status, r.json())
}

fn box_search(hand: Value, quality: Option<Value>) -> Value {
    let mut r = json!({
        "object": "builtin:box",
        "hand": hand,
        "load": {"mass": 0.2},
        "search": {"candidates": 600, "seed": 3, "top_k": 2}
    });
    if let Some(q) = quality {
        r["quality"] = q;
    }
    r
}

/// The answer without its timing, which alone differs between two runs.
fn untimed(mut v: Value) -> Value {
    v["stats"]["elapsed_ms"] = 0.into();
    v
}

#[test]
fn a_hand_and_quality_take_the_same_forms_on_every_route() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let (status, by_spec) = post(
        &s,
        &c,
        "/v1/search",
        &box_search(json!({"gripper": ROBOTIQ}), None),
    );
    assert_eq!(status, 200, "{by_spec}");
    let (status, by_id) = post(&s, &c, "/v1/search", &box_search(json!(ROBOTIQ), None));
    assert_eq!(status, 200, "{by_id}");
    assert_eq!(
        untimed(by_id),
        untimed(by_spec.clone()),
        "a string hand is {{gripper: id}}"
    );
    // A description as the hand itself, as the pose check takes it.
    let description =
        serde_json::to_value(graspd::hand::builtin::get("robotiq-2f-85").unwrap()).unwrap();
    let (status, by_description) =
        post(&s, &c, "/v1/search", &box_search(description.clone(), None));
    assert_eq!(status, 200, "{by_description}");
    assert_eq!(
        untimed(by_description)["grasps"],
        untimed(by_spec.clone())["grasps"],
        "a description as the hand is {{gripper: description}}"
    );
    let (status, quality_on) = post(
        &s,
        &c,
        "/v1/search",
        &box_search(json!(ROBOTIQ), Some(json!(true))),
    );
    assert_eq!(status, 200, "{quality_on}");
    assert_eq!(
        untimed(quality_on),
        untimed(by_spec.clone()),
        "quality: true is the defaults"
    );
    let (status, off) = post(
        &s,
        &c,
        "/v1/search",
        &box_search(json!(ROBOTIQ), Some(json!(false))),
    );
    assert_eq!(status, 400, "{off}");
    assert_eq!(off["pointer"], "/quality", "{off}");
    assert!(
        off["detail"]
            .as_str()
            .unwrap()
            .contains("send true or an object"),
        "{off}"
    );

    // The pose check of the search's first grasp: the id, {gripper: id} and quality true.
    let pose = &by_spec["grasps"][0]["pose"];
    let check = |hand: Value, quality: Value| {
        json!({
            "object": "builtin:box", "hand": hand, "load": {"mass": 0.2}, "quality": quality,
            "poses": [{"position": pose["position"], "quaternion": pose["quaternion"]}]
        })
    };
    let (status, a) = post(&s, &c, "/v1/evaluate", &check(json!(ROBOTIQ), json!({})));
    assert_eq!(status, 200, "{a}");
    assert_eq!(a["results"][0]["status"], "ok", "{a}");
    let (_, b) = post(
        &s,
        &c,
        "/v1/evaluate",
        &check(json!({"gripper": ROBOTIQ}), json!(true)),
    );
    assert_eq!(a, b, "a pose check takes {{gripper: id}} and quality: true");
    let (_, d) = post(
        &s,
        &c,
        "/v1/evaluate",
        &check(json!({"gripper": description}), json!({})),
    );
    assert_eq!(
        a["results"], d["results"],
        "a pose check takes {{gripper: description}}"
    );
}

#[test]
fn a_pose_check_without_poses_is_told_so() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let pose = json!({"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]});
    for (body, says) in [
        (
            json!({"object": "builtin:box", "hand": ROBOTIQ, "pose": [pose]}),
            "(this one has `pose`)",
        ),
        (
            json!({"object": "builtin:box", "hand": ROBOTIQ}),
            "needs `poses`",
        ),
    ] {
        let (status, p) = post(&s, &c, "/v1/evaluate", &body);
        assert_eq!(status, 422, "{p}");
        assert_eq!(p["pointer"], "/poses", "{p}");
        assert!(p["detail"].as_str().unwrap().contains(says), "{p}");
    }
}

#[test]
fn errors_are_in_plain_words() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let json_type = [("content-type", "application/json")];
    for (route, body, pointer, says) in [
        ("/v1/search", "", "", "the body is empty"),
        ("/v1/evaluate", "", "", "the body is empty"),
        (
            "/v1/search",
            r#"{"object": "builtin:box", "hand": {"mu": "high"}}"#,
            "/hand/mu",
            "expected a number, got the string \"high\"",
        ),
        (
            "/v1/search",
            r#"{"object": "builtin:box", "hand": 3}"#,
            "/hand",
            "expected a hand: a string id",
        ),
        (
            "/v1/search",
            r#"{"object": "builtin:box", "search": {"candidates": -4}}"#,
            "/search/candidates",
            "got -4",
        ),
        (
            "/v1/search",
            r#"{"object": "builtin:box", "search": {"top_k": "many"}}"#,
            "/search/top_k",
            "got the string \"many\"",
        ),
        (
            "/v1/search",
            r#"{"object": "builtin:box", "hand": {"mu": 0.5"#,
            "/hand",
            "ends too early",
        ),
        (
            "/v1/evaluate",
            r#"{"contacts": {}}"#,
            "/contacts",
            "expected an array, got an object",
        ),
    ] {
        let r = s.call("POST", route, &json_type, body.as_bytes());
        c.check("POST", route, &r);
        let p = r.json();
        assert!(matches!(r.status, 400 | 422), "{route} {body}: {p}");
        assert_eq!(p["pointer"].as_str().unwrap_or(""), pointer, "{body}: {p}");
        let detail = p["detail"].as_str().unwrap();
        assert!(detail.contains(says), "{body}: {detail}");
        for token in ["EOF", "f64", "usize", "u64", "struct ", "Some(", "sequence"] {
            assert!(!detail.contains(token), "{body}: {detail}");
        }
    }
}

#[test]
fn a_search_pose_goes_back_to_the_pose_check_as_it_is_in_its_frame() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let object_pose =
        json!({"frame_id": "world", "position": [0.5, 0.0, 0.72], "quaternion": [0, 0, 0, 1]});
    let (status, a) = post(
        &s,
        &c,
        "/v1/search",
        &json!({
            "object": "builtin:box", "object_pose": object_pose, "hand": ROBOTIQ,
            "load": {"mass": 0.2}, "search": {"candidates": 600, "seed": 3, "top_k": 1}
        }),
    );
    assert_eq!(status, 200, "{a}");
    let g = &a["grasps"][0];
    // Every pose of the answer names its frame.
    assert_eq!(g["pose"]["frame_id"], "world", "{g}");
    assert_eq!(a["pose_frame"]["object_pose"]["frame_id"], "world");
    let pose = g["pose"].clone();
    let check = |object_pose: Option<&Value>, pose: &Value| {
        let mut r = json!({"object": "builtin:box", "hand": ROBOTIQ, "load": {"mass": 0.2}, "poses": [pose]});
        if let Some(p) = object_pose {
            r["object_pose"] = p.clone();
        }
        r
    };
    // The pose object as the search gave it, with the search's object_pose: holds.
    let (status, ok) = post(&s, &c, "/v1/evaluate", &check(Some(&object_pose), &pose));
    assert_eq!(status, 200, "{ok}");
    assert_eq!(ok["results"][0]["status"], "ok", "{ok}");
    // Without the object_pose it is in another frame than the check's: told so.
    let (status, p) = post(&s, &c, "/v1/evaluate", &check(None, &pose));
    assert_eq!(status, 422, "{p}");
    assert_eq!(p["pointer"], "/poses/0/frame_id", "{p}");
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("send the object_pose the search had"),
        "{p}"
    );
    // Its position and quaternion alone, without the object_pose: checked in the
    // object's frame, where the hand meets nothing, and the warning points at the pose.
    let bare = json!({"position": pose["position"], "quaternion": pose["quaternion"]});
    let (status, lost) = post(&s, &c, "/v1/evaluate", &check(None, &bare));
    assert_eq!(status, 200, "{lost}");
    assert_ne!(lost["results"][0]["status"], "ok", "{lost}");
    let w = &lost["warnings"][0];
    assert_eq!(w["pointer"], "/poses/0/position", "{lost}");
    assert!(
        w["detail"]
            .as_str()
            .unwrap()
            .contains("send the same object_pose"),
        "{w}"
    );
    assert!(ok.get("warnings").is_none(), "{ok}");
    // A matrix that disagrees with the position is refused, naming it.
    let mut moved = pose.clone();
    moved["position"][0] = json!(f(&pose["position"][0]) + 0.01);
    let (status, p) = post(&s, &c, "/v1/evaluate", &check(Some(&object_pose), &moved));
    assert_eq!(status, 422, "{p}");
    assert_eq!(p["pointer"], "/poses/0/matrix", "{p}");
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}
