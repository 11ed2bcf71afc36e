//! `/v1/hands`: storing descriptions (JSON and YAML), content ids, listing, showing as
//! JSON or YAML, deleting, the errors of each route, restarts, and
//! `Backend::hands.resolve` as the search and evaluate code call it.

use crate::util;

use graspd::api::AppState;
use graspd::hand::{HandDescription, builtin};
use graspd::service::Config;
use graspd::service::Failure;
use graspd::wire::WireErrorKind;
use serde_json::Value;
use util::oneshot;

const JSON: &[(&str, &str)] = &[("content-type", "application/json")];
const NONE: &[(&str, &str)] = &[];

fn state_on(dir: &std::path::Path) -> AppState {
    let state = AppState::new(Config {
        data_dir: Some(dir.to_path_buf()),
        ..Config::default()
    })
    .expect("state");
    state.set_ready(true);
    state
}

/// A built-in's description renamed (so it is a hand of its own), as a JSON value.
fn hand(from: &str, name: &str) -> Value {
    let mut v = serde_json::to_value(builtin::get(from).unwrap()).unwrap();
    v["name"] = name.into();
    v
}

async fn post(state: &AppState, ctype: &str, body: Vec<u8>) -> util::Resp {
    oneshot(state, "POST", "/v1/hands", &[("content-type", ctype)], body).await
}

/// Posts `v` as a JSON hand description.
async fn post_json(state: &AppState, v: &Value) -> util::Resp {
    post(state, "application/json", serde_json::to_vec(v).unwrap()).await
}

#[tokio::test]
async fn the_same_description_gets_the_same_id_in_json_and_yaml() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path());
    let v = hand("barrett-bh8", "my-bh8");
    let r = post_json(&state, &v).await;
    assert_eq!(r.status, 201, "{}", r.text());
    let body = r.json();
    let id = body["id"].as_str().unwrap().to_owned();
    assert_eq!(id.len(), 32);
    assert_eq!(
        r.header("location"),
        Some(format!("/v1/hands/{id}").as_str())
    );
    assert_eq!(
        (&body["name"], &body["type"], &body["fingers"]),
        (
            &Value::from("my-bh8"),
            &Value::from("multi_finger"),
            &Value::from(3)
        )
    );
    assert_eq!(body["description"], v);

    let again = post_json(&state, &v).await;
    assert_eq!(
        (again.status, again.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    let d = HandDescription::from_json(&serde_json::to_vec(&v).unwrap()).unwrap();
    for ctype in ["application/yaml", "application/x-yaml", "text/yaml"] {
        let y = post(&state, ctype, d.to_yaml().into_bytes()).await;
        assert_eq!(
            (y.status, y.json()["id"].as_str()),
            (200, Some(id.as_str())),
            "{ctype}: {}",
            y.text()
        );
    }
    // A different description is a different hand.
    let other = post_json(&state, &hand("barrett-bh8", "my-other-bh8")).await;
    assert_eq!(other.status, 201);
    assert_ne!(other.json()["id"].as_str(), Some(id.as_str()));
}

#[tokio::test]
async fn list_show_and_delete() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path());
    let r = post_json(&state, &hand("robotiq-2f-85", "wide-jaw")).await;
    let id = r.json()["id"].as_str().unwrap().to_owned();

    let list = oneshot(&state, "GET", "/v1/hands", NONE, vec![]).await;
    assert_eq!(list.status, 200);
    let hands = list.json()["hands"].as_array().unwrap().clone();
    let ids: Vec<&str> = hands.iter().map(|h| h["id"].as_str().unwrap()).collect();
    let mut sorted = ids.clone();
    sorted.sort();
    assert_eq!(ids, sorted, "the list is sorted by id");
    for name in builtin::NAMES {
        assert!(ids.contains(&format!("builtin:{name}").as_str()), "{name}");
    }
    let mine = hands.iter().find(|h| h["id"] == id.as_str()).unwrap();
    assert_eq!(
        *mine,
        serde_json::json!({"id": id, "name": "wide-jaw", "type": "parallel_jaw",
                           "fingers": 2, "max_aperture": 0.085, "max_force": 235.0})
    );

    let shown = oneshot(&state, "GET", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(shown.status, 200);
    assert_eq!(shown.header("content-type"), Some("application/json"));
    assert_eq!(shown.json(), hand("robotiq-2f-85", "wide-jaw"));
    let yaml = oneshot(
        &state,
        "GET",
        &format!("/v1/hands/{id}"),
        &[("accept", "application/yaml")],
        vec![],
    )
    .await;
    assert_eq!(yaml.header("content-type"), Some("application/yaml"));
    assert_eq!(yaml.header("vary"), Some("accept"));
    assert_eq!(shown.header("vary"), Some("accept"));
    let back = HandDescription::from_yaml(&yaml.text()).unwrap();
    assert_eq!(serde_json::to_value(&back).unwrap(), shown.json());
    let b = oneshot(&state, "GET", "/v1/hands/builtin:allegro", NONE, vec![]).await;
    assert_eq!(b.json()["name"], "allegro");

    let del = oneshot(&state, "DELETE", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    // The same answer as deleting an object.
    assert_eq!(
        (del.status, del.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    assert_eq!(del.json()["deleted"], true);
    let gone = oneshot(&state, "GET", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(gone.status, 404);
    assert_eq!(gone.json()["type"], "urn:graspd:problem:not-found");
    let twice = oneshot(&state, "DELETE", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(twice.status, 404);
    assert!(
        std::fs::read_dir(dir.path().join("hands"))
            .unwrap()
            .next()
            .is_none()
    );
}

#[tokio::test]
async fn client_mistakes_are_problems_naming_the_field() {
    let state = util::ready_state(Config::default());
    let good = serde_json::to_vec(&hand("franka-hand", "f")).unwrap();
    for headers in [NONE, &[("content-type", "text/plain")][..]] {
        let r = oneshot(&state, "POST", "/v1/hands", headers, good.clone()).await;
        assert_eq!(r.status, 415, "{headers:?}");
        let detail = r.json()["detail"].as_str().unwrap().to_owned();
        assert!(
            detail.contains("application/json") && detail.contains("application/yaml"),
            "says what is accepted: {detail}"
        );
    }
    let mut bad = hand("franka-hand", "f");
    bad["min_aperture"] = (-0.01).into();
    let r = oneshot(
        &state,
        "POST",
        "/v1/hands",
        JSON,
        serde_json::to_vec(&bad).unwrap(),
    )
    .await;
    assert_eq!(
        (r.status, r.json()["pointer"].as_str()),
        (422, Some("/min_aperture"))
    );
    let r = post(
        &state,
        "application/yaml",
        b"name: x\ntype: parallel_jaw\nmin_aperture: wide\n".to_vec(),
    )
    .await;
    assert_eq!(
        (r.status, r.json()["pointer"].as_str()),
        (400, Some("/min_aperture"))
    );
    let r = post(&state, "application/yaml", vec![0xff, 0xfe]).await;
    assert_eq!(r.status, 400, "{}", r.text());
    let r = oneshot(&state, "GET", "/v1/hands/../../etc/passwd", NONE, vec![]).await;
    assert_eq!(r.status, 404);
    let r = oneshot(
        &state,
        "DELETE",
        "/v1/hands/builtin:franka-hand",
        NONE,
        vec![],
    )
    .await;
    // The same refusal as deleting a built-in object.
    assert_eq!(
        (r.status, r.json()["type"].as_str()),
        (403, Some("urn:graspd:problem:read-only"))
    );
    assert!(
        r.json()["detail"].as_str().unwrap().contains("built in"),
        "{}",
        r.text()
    );
    // Nothing was stored by any of them.
    assert_eq!(state.service.hands.stored(), 0);
}

#[tokio::test]
async fn stored_hands_survive_a_restart_and_a_crash_leftover_is_swept() {
    let dir = tempfile::tempdir().unwrap();
    let id = {
        let state = state_on(dir.path());
        let r = post_json(&state, &hand("allegro", "kept")).await;
        assert_eq!(r.status, 201);
        r.json()["id"].as_str().unwrap().to_owned()
    };
    // What a crash between create and rename leaves behind.
    let leftover = dir.path().join("hands").join(".tmp-1-0-half");
    std::fs::write(&leftover, b"{\"name\": ").unwrap();

    let state = state_on(dir.path());
    assert!(!leftover.exists(), "temp files are swept on open");
    let r = oneshot(&state, "GET", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json(), hand("allegro", "kept"));
    let again = post_json(&state, &hand("allegro", "kept")).await;
    assert_eq!(
        (again.status, again.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    let del = oneshot(&state, "DELETE", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(del.status, 200);
    drop(state);
    let state = state_on(dir.path());
    let r = oneshot(&state, "GET", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(r.status, 404, "a deleted hand stays deleted");
}

#[tokio::test]
async fn an_edited_file_is_reported_corrupted_never_served() {
    let dir = tempfile::tempdir().unwrap();
    let id = {
        let state = state_on(dir.path());
        let r = post_json(&state, &hand("franka-hand", "edited")).await;
        r.json()["id"].as_str().unwrap().to_owned()
    };
    let file = dir.path().join("hands").join(format!("{id}.json"));
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(
        &file,
        text.replace("\"max_force\":70.0", "\"max_force\":700.0"),
    )
    .unwrap();
    let state = state_on(dir.path());
    let r = oneshot(&state, "GET", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(r.status, 500);
    assert_eq!(r.json()["type"], "urn:graspd:problem:corrupted");
    let list = oneshot(&state, "GET", "/v1/hands", NONE, vec![]).await;
    assert!(!list.text().contains(&id), "a corrupted hand is not listed");
    let del = oneshot(&state, "DELETE", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(del.status, 200, "a corrupted hand can be deleted");
    assert!(!file.exists());
}

#[tokio::test]
async fn resolve_accepts_builtins_and_stored_ids_and_names_the_pointer() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path());
    let service = &*state.service;
    let resolve = |reference: &str, at: &str| graspd::service::lookup::hand(service, reference, at);
    let allegro = resolve("builtin:allegro", "/hand").unwrap();
    assert_eq!(allegro, builtin::get("allegro").unwrap());
    let r = post_json(&state, &hand("robotiq-2f-85", "resolved")).await;
    let id = r.json()["id"].as_str().unwrap().to_owned();
    assert_eq!(resolve(&id, "/hand").unwrap().name, "resolved");
    for missing in [
        "builtin:nope",
        "0123456789abcdef0123456789abcdef",
        "robotiq-2f-85",
    ] {
        match resolve(missing, "/search/hand") {
            Err(Failure::Request(e)) => {
                assert_eq!(
                    (e.kind, e.pointer.as_str()),
                    (WireErrorKind::NotFound, "/search/hand")
                );
                assert!(
                    e.message.contains(missing) && e.message.contains("GET /v1/hands"),
                    "{e}"
                );
            }
            other => panic!("{missing}: {other:?}"),
        }
    }
}

/// A multi-finger hand whose workspaces and TCP offset come from its URDF.
fn urdf_hand() -> Value {
    let finger = |n: &str| serde_json::json!({"name": n, "pad_normal": "radial"});
    serde_json::json!({
        "name": "urdf-three", "type": "multi_finger",
        "min_aperture": 0.0, "max_aperture": 0.2, "finger_width": 0.02, "finger_depth": 0.09,
        "finger_thickness": 0.01, "pad_length": 0.02, "palm": {"x": 0.1, "y": 0.1, "z": 0.04},
        "max_force": 10.0, "mu": 0.5,
        "fingertips": {"count": 3, "fingers": [finger("f1"), finger("f2"), finger("f3")]},
        "urdf": {"xml": include_str!("../fixtures/hand_three_finger.urdf"), "base_link": "flange",
                 "tcp_link": "tcp", "fingertip_links": ["f1_tip", "f2_tip", "f3_tip"]}
    })
}

#[tokio::test]
async fn a_urdf_hand_is_stored_complete_and_its_answer_posts_back_to_the_same_id() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path());
    let r = post_json(&state, &urdf_hand()).await;
    assert_eq!(r.status, 201, "{}", r.text());
    let body = r.json();
    let d = &body["description"];
    for f in d["fingertips"]["fingers"].as_array().unwrap() {
        assert_eq!(f["workspace"]["shape"], "box", "derived: {f}");
    }
    assert_eq!(
        d["urdf"]["tcp_in_base"]["position"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    let id = body["id"].as_str().unwrap().to_owned();
    let again = post(&state, "application/json", serde_json::to_vec(d).unwrap()).await;
    assert_eq!(
        (again.status, again.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    let resolved = state.service.hands.get(&id).unwrap();
    assert!(resolved.tcp_in_base().is_some());

    let mut bad = urdf_hand();
    bad["urdf"]["fingertip_links"][1] = "f9_tip".into();
    let r = post_json(&state, &bad).await;
    assert_eq!(
        (r.status, r.json()["pointer"].as_str()),
        (422, Some("/urdf/fingertip_links/1")),
        "{}",
        r.text()
    );
    assert!(r.json()["detail"].as_str().unwrap().contains("f9_tip"));
}

#[tokio::test]
async fn a_body_over_the_upload_limit_is_413() {
    let mut config = Config::default();
    config.limits.upload_body_bytes = 1024;
    let state = util::ready_state(config);
    let mut big = hand("franka-hand", "big");
    big["name"] = "x".repeat(2000).into();
    let r = post_json(&state, &big).await;
    assert_eq!(r.status, 413, "{}", r.text());
    assert_eq!(r.json()["type"], "urn:graspd:problem:body-too-large");
}

#[test]
fn concurrent_posts_of_one_description_store_it_once() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path());
    let bytes = serde_json::to_vec(&hand("barrett-bh8", "raced")).unwrap();
    let results: Vec<(String, bool)> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| {
                s.spawn(|| {
                    let d = HandDescription::from_json(&bytes).unwrap();
                    let put = state.service.hands.put(d).unwrap();
                    (put.id, put.created)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|(id, _)| *id == results[0].0));
    assert_eq!(results.iter().filter(|(_, created)| *created).count(), 1);
    let files: Vec<_> = std::fs::read_dir(dir.path().join("hands"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(
        files,
        vec![format!("{}.json", results[0].0)],
        "one file, no temp left"
    );
}
