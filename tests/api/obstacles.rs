//! `scene` over HTTP: `/v1/scenes` (storing JSON and YAML, content ids, listing, showing,
//! deleting), stored scenes named by requests, every answer against openapi.yaml, and
//! the problems a bad scene gets, each naming its pointer.

use crate::util;

use graspd::service::Config;
use serde_json::{Value, json};
use util::contract::Contract;
use util::oneshot;

const JSON: &[(&str, &str)] = &[("content-type", "application/json")];
const YAML: &[(&str, &str)] = &[("content-type", "application/yaml")];
const NONE: &[(&str, &str)] = &[];
const ACCEPT_YAML: &[(&str, &str)] = &[("accept", "application/yaml")];

/// The built-in box (100 x 60 x 40 mm) standing on a table at z = 0.70, and a wall.
fn scene() -> Value {
    json!({
        "obstacles": [
            {"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, 0.70]}},
            {"name": "wall", "box": {"size": [0.02, 0.5, 0.3]}, "pose": {"position": [0.58, 0, 0.85]}},
            {"cylinder": {"radius": 0.02, "height": 0.1}, "pose": {"position": [0.5, 0.15, 0.75]}},
            {"sphere": {"radius": 0.03}, "pose": {"position": [0.4, -0.15, 0.75]}},
            {"name": "cloud", "points": {"points": [[0.5, -0.2, 0.71], [0.51, -0.2, 0.71], [0.5, -0.21, 0.72]]}}
        ],
        "objects": [{"object": "builtin:can", "name": "can", "pose": {"position": [0.35, 0.12, 0.76]}}]
    })
}

fn search(scene: Value) -> Value {
    json!({
        "object": "builtin:box",
        "object_pose": {"frame_id": "world", "position": [0.5, 0.0, 0.7205], "quaternion": [0, 0, 0, 1]},
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 2000, "seed": 1, "top_k": 4},
        "scene": scene
    })
}

async fn post(
    state: &graspd::api::AppState,
    path: &str,
    headers: &[(&str, &str)],
    body: &Value,
) -> util::Resp {
    oneshot(
        state,
        "POST",
        path,
        headers,
        serde_json::to_vec(body).unwrap(),
    )
    .await
}

#[tokio::test]
async fn stored_scenes_behave_like_hands_and_match_the_contract() {
    let contract = Contract::load();
    let state = util::ready_state(Config::default());
    let created = post(&state, "/v1/scenes", JSON, &scene()).await;
    assert_eq!(created.status, 201, "{}", created.text());
    contract.check("POST", "/v1/scenes", &created);
    let body = created.json();
    let id = body["id"].as_str().unwrap().to_owned();
    assert_eq!(id.len(), 32);
    assert_eq!(
        created.header("location"),
        Some(format!("/v1/scenes/{id}").as_str())
    );
    assert_eq!(
        body["obstacles"],
        json!([
            "table",
            "wall",
            "obstacles/2",
            "obstacles/3",
            "cloud",
            "can"
        ])
    );
    assert_eq!(
        (body["clearance"].as_f64(), body["points"].as_u64()),
        (Some(0.005), Some(3))
    );

    // The same scene again, in JSON or YAML: the same id, 200.
    let again = post(&state, "/v1/scenes", JSON, &scene()).await;
    assert_eq!(
        (again.status, again.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    let yaml = serde_norway::to_string(&scene()).unwrap();
    let y = oneshot(&state, "POST", "/v1/scenes", YAML, yaml.into_bytes()).await;
    assert_eq!(
        (y.status, y.json()["id"].as_str()),
        (200, Some(id.as_str())),
        "{}",
        y.text()
    );

    for headers in [NONE, ACCEPT_YAML] {
        let shown = oneshot(&state, "GET", &format!("/v1/scenes/{id}"), headers, vec![]).await;
        assert_eq!(shown.status, 200, "{}", shown.text());
        contract.check("GET", "/v1/scenes/{id}", &shown);
        let back: Value = if headers == NONE {
            shown.json()
        } else {
            serde_norway::from_str(&shown.text()).unwrap()
        };
        assert_eq!(back["obstacles"][1]["box"]["size"], json!([0.02, 0.5, 0.3]));
        assert_eq!(back["objects"][0]["object"], "builtin:can");
    }
    let listed = oneshot(&state, "GET", "/v1/scenes", NONE, vec![]).await;
    contract.check("GET", "/v1/scenes", &listed);
    assert_eq!(listed.json()["scenes"][0]["id"], id.as_str());

    // A stored scene answers as the same scene inline, byte for byte.
    let inline = post(&state, "/v1/search", JSON, &search(scene())).await;
    let stored = post(
        &state,
        "/v1/search",
        JSON,
        &search(format!("scene:{id}").into()),
    )
    .await;
    assert_eq!(inline.status, 200, "{}", inline.text());
    contract.check("POST", "/v1/search", &inline);
    let zero = |r: &util::Resp| {
        let mut v = r.json();
        v["stats"]["elapsed_ms"] = 0.into();
        v
    };
    assert_eq!(zero(&inline), zero(&stored));
    let answer = zero(&inline);
    let names: Vec<&str> = answer["stats"]["by_obstacle"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["obstacle"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "table",
            "wall",
            "obstacles/2",
            "obstacles/3",
            "cloud",
            "can"
        ]
    );
    for g in answer["grasps"].as_array().unwrap() {
        assert!(
            g["scene"]["min_distance"].as_f64().unwrap() >= 0.005,
            "{}",
            g["scene"]
        );
    }

    // The pose check takes the stored scene too, and its answer is in the contract.
    let poses: Vec<Value> = answer["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}))
        .collect();
    let check = post(
        &state,
        "/v1/evaluate",
        JSON,
        &json!({
            "object": "builtin:box", "object_pose": search(Value::Null)["object_pose"],
            "hand": "builtin:robotiq-2f-85", "scene": format!("scene:{id}"), "poses": poses
        }),
    )
    .await;
    assert_eq!(check.status, 200, "{}", check.text());
    contract.check("POST", "/v1/evaluate", &check);
    assert!(
        check.json()["results"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["status"] == "ok"),
        "{}",
        check.text()
    );

    let deleted = oneshot(&state, "DELETE", &format!("/v1/scenes/{id}"), NONE, vec![]).await;
    assert_eq!(deleted.status, 200, "{}", deleted.text());
    contract.check("DELETE", "/v1/scenes/{id}", &deleted);
    let gone = oneshot(&state, "GET", &format!("/v1/scenes/{id}"), NONE, vec![]).await;
    assert_eq!(gone.status, 404);
    contract.check("GET", "/v1/scenes/{id}", &gone);
    let r = post(
        &state,
        "/v1/search",
        JSON,
        &search(format!("scene:{id}").into()),
    )
    .await;
    assert_problem(&r, 404, "/scene");
}

#[tokio::test]
async fn an_empty_scene_is_no_scene_byte_for_byte() {
    let state = util::ready_state(Config::default());
    let mut bare = search(Value::Null);
    bare.as_object_mut().unwrap().remove("scene");
    let zero = |r: util::Resp| {
        let mut v = r.json();
        v["stats"]["elapsed_ms"] = 0.into();
        serde_json::to_string(&v).unwrap()
    };
    let none = zero(post(&state, "/v1/search", JSON, &bare).await);
    for empty in [
        json!({}),
        json!({"obstacles": [], "objects": []}),
        json!({"obstacles": [], "clearance": 0.02}),
    ] {
        assert_eq!(
            none,
            zero(post(&state, "/v1/search", JSON, &search(empty.clone())).await),
            "{empty}"
        );
    }
}

#[tokio::test]
async fn a_bad_scene_is_a_problem_naming_its_pointer() {
    let mut config = Config::default();
    config.limits.max_scene_points = 5;
    let state = util::ready_state(config);
    let with = |edit: &dyn Fn(&mut Value)| {
        let mut s = scene();
        edit(&mut s);
        search(s)
    };
    let cases: Vec<(Value, u16, &str, &str)> = vec![
        (
            with(&|s| s["obstacles"][1]["box"]["size"][1] = 0.into()),
            422,
            "/scene/obstacles/1/box/size/1",
            "> 0",
        ),
        (
            with(&|s| s["obstacles"][1]["pose"]["quaternion"] = json!([0, 0, 0.5, 0.5])),
            422,
            "/scene/obstacles/1/pose/quaternion",
            "unit",
        ),
        (
            with(&|s| s["obstacles"][4]["points"]["voxel"] = 0.into()),
            422,
            "/scene/obstacles/4/points/voxel",
            "> 0",
        ),
        (
            with(&|s| s["obstacles"][4]["points"]["voxel"] = (-0.01).into()),
            422,
            "/scene/obstacles/4/points/voxel",
            "> 0",
        ),
        (
            with(&|s| s["obstacles"][0]["plane"]["normal"] = json!([0, 0, 0])),
            422,
            "/scene/obstacles/0/plane/normal",
            "zero",
        ),
        (
            with(&|s| s["obstacles"][2]["sphere"] = json!({"radius": 0.1})),
            422,
            "/scene/obstacles/2",
            "exactly one shape",
        ),
        (
            with(&|s| s["obstacles"][2] = json!({"name": "nothing"})),
            422,
            "/scene/obstacles/2",
            "it has none",
        ),
        (
            with(&|s| s["obstacles"][2]["cylinder"]["height"] = (-1).into()),
            422,
            "/scene/obstacles/2/cylinder/height",
            "> 0",
        ),
        (
            with(&|s| s["clearance"] = (-0.001).into()),
            422,
            "/scene/clearance",
            ">= 0",
        ),
        (
            with(&|s| s["obstacles"][0] = json!({"mesh": {"object": "no-such-object"}})),
            404,
            "/scene/obstacles/0/mesh/object",
            "no-such-object",
        ),
        (
            with(&|s| s["objects"][0]["object"] = "builtin:no-such".into()),
            404,
            "/scene/objects/0/object",
            "builtin:no-such",
        ),
        (
            with(&|s| s["obstacles"][4]["points"]["points"] = json!(vec![[0, 0, 0]; 6])),
            413,
            "/scene/obstacles/4/points/points",
            "--max-scene-points",
        ),
        (
            with(&|s| s["obstacles"][4]["points"] = json!({"points_f32": "AAAA"})),
            422,
            "/scene/obstacles/4/points/points_f32",
            "triples",
        ),
        (
            with(&|s| s["obstacles"][4]["points"] = json!({"points_f32": "not base64!"})),
            422,
            "/scene/obstacles/4/points/points_f32",
            "base64",
        ),
        (
            with(&|s| s["obstacles"][0]["plane"]["point"] = json!([0, 0, 0.7125])),
            422,
            "/scene/obstacles/0",
            "overlaps 'table' by 12",
        ),
        (
            with(&|s| s["obstacles"][0]["box"] = json!({"size": [1, 1, 1]})),
            422,
            "/scene/obstacles/0",
            "exactly one shape",
        ),
        (
            with(&|s| s["obstacles"][0]["colour"] = "red".into()),
            400,
            "/scene/obstacles/0/colour",
            "unknown field `colour`",
        ),
        (search("scene:0123".into()), 404, "/scene", "0123"),
        (search("bin".into()), 422, "/scene", "scene:<id>"),
    ];
    for (body, status, pointer, says) in cases {
        let r = post(&state, "/v1/search", JSON, &body).await;
        let p = r.json();
        assert_eq!(
            (r.status, p["pointer"].as_str()),
            (status, Some(pointer)),
            "{}",
            r.text()
        );
        assert_eq!(r.header("content-type"), Some("application/problem+json"));
        let detail = p["detail"].as_str().unwrap();
        assert!(detail.contains(says), "{pointer}: {detail}");
    }
    // A scene without a hand model cannot refuse a hand pose.
    let mut bare = search(scene());
    bare.as_object_mut().unwrap().remove("hand");
    let r = post(&state, "/v1/search", JSON, &bare).await;
    assert_problem(&r, 422, "/scene");
    // Stored: the same checks, pointers from the scene's root.
    let mut s = scene();
    s["obstacles"][1]["box"]["size"][0] = 0.into();
    let r = post(&state, "/v1/scenes", JSON, &s).await;
    assert_problem(&r, 422, "/obstacles/1/box/size/0");
    let r = oneshot(
        &state,
        "POST",
        "/v1/scenes",
        YAML,
        b"obstacles:\n  - sphere: {radius: .nan}\n".to_vec(),
    )
    .await;
    assert_problem(&r, 422, "/obstacles/0/sphere/radius");
    let r = oneshot(&state, "POST", "/v1/scenes", NONE, b"{}".to_vec()).await;
    assert_eq!(r.status, 415);
    let r = oneshot(&state, "GET", "/v1/scenes/../../etc/passwd", NONE, vec![]).await;
    assert_eq!(r.status, 404);
}

#[tokio::test]
async fn a_stored_scene_whose_object_was_deleted_says_which() {
    let state = util::ready_state(Config::default());
    let (v, f) = util::object::boxes(&[([0.0; 3], [0.03; 3])]);
    let cube = util::object::stl_binary(&v, &f);
    let up = oneshot(
        &state,
        "POST",
        "/v1/objects?format=stl",
        &[("content-type", "application/octet-stream")],
        cube,
    )
    .await;
    assert_eq!(up.status, 201, "{}", up.text());
    let object = up.json()["id"].as_str().unwrap().to_owned();
    let mut s = scene();
    s["objects"][0]["object"] = object.clone().into();
    let stored = post(&state, "/v1/scenes", JSON, &s).await;
    assert_eq!(stored.status, 201, "{}", stored.text());
    let id = stored.json()["id"].as_str().unwrap().to_owned();
    let ok = post(
        &state,
        "/v1/search",
        JSON,
        &search(format!("scene:{id}").into()),
    )
    .await;
    assert_eq!(ok.status, 200, "{}", ok.text());
    let gone = oneshot(
        &state,
        "DELETE",
        &format!("/v1/objects/{object}"),
        NONE,
        vec![],
    )
    .await;
    assert_eq!(gone.status, 200);
    let r = post(
        &state,
        "/v1/search",
        JSON,
        &search(format!("scene:{id}").into()),
    )
    .await;
    assert_problem(&r, 404, "/scene/objects/0/object");
}

/// `r` is a problem of `status` naming `pointer`.
fn assert_problem(r: &util::Resp, status: u16, pointer: &str) {
    assert_eq!(
        (r.status, r.json()["pointer"].as_str()),
        (status, Some(pointer)),
        "{}",
        r.text()
    );
}
