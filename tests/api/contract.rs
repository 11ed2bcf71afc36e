//! openapi.yaml both ways: every route the router serves is documented (and every
//! documented route is served), and real responses of every route, success and
//! error, validate against the documented schemas.

use crate::util;

use graspd::api::ROUTES;
use graspd::service::Config;
use std::collections::BTreeSet;
use util::contract::Contract;
use util::{EXAMPLE_A, oneshot, ready_state};

#[test]
fn every_served_route_is_documented_and_back() {
    let contract = Contract::load();
    let served: BTreeSet<(String, String)> = ROUTES
        .iter()
        .map(|r| (r.method.to_owned(), r.path.to_owned()))
        .collect();
    let documented = contract.routes();
    let undocumented: Vec<_> = served.difference(&documented).collect();
    let unserved: Vec<_> = documented.difference(&served).collect();
    assert!(
        undocumented.is_empty(),
        "served but not in openapi.yaml: {undocumented:?}"
    );
    assert!(
        unserved.is_empty(),
        "in openapi.yaml but not served: {unserved:?}"
    );
}

#[test]
fn openapi_document_is_well_formed() {
    let contract = Contract::load();
    assert_eq!(contract.doc["openapi"], "3.1.0");
    // Every local $ref resolves.
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi.yaml")).unwrap();
    for r in text.split("$ref: '").skip(1) {
        let target = r.split('\'').next().unwrap();
        let pointer = target.strip_prefix('#').expect("only local refs");
        assert!(
            contract.doc.pointer(pointer).is_some(),
            "dangling $ref {target}"
        );
    }
    // Every schema compiles.
    for (name, _) in contract.doc["components"]["schemas"].as_object().unwrap() {
        let schema = serde_json::json!({ "$ref": format!("#/components/schemas/{name}") });
        let mut root = schema.as_object().unwrap().clone();
        root.insert("components".into(), contract.doc["components"].clone());
        jsonschema::validator_for(&serde_json::Value::Object(root))
            .unwrap_or_else(|e| panic!("schema {name} does not compile: {e}"));
    }
}

/// The concrete path of a route template.
fn concrete(path: &str) -> String {
    path.replace("{id}", "builtin:box")
}

#[tokio::test]
async fn every_route_is_served_by_the_router() {
    let state = ready_state(Config::default());
    for route in ROUTES {
        let resp = oneshot(&state, route.method, &concrete(route.path), &[], vec![]).await;
        let slug = resp.json_type();
        assert!(
            slug != "urn:graspd:problem:no-route" && slug != "urn:graspd:problem:method",
            "{} {} is in ROUTES but the router answered {}",
            route.method,
            route.path,
            resp.text()
        );
    }
}

/// One request of the validation table.
struct Case {
    method: &'static str,
    template: &'static str,
    path: &'static str,
    headers: &'static [(&'static str, &'static str)],
    body: Vec<u8>,
    status: u16,
}

const JSON: &[(&str, &str)] = &[("content-type", "application/json")];
const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];
const NONE: &[(&str, &str)] = &[];
const YAML: &[(&str, &str)] = &[("content-type", "application/yaml")];
const ACCEPT_YAML: &[(&str, &str)] = &[("accept", "application/yaml")];

/// A built-in hand's description as JSON, with `edit` applied (a valid one to post).
fn hand_json(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let d = graspd::hand::builtin::get(name).expect("built-in hand");
    let mut v = serde_json::to_value(&d).unwrap();
    v["name"] = format!("contract-{name}").into();
    edit(&mut v);
    serde_json::to_vec(&v).unwrap()
}

fn case(
    method: &'static str,
    template: &'static str,
    path: &'static str,
    headers: &'static [(&'static str, &'static str)],
    body: &[u8],
    status: u16,
) -> Case {
    Case {
        method,
        template,
        path,
        headers,
        body: body.to_vec(),
        status,
    }
}

/// Requests whose answer does not depend on the domain modules.
fn infrastructure_cases() -> Vec<Case> {
    let huge = vec![b' '; 2 << 20];
    vec![
        case("GET", "/healthz", "/healthz", NONE, b"", 200),
        case("GET", "/readyz", "/readyz", NONE, b"", 200),
        case("GET", "/metrics", "/metrics", NONE, b"", 200),
        case("GET", "/openapi.yaml", "/openapi.yaml", NONE, b"", 200),
        case("GET", "/viewer", "/viewer", NONE, b"", 200),
        case("GET", "/viewer/viewer.js", "/viewer/viewer.js", NONE, b"", 200),
        case("GET", "/viewer/style.css", "/viewer/style.css", NONE, b"", 200),
        case("POST", "/v1/evaluate", "/v1/evaluate", JSON, b"{\"contacts\": [", 400),
        case("POST", "/v1/evaluate", "/v1/evaluate", JSON, b"[1, 2]", 400),
        case("POST", "/v1/evaluate", "/v1/evaluate", NONE, EXAMPLE_A.as_bytes(), 415),
        case("POST", "/v1/evaluate", "/v1/evaluate", &[("content-type", "text/plain")], b"{}", 415),
        case("POST", "/v1/evaluate", "/v1/evaluate", JSON, &huge, 413),
        case("PUT", "/v1/evaluate", "/v1/evaluate", JSON, b"{}", 405),
        case("POST", "/v1/search", "/v1/search", JSON, b"not json", 400),
        case("POST", "/v1/search", "/v1/search", &[("content-type", "application/xml")], b"<a/>", 415),
        case("POST", "/v1/search", "/v1/search", JSON, &huge, 413),
        case(
            "POST",
            "/v1/search",
            "/v1/search",
            JSON,
            br#"{"object": "builtin:box", "search": {"candidates": 1000000000}}"#,
            413,
        ),
        case("GET", "/v1/objects", "/v1/objects", NONE, b"", 200),
        case("GET", "/v1/objects/{id}", "/v1/objects/builtin:box", NONE, b"", 200),
        case("GET", "/v1/objects/{id}", "/v1/objects/no-such-object", NONE, b"", 404),
        case("GET", "/v1/objects/{id}", "/v1/objects/builtin:no-such", NONE, b"", 404),
        case("DELETE", "/v1/objects/{id}", "/v1/objects/builtin:box", NONE, b"", 403),
        case("DELETE", "/v1/objects/{id}", "/v1/objects/no-such-object", NONE, b"", 404),
        // No format: an ASCII STL is read as one (and has no facets); text that is no
        // format at all is asked to name its format.
        case("POST", "/v1/objects", "/v1/objects", OCTET, b"solid x\nendsolid x\n", 422),
        case("POST", "/v1/objects", "/v1/objects", OCTET, b"not a mesh", 400),
        case("POST", "/v1/objects", "/v1/objects?format=3mf", OCTET, b"x", 400),
        case("POST", "/v1/objects", "/v1/objects?format=stl&surface=visual", OCTET, b"x", 400),
        case("POST", "/v1/objects", "/v1/objects?format=urdf&surface=best", OCTET, b"x", 400),
        case("POST", "/v1/objects", "/v1/objects?format=stl&units=furlong", OCTET, b"x", 400),
        case("POST", "/v1/objects", "/v1/objects?format=stl&colour=red", OCTET, b"x", 400),
        case("POST", "/v1/objects", "/v1/objects?format=stl", JSON, b"{}", 415),
        case("POST", "/v1/objects", "/v1/objects?format=urdf", OCTET, b"<robot/>", 415),
        case(
            "POST",
            "/v1/objects",
            "/v1/objects?format=urdf",
            &[("content-type", "multipart/form-data; boundary=XX")],
            b"--XX\r\nContent-Disposition: form-data; name=\"../../etc/passwd\"\r\n\r\nroot\r\n--XX--\r\n",
            422,
        ),
        case(
            "POST",
            "/v1/objects",
            "/v1/objects?format=urdf",
            &[("content-type", "multipart/form-data; boundary=XX")],
            b"--XX\r\nContent-Disposition: form-data; name=\"meshes/a.stl\"\r\n\r\nsolid\r\n--XX--\r\n",
            422,
        ),
        case("GET", "/v1/hands", "/v1/hands", NONE, b"", 200),
        case("GET", "/v1/hands/{id}", "/v1/hands/builtin:robotiq-2f-85", NONE, b"", 200),
        case("GET", "/v1/hands/{id}", "/v1/hands/builtin:allegro", ACCEPT_YAML, b"", 200),
        case("GET", "/v1/hands/{id}", "/v1/hands/no-such-hand", NONE, b"", 404),
        case("GET", "/v1/hands/{id}", "/v1/hands/builtin:no-such", NONE, b"", 404),
        case("DELETE", "/v1/hands/{id}", "/v1/hands/builtin:allegro", NONE, b"", 403),
        case("DELETE", "/v1/hands/{id}", "/v1/hands/no-such-hand", NONE, b"", 404),
        case("POST", "/v1/hands", "/v1/hands", NONE, &hand_json("franka-hand", |_| ()), 415),
        case("POST", "/v1/hands", "/v1/hands", OCTET, &hand_json("franka-hand", |_| ()), 415),
        case("POST", "/v1/hands", "/v1/hands", JSON, b"{\"name\": ", 400),
        case("POST", "/v1/hands", "/v1/hands", YAML, b"name: [unclosed", 400),
        case(
            "POST",
            "/v1/hands",
            "/v1/hands",
            JSON,
            &hand_json("franka-hand", |v| v["min_aperture"] = (-0.01).into()),
            422,
        ),
    ]
}

/// Storing, showing and deleting a hand: every answer as documented.
#[tokio::test]
async fn hand_responses_match_the_contract() {
    let contract = Contract::load();
    let state = ready_state(Config::default());
    let body = hand_json("barrett-bh8", |_| ());
    let created = oneshot(&state, "POST", "/v1/hands", JSON, body.clone()).await;
    assert_eq!(created.status, 201, "{}", created.text());
    contract.check("POST", "/v1/hands", &created);
    let id = created.json()["id"].as_str().unwrap().to_owned();
    let again = oneshot(&state, "POST", "/v1/hands", JSON, body).await;
    assert_eq!(again.status, 200, "{}", again.text());
    contract.check("POST", "/v1/hands", &again);
    for headers in [NONE, ACCEPT_YAML] {
        let shown = oneshot(&state, "GET", &format!("/v1/hands/{id}"), headers, vec![]).await;
        assert_eq!(shown.status, 200, "{}", shown.text());
        contract.check("GET", "/v1/hands/{id}", &shown);
    }
    let listed = oneshot(&state, "GET", "/v1/hands", NONE, vec![]).await;
    contract.check("GET", "/v1/hands", &listed);
    // A hand with a URDF: the derived workspaces and TCP offset are in the schema too.
    let urdf_hand = hand_json("franka-hand", |v| {
        v["urdf"] = serde_json::json!({
            "xml": include_str!("../fixtures/hand_parallel_jaw.urdf"),
            "base_link": "flange", "tcp_link": "tcp",
            "fingertip_links": ["left_finger", "right_finger"]
        })
    });
    let with_urdf = oneshot(&state, "POST", "/v1/hands", JSON, urdf_hand).await;
    assert_eq!(with_urdf.status, 201, "{}", with_urdf.text());
    contract.check("POST", "/v1/hands", &with_urdf);
    let deleted = oneshot(&state, "DELETE", &format!("/v1/hands/{id}"), NONE, vec![]).await;
    assert_eq!(deleted.status, 200, "{}", deleted.text());
    contract.check("DELETE", "/v1/hands/{id}", &deleted);
}

#[tokio::test]
async fn infrastructure_responses_match_the_contract() {
    let contract = Contract::load();
    let mut config = Config::default();
    config.limits.json_body_bytes = 1 << 20;
    let state = ready_state(config);
    for c in infrastructure_cases() {
        let resp = oneshot(&state, c.method, c.path, c.headers, c.body.clone()).await;
        assert_eq!(
            resp.status,
            c.status,
            "{} {}: {}",
            c.method,
            c.path,
            resp.text()
        );
        if c.status == 405 {
            // An undocumented method on a documented path: a problem all the same.
            assert_eq!(
                resp.header("content-type"),
                Some("application/problem+json")
            );
            contract.validate_named("Problem", &resp.json());
        } else {
            contract.check(c.method, c.template, &resp);
        }
    }
}

#[tokio::test]
async fn not_ready_and_unauthorized_match_the_contract() {
    let contract = Contract::load();
    let state = graspd::api::AppState::new(Config::default()).unwrap();
    let resp = oneshot(&state, "GET", "/readyz", NONE, vec![]).await;
    assert_eq!(resp.status, 503);
    contract.check("GET", "/readyz", &resp);

    let config = Config {
        token: Some("s3cret".into()),
        ..Config::default()
    };
    let state = ready_state(config);
    for route in ROUTES
        .iter()
        .filter(|r| !graspd::api::middleware::is_public(r.path))
    {
        let resp = oneshot(&state, route.method, &concrete(route.path), NONE, vec![]).await;
        assert_eq!(
            resp.status, 401,
            "{} {} without a token",
            route.method, route.path
        );
        contract.check(route.method, route.path, &resp);
    }
}

/// A real evaluate answer (the other domain routes: tests/api/domain.rs).
#[tokio::test]
async fn domain_responses_match_the_contract() {
    let contract = Contract::load();
    let state = ready_state(Config::default());
    let resp = oneshot(
        &state,
        "POST",
        "/v1/evaluate",
        JSON,
        EXAMPLE_A.as_bytes().to_vec(),
    )
    .await;
    assert_eq!(resp.status, 200, "{}", resp.text());
    contract.check("POST", "/v1/evaluate", &resp);
    // A search with a hand model: poses, the moveit block, the pose frame.
    let search = br#"{"object": "builtin:box", "hand": {"gripper": "builtin:robotiq-2f-85"},
                      "object_pose": {"frame_id": "world", "position": [0.5, 0, 0.7], "quaternion": [0, 0, 0, 1]},
                      "search": {"candidates": 1500, "top_k": 2}}"#;
    let resp = oneshot(&state, "POST", "/v1/search", JSON, search.to_vec()).await;
    assert_eq!(resp.status, 200, "{}", resp.text());
    assert!(resp.text().contains("\"moveit\""), "{}", resp.text());
    contract.check("POST", "/v1/search", &resp);
    // The pose-check form of /v1/evaluate.
    let poses = br#"{"object": "builtin:box", "hand": "builtin:robotiq-2f-85",
                     "poses": [{"position": [0, 0, 0], "quaternion": [0.7071067811865476, 0.7071067811865476, 0, 0]},
                               {"position": [1, 0, 0], "quaternion": [0, 0, 0, 1]}]}"#;
    let resp = oneshot(&state, "POST", "/v1/evaluate", JSON, poses.to_vec()).await;
    assert_eq!(resp.status, 200, "{}", resp.text());
    assert!(resp.text().contains("\"results\""), "{}", resp.text());
    contract.check("POST", "/v1/evaluate", &resp);
}

/// A job's answers (its NDJSON lines each a `JobResultLine`), an object's mesh and a
/// search's scene: every answer as documented.
#[tokio::test]
async fn job_mesh_and_scene_responses_match_the_contract() {
    let contract = Contract::load();
    let dir = tempfile::tempdir().unwrap();
    let state = ready_state(Config {
        data_dir: Some(dir.path().to_path_buf()),
        limits: graspd::service::Limits {
            jobs_active: 1,
            ..Default::default()
        },
        ..Config::default()
    });
    let job = br#"{"objects": ["builtin:box", "builtin:nope"], "search": {"candidates": 200}}"#;
    let created = oneshot(&state, "POST", "/v1/jobs", JSON, job.to_vec()).await;
    assert_eq!(created.status, 202, "{}", created.text());
    contract.check("POST", "/v1/jobs", &created);
    let id = created.json()["id"].as_str().unwrap().to_owned();
    let busy = oneshot(
        &state,
        "POST",
        "/v1/jobs",
        JSON,
        br#"{"objects": ["builtin:can"]}"#.to_vec(),
    )
    .await;
    if busy.status == 429 {
        contract.check("POST", "/v1/jobs", &busy);
    }
    let results = oneshot(
        &state,
        "GET",
        &format!("/v1/jobs/{id}/results"),
        NONE,
        vec![],
    )
    .await;
    contract.check("GET", "/v1/jobs/{id}/results", &results);
    let lines: Vec<serde_json::Value> = results
        .text()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    for line in &lines {
        contract.validate_named("JobResultLine", line);
    }
    contract.validate_named("SearchResponse", &lines[0]["response"]);
    for (method, template) in [
        ("GET", "/v1/jobs/{id}"),
        ("GET", "/v1/jobs/{id}/events"),
        ("DELETE", "/v1/jobs/{id}"),
    ] {
        let path = template.replace("{id}", &id);
        let resp = oneshot(&state, method, &path, NONE, vec![]).await;
        assert_eq!(resp.status, 200, "{method} {path}: {}", resp.text());
        contract.check(method, template, &resp);
    }
    let listed = oneshot(&state, "GET", "/v1/jobs", NONE, vec![]).await;
    contract.check("GET", "/v1/jobs", &listed);
    let again = oneshot(&state, "POST", "/v1/jobs", JSON, job.to_vec()).await;
    assert_eq!(again.status, 200);
    contract.check("POST", "/v1/jobs", &again);
    for format in ["glb", "stl", "obj"] {
        let path = format!("/v1/objects/builtin:box/mesh?format={format}");
        let resp = oneshot(&state, "GET", &path, NONE, vec![]).await;
        assert_eq!(resp.status, 200, "{path}");
        contract.check("GET", "/v1/objects/{id}/mesh", &resp);
    }
    let scene = oneshot(
        &state,
        "POST",
        "/v1/search",
        &[
            ("content-type", "application/json"),
            ("accept", "model/gltf-binary"),
        ],
        br#"{"object": "builtin:box", "search": {"candidates": 200}}"#.to_vec(),
    )
    .await;
    contract.check("POST", "/v1/search", &scene);
    assert_eq!(scene.header("content-type"), Some("model/gltf-binary"));
}

/// The saturated answers (hard to provoke through the router on demand; the CPU
/// gate that produces them is tested in api_server.rs) match the documented ones.
#[tokio::test]
async fn saturation_answers_match_the_contract() {
    use axum::response::IntoResponse;
    use graspd::api::ApiError;
    use std::time::Duration;
    let contract = Contract::load();
    for (err, status) in [
        (ApiError::Busy { retry_after: 1 }, 429),
        (
            ApiError::Overloaded {
                waited: Duration::from_secs(2),
                retry_after: 2,
            },
            503,
        ),
        (
            ApiError::Timeout {
                limit: Duration::from_secs(30),
            },
            503,
        ),
        (ApiError::Internal("a test cause".into()), 500),
    ] {
        let resp = err.into_response();
        let headers = resp
            .headers()
            .iter()
            .map(|(k, v)| (k.as_str().to_owned(), v.to_str().unwrap_or("").to_owned()))
            .collect();
        let code = resp.status().as_u16();
        let body = axum::body::to_bytes(resp.into_body(), usize::MAX)
            .await
            .unwrap()
            .to_vec();
        let resp = util::Resp {
            status: code,
            headers,
            body,
        };
        assert_eq!(resp.status, status);
        assert!(
            !resp.text().contains("a test cause"),
            "internal causes are never sent"
        );
        for path in ["/v1/evaluate", "/v1/search", "/v1/objects", "/v1/hands"] {
            contract.check("POST", path, &resp);
        }
    }
}

/// The schema and the server agree on `hand.fingers`: a whole count, or a range
/// `{min, max}` of whole numbers and nothing else (issue 25: the schema allowed other
/// keys that the server refuses).
#[tokio::test]
async fn a_finger_range_takes_min_and_max_only_in_the_schema_and_the_server() {
    let contract = Contract::load();
    let state = ready_state(Config::default());
    let request = |fingers: serde_json::Value| {
        serde_json::json!({
            "object": "builtin:ball-40mm",
            "load": {"gravity": [0, 0, 0], "force": [0, 0, 1]},
            "hand": {"fingers": fingers, "mu": 0.5},
            "search": {"candidates": 200, "seed": 1, "top_k": 1}
        })
    };
    for (fingers, ok) in [
        (serde_json::json!({"min": 2, "max": 3}), true),
        // Whole numbers written as floats are integers to JSON Schema, and to the
        // server (a random-seed schemathesis run found the server refusing them).
        (serde_json::json!({"min": 2.0, "max": 3.0}), true),
        (serde_json::json!(3.0), true),
        (serde_json::json!({"min": 2.5, "max": 3}), false),
        (serde_json::json!({"min": 2, "max": 3, "extra": 1}), false),
        (serde_json::json!({"min": 2, "max": 3, "step": 1}), false),
    ] {
        let body = request(fingers.clone());
        assert_eq!(
            contract.accepts("SearchRequest", &body),
            ok,
            "the schema on {fingers}"
        );
        let resp = oneshot(
            &state,
            "POST",
            "/v1/search",
            &[("content-type", "application/json")],
            body.to_string().into_bytes(),
        )
        .await;
        assert_eq!(
            resp.status == 200,
            ok,
            "the server on {fingers}: {}",
            resp.status
        );
        if !ok {
            assert_eq!(resp.status, 400, "{}", resp.text());
            assert!(resp.text().contains("/hand/fingers"), "{}", resp.text());
        }
    }
}

/// A body that is a JSON array is refused at every JSON route, as the schema refuses
/// it: serde would read a struct from an array of its fields (a random-seed
/// schemathesis run had `POST /v1/scenes` store `[]` as the empty scene).
#[tokio::test]
async fn an_array_body_is_no_request_anywhere() {
    let state = ready_state(Config::default());
    for (route, what) in [
        ("/v1/search", "a search request"),
        ("/v1/evaluate", "an evaluate request"),
        ("/v1/scenes", "a scene"),
        ("/v1/hands", "a hand description"),
        ("/v1/jobs", "a job manifest"),
    ] {
        // The empty scene's fields, positionally, were a stored scene.
        for body in ["[]", "[[], [], 0.005]", "\"scene\"", "7"] {
            let resp = oneshot(
                &state,
                "POST",
                route,
                &[("content-type", "application/json")],
                body.as_bytes().to_vec(),
            )
            .await;
            assert_eq!(resp.status, 400, "{route} {body}: {}", resp.text());
            assert!(
                resp.text().contains(what),
                "{route} {body}: {}",
                resp.text()
            );
        }
    }
}
