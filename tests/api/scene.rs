//! Scenes (`Accept: model/gltf-binary`, `GET /v1/objects/{id}/mesh`): each parses as
//! glTF 2.0 and draws the numbers of the JSON answer to the same request where that
//! answer puts them (contacts at their positions, arrows ending at position + scale ·
//! force, the hand's triad at its pose), and the same request gives the same bytes.

use crate::util::{self, Resp, oneshot};
use gltf::Gltf;
use graspd::api::AppState;
use graspd::service::Config;
use serde_json::{Value, json};

const GLB: &str = "model/gltf-binary";

fn state() -> AppState {
    util::ready_state(Config::default())
}

async fn post(state: &AppState, path: &str, body: &Value, accept: &str) -> Resp {
    oneshot(
        state,
        "POST",
        path,
        &[("content-type", "application/json"), ("accept", accept)],
        body.to_string().into_bytes(),
    )
    .await
}

/// A parsed scene and its binary chunk.
struct Scene {
    gltf: Gltf,
}

impl Scene {
    fn parse(resp: &Resp) -> Scene {
        assert_eq!(resp.status, 200, "{}", resp.text());
        assert_eq!(resp.header("content-type"), Some(GLB));
        assert_eq!(&resp.body[..4], b"glTF");
        let gltf = Gltf::from_slice(&resp.body).expect("a valid glTF 2.0 binary");
        assert!(gltf.blob.is_some(), "one binary chunk");
        Scene { gltf }
    }

    fn node(&self, name: &str) -> gltf::Node<'_> {
        self.gltf
            .nodes()
            .find(|n| n.name() == Some(name))
            .unwrap_or_else(|| panic!("no node {name}"))
    }

    fn children(&self, name: &str) -> Vec<String> {
        self.node(name)
            .children()
            .map(|c| c.name().unwrap_or("").to_owned())
            .collect()
    }

    /// The positions of node `name`'s mesh, in that node's own frame.
    fn positions(&self, name: &str) -> Vec<[f32; 3]> {
        let blob = self.gltf.blob.as_deref().expect("blob");
        let mesh = self.node(name).mesh().expect("a mesh");
        mesh.primitives()
            .flat_map(|p| {
                p.reader(|_| Some(blob))
                    .read_positions()
                    .expect("positions")
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    fn material(&self, name: &str) -> String {
        let mesh = self.node(name).mesh().expect("a mesh");
        let p = mesh.primitives().next().expect("a primitive");
        p.material().name().unwrap_or("").to_owned()
    }

    fn extras(&self, name: &str) -> Value {
        let raw = self
            .node(name)
            .extras()
            .as_ref()
            .map(|r| r.get().to_owned());
        serde_json::from_str(&raw.expect("extras")).expect("JSON extras")
    }
}

fn close(a: [f32; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] as f64 - b[k]).abs() <= tol)
}

fn mean(points: &[[f32; 3]]) -> [f32; 3] {
    let n = points.len() as f32;
    std::array::from_fn(|k| points.iter().map(|p| p[k]).sum::<f32>() / n)
}

fn mug_search() -> Value {
    json!({
        "object": "builtin:mug",
        "load": {"mass": 0.3},
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 2000, "seed": 3, "top_k": 3}
    })
}

#[tokio::test]
async fn a_search_scene_draws_every_grasp_where_the_json_puts_it() {
    let state = state();
    let json = post(&state, "/v1/search", &mug_search(), "application/json").await;
    let answer = json.json();
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{answer}");
    let resp = post(&state, "/v1/search", &mug_search(), GLB).await;
    assert_eq!(resp.header("vary"), Some("accept"));
    let scene = Scene::parse(&resp);

    let root = scene.gltf.default_scene().unwrap().nodes().next().unwrap();
    assert_eq!(root.name(), Some("object"));
    let (_, rotation, _) = root.transform().decomposed();
    let half = std::f32::consts::FRAC_1_SQRT_2;
    assert!(close(
        [rotation[0], rotation[3], rotation[1]],
        [-half as f64, half as f64, 0.0],
        1e-6
    ));
    let mut want: Vec<String> = vec!["object".into()];
    want.extend((1..=grasps.len()).map(|r| format!("grasp_{r}")));
    assert_eq!(
        root.children()
            .map(|c| c.name().unwrap().to_owned())
            .collect::<Vec<_>>(),
        want
    );
    assert_eq!(
        scene.children("object"),
        ["object_mesh", "centre_of_mass", "wrench_axis"]
    );

    for g in grasps {
        let name = format!("grasp_{}", g["rank"]);
        let extras = scene.extras(&name);
        assert_eq!(extras["score"], g["score"]);
        assert_eq!(extras["status"], "ok");
        let scale = extras["force_scale_m_per_n"].as_f64().unwrap();
        assert!(scale > 0.0);
        let contacts = g["contacts"].as_array().unwrap();
        let glyphs = scene.children(&format!("{name}_contacts"));
        assert_eq!(glyphs.len(), 3 * contacts.len(), "{glyphs:?}");
        for (i, c) in contacts.iter().enumerate() {
            let p: [f64; 3] = serde_json::from_value(c["position"].clone()).unwrap();
            let f: [f64; 3] = serde_json::from_value(c["force"].clone()).unwrap();
            assert!(close(
                mean(&scene.positions(&format!("{name}_contact_{i}"))),
                p,
                1e-6
            ));
            let arrow = scene.positions(&format!("{name}_force_{i}"));
            let tip = std::array::from_fn(|k| p[k] + f[k] * scale);
            assert!(
                close(arrow[0], p, 1e-6) && close(arrow[1], tip, 1e-6),
                "{arrow:?}"
            );
            let usage = c["friction_use"].as_f64().unwrap();
            assert_eq!(
                scene.material(&format!("{name}_contact_{i}")),
                format!("friction_use_{:.1}", (usage * 10.0).round() / 10.0)
            );
        }
        let hand = scene.children(&format!("{name}_hand"));
        let parts = ["finger_0", "finger_1", "palm", "tcp_x", "tcp_y", "tcp_z"];
        assert_eq!(hand, parts.map(|p| format!("{name}_{p}")));
        let pose: [f64; 3] = serde_json::from_value(g["pose"]["position"].clone()).unwrap();
        assert!(close(
            scene.positions(&format!("{name}_tcp_x"))[0],
            pose,
            1e-6
        ));
    }

    let again = post(&state, "/v1/search", &mug_search(), GLB).await;
    assert_eq!(
        again.body, resp.body,
        "the same request gives the same scene"
    );
}

#[tokio::test]
async fn json_stays_the_answer_unless_glb_ranks_above_it() {
    let state = state();
    let request = mug_search();
    for (accept, want) in [
        ("application/json", "application/json"),
        ("*/*", "application/json"),
        ("application/json, model/gltf-binary", "application/json"),
        ("model/gltf-binary;q=0.9, application/json;q=0.5", GLB),
    ] {
        let r = post(&state, "/v1/search", &request, accept).await;
        assert_eq!(r.header("content-type"), Some(want), "{accept}");
    }
    // A failed request is a problem document whatever the Accept.
    let r = post(
        &state,
        "/v1/search",
        &json!({"object": "builtin:nope"}),
        GLB,
    )
    .await;
    assert_eq!(
        (r.status, r.header("content-type")),
        (404, Some("application/problem+json"))
    );
}

#[tokio::test]
async fn an_evaluate_scene_draws_the_contacts_and_a_pose_check_colours_each_verdict() {
    let state = state();
    let example: Value = serde_json::from_str(util::EXAMPLE_A).unwrap();
    let scene = Scene::parse(&post(&state, "/v1/evaluate", &example, GLB).await);
    assert_eq!(scene.extras("contact_set")["status"], "ok");
    let contacts = example["contacts"].as_array().unwrap();
    for (i, c) in contacts.iter().enumerate() {
        let p: [f64; 3] = serde_json::from_value(c["position"].clone()).unwrap();
        assert!(close(
            mean(&scene.positions(&format!("contact_set_contact_{i}"))),
            p,
            1e-6
        ));
        assert_eq!(
            scene.material(&format!("contact_set_cone_{i}")),
            "status_ok_cone"
        );
    }

    // A returned pose checks out green; the same pose pushed 5 cm into the mug collides.
    let search = post(&state, "/v1/search", &mug_search(), "application/json")
        .await
        .json();
    let pose = &search["grasps"][0]["pose"];
    let position: [f64; 3] = serde_json::from_value(pose["position"].clone()).unwrap();
    let approach: [f64; 3] =
        serde_json::from_value(search["grasps"][0]["approach"].clone()).unwrap();
    let pushed: Vec<f64> = (0..3).map(|k| position[k] + 0.05 * approach[k]).collect();
    let check = json!({
        "object": "builtin:mug", "hand": "builtin:robotiq-2f-85", "load": {"mass": 0.3},
        "poses": [
            {"position": pose["position"], "quaternion": pose["quaternion"]},
            {"position": pushed, "quaternion": pose["quaternion"]}
        ]
    });
    let verdicts = post(&state, "/v1/evaluate", &check, "application/json")
        .await
        .json();
    let statuses: Vec<&str> = verdicts["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["status"].as_str().unwrap())
        .collect();
    assert_eq!(statuses[0], "ok", "{verdicts}");
    assert_ne!(statuses[1], "ok", "{verdicts}");
    let scene = Scene::parse(&post(&state, "/v1/evaluate", &check, GLB).await);
    for (i, status) in statuses.iter().enumerate() {
        assert_eq!(scene.extras(&format!("pose_{i}"))["status"], *status);
        let boxes = scene.children(&format!("pose_{i}_hand"));
        assert_eq!(scene.material(&boxes[0]), format!("status_{status}_hand"));
    }
}

#[tokio::test]
async fn the_mesh_route_writes_the_prepared_surface_in_three_formats() {
    let state = state();
    let detail = oneshot(&state, "GET", "/v1/objects/builtin:mug", &[], vec![])
        .await
        .json();
    let triangles = detail["triangles"].as_u64().unwrap() as usize;
    let stl = oneshot(
        &state,
        "GET",
        "/v1/objects/builtin:mug/mesh?format=stl",
        &[],
        vec![],
    )
    .await;
    assert_eq!(stl.header("content-type"), Some("model/stl"));
    assert_eq!(stl.body.len(), 84 + 50 * triangles);
    assert_eq!(
        u32::from_le_bytes(stl.body[80..84].try_into().unwrap()) as usize,
        triangles
    );
    let obj = oneshot(
        &state,
        "GET",
        "/v1/objects/builtin:mug/mesh?format=obj",
        &[],
        vec![],
    )
    .await;
    let text = obj.text();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("f ")).count(),
        triangles
    );
    let glb = oneshot(&state, "GET", "/v1/objects/builtin:mug/mesh", &[], vec![]).await;
    let scene = Scene::parse(&glb);
    let blob = scene.gltf.blob.as_deref().unwrap();
    let mesh = scene.node("object_mesh").mesh().unwrap();
    let indices: usize = mesh
        .primitives()
        .map(|p| {
            p.reader(|_| Some(blob))
                .read_indices()
                .unwrap()
                .into_u32()
                .count()
        })
        .sum();
    assert_eq!(indices, 3 * triangles);
    let bad = oneshot(
        &state,
        "GET",
        "/v1/objects/builtin:mug/mesh?format=ply",
        &[],
        vec![],
    )
    .await;
    assert_eq!(
        (bad.status, bad.json_type().as_str()),
        (400, "urn:graspd:problem:bad-query")
    );
    let missing = oneshot(&state, "GET", "/v1/objects/builtin:nope/mesh", &[], vec![]).await;
    assert_eq!(missing.status, 404);
}

#[tokio::test]
async fn a_scene_search_draws_every_obstacle_where_it_stands_with_its_refusals() {
    let state = state();
    let body = serde_json::json!({
        "object": "builtin:box",
        "object_pose": {"frame_id": "world", "position": [0.5, 0.0, 0.7205], "quaternion": [0, 0, 0, 1]},
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 2000, "seed": 1, "top_k": 3},
        "scene": {"obstacles": [
            {"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, 0.70]}},
            {"name": "wall", "box": {"size": [0.02, 0.5, 0.3]}, "pose": {"position": [0.58, 0, 0.85]}},
            {"cylinder": {"radius": 0.02, "height": 0.1}, "pose": {"position": [0.5, 0.15, 0.75]}},
            {"sphere": {"radius": 0.03}, "pose": {"position": [0.4, -0.15, 0.75]}},
            {"name": "cloud", "points": {"points": [[0.5, -0.2, 0.71], [0.51, -0.2, 0.71], [0.5, -0.21, 0.72]]}}
        ], "objects": [{"object": "builtin:can", "name": "can", "pose": {"position": [0.35, 0.12, 0.7615]}}]}
    });
    let json = post(&state, "/v1/search", &body, "application/json")
        .await
        .json();
    let scene = Scene::parse(&post(&state, "/v1/search", &body, GLB).await);
    let names: Vec<String> = (0..6).map(|i| format!("obstacle_{i}")).collect();
    assert_eq!(scene.children("scene"), names);
    for (i, o) in json["stats"]["by_obstacle"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let extras = scene.extras(&names[i]);
        assert_eq!(
            (&extras["name"], &extras["refused"]),
            (&o["obstacle"], &o["refused"]),
            "{i}"
        );
    }
    // Each shape where the scene puts it (the root's frame is the planning frame).
    let wall = scene.positions("obstacle_1_shape");
    assert!(
        close(mean(&wall), [0.58, 0.0, 0.85], 1e-6),
        "{:?}",
        mean(&wall)
    );
    assert!(
        wall.iter()
            .all(|p| (p[0] - 0.58).abs() <= 0.0100001 && p[2] >= 0.6999 && p[2] <= 0.0001 + 1.0)
    );
    let ball = scene.positions("obstacle_3_shape");
    assert!(ball.iter().all(|p| {
        let d = ((p[0] - 0.4).powi(2) + (p[1] + 0.15).powi(2) + (p[2] - 0.75).powi(2)).sqrt();
        (d - 0.03).abs() < 1e-4
    }));
    let table = scene.positions("obstacle_0_shape");
    assert!(
        table
            .iter()
            .all(|p| p[2] <= 0.70 + 1e-6 && p[2] >= 0.70 - 0.0011),
        "a slab under the table top"
    );
    // The cloud: its voxel centres (5 mm), as points.
    let cloud = scene.positions("obstacle_4_shape");
    assert_eq!(cloud.len(), 3);
    let sensed = [[0.5, -0.2, 0.71], [0.51, -0.2, 0.71], [0.5, -0.21, 0.72]];
    for p in &cloud {
        // A cell centre lies within half a cell of the point it holds, on each axis.
        assert!(sensed.iter().any(|q| close(*p, *q, 0.0025 + 1e-6)), "{p:?}");
    }
    assert_eq!(scene.extras("obstacle_4")["shape"], "points");
    let can = scene.positions("obstacle_5_shape");
    assert!(
        close(mean(&can), [0.35, 0.12, 0.7615], 0.01),
        "{:?}",
        mean(&can)
    );
}
