//! Plausibility said out loud (issue 27): contacts in millimetres on an object in
//! metres are refused, near misses warned of; a 350 kg load (grams meant) and a hand
//! that opens 100 m (millimetres meant) carry a warning naming the field and the fix.
//! World-frame poses sent to the pose check without their object_pose: `forms.rs`.

use crate::util;
use graspd::hand::builtin;
use graspd::service::Config;
use serde_json::{Value, json};
use util::TestServer;
use util::contract::Contract;

fn post(s: &TestServer, c: &Contract, path: &str, body: &Value) -> (u16, Value) {
    let r = s.post_json(path, &body.to_string());
    c.check("POST", path, &r);
    (r.status, r.json())
}

/// Contacts on the built-in box's two 60 mm faces, `off` metres off the surface.
fn box_contacts(scale: f64, off: f64) -> Value {
    json!({
        "object": "builtin:box",
        "contacts": [
            {"position": [0.0, (0.03 + off) * scale, 0.0], "mu": 0.8},
            {"position": [0.0, -0.03 * scale, 0.0], "mu": 0.8}
        ],
        "load": {"force": [0, 0, -1], "point": [0, 0, 0]}
    })
}

#[test]
fn contacts_far_from_the_object_are_warned_of_or_refused() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    // Millimetres: 30 m from a box 0.125 m across.
    let (status, p) = post(&s, &c, "/v1/evaluate", &box_contacts(1000.0, 0.0));
    assert_eq!(status, 422, "{p}");
    assert_eq!(p["pointer"], "/contacts/0/position", "{p}");
    assert!(
        p["detail"]
            .as_str()
            .unwrap()
            .contains("look like millimetres"),
        "{p}"
    );
    // 20 mm off: answered, with the warning (over 10% of the box's size).
    let (status, a) = post(&s, &c, "/v1/evaluate", &box_contacts(1.0, 0.02));
    assert_eq!(status, 200, "{a}");
    let w = a["warnings"].as_array().expect("warnings");
    assert_eq!(w.len(), 1, "{a}");
    assert_eq!(w[0]["pointer"], "/contacts/0/position");
    // On the surface: no warnings at all.
    let (_, a) = post(&s, &c, "/v1/evaluate", &box_contacts(1.0, 0.0));
    assert!(a.get("warnings").is_none(), "{a}");
}

#[test]
fn a_mass_in_grams_and_a_hand_in_millimetres_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let s = TestServer::start(Config {
        data_dir: Some(dir.path().to_path_buf()),
        ..Config::default()
    });
    let c = Contract::load();
    let search = |mass: f64| {
        json!({
            "object": "builtin:box", "hand": "builtin:robotiq-2f-85", "load": {"mass": mass},
            "search": {"candidates": 300, "seed": 1, "top_k": 1}
        })
    };
    let (status, a) = post(&s, &c, "/v1/search", &search(350.0));
    assert_eq!(status, 200, "{a}");
    let w = &a["warnings"][0];
    assert_eq!(w["pointer"], "/load/mass", "{a}");
    assert!(
        w["detail"].as_str().unwrap().contains("did you mean 0.35?"),
        "{w}"
    );
    let (_, a) = post(&s, &c, "/v1/search", &search(0.35));
    assert!(a.get("warnings").is_none(), "{}", a["warnings"]);

    let mut hand = serde_json::to_value(builtin::get("robotiq-2f-85").unwrap()).unwrap();
    hand["name"] = json!("millimetre-jaw");
    hand["max_aperture"] = json!(85.0);
    let (status, stored) = post(&s, &c, "/v1/hands", &hand);
    assert_eq!(status, 201, "{stored}");
    let w = &stored["warnings"][0];
    assert_eq!(w["pointer"], "/max_aperture", "{stored}");
    assert!(
        w["detail"].as_str().unwrap().contains("85 mm is 0.085"),
        "{w}"
    );
    // The same hand named in a search is warned of there too.
    let mut request = search(0.35);
    request["hand"] = json!({"gripper": stored["id"]});
    let (_, a) = post(&s, &c, "/v1/search", &request);
    assert_eq!(
        a["warnings"][0]["pointer"], "/hand/gripper/max_aperture",
        "{a}"
    );
}
