//! Searches in scenes built from real parts (the YCB scans of `tests/fixtures/scans`): a
//! part on a table, a part in a bin beside three others, a part under a shelf, and the
//! same bin seen only as a depth camera's points. Every returned grasp is checked
//! independently (`scene_check`): the jaw rebuilt from its description, tested with
//! parry3d against every obstacle at the grasp and every 5 mm of its approach and
//! retreat.

use super::scene_check::{self as check, JawGrasp, Solid, depth_camera, scan, solids, v3};
use crate::util;
use base64::Engine;
use graspd::api::AppState;
use graspd::force::Vec3;
use graspd::hand::builtin as hands;
use graspd::object::PreparedObject;
use graspd::service::Config;
use graspd::wire::search::SearchLimits;
use nalgebra::{Isometry3, Point3};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

pub const SCANS: [&str; 4] = [
    "banana_011",
    "mustard_bottle_006",
    "power_drill_035",
    "scissors_037",
];
const ROBOTIQ: &str = "builtin:robotiq-2f-85";
/// The clearance every scene here keeps (the default).
const CLEARANCE: f64 = 0.005;

/// A service with the four scans uploaded, and the scans loaded independently.
pub struct Bench {
    pub state: AppState,
    /// Each scan's id in the service.
    pub id: BTreeMap<&'static str, String>,
    objects: BTreeMap<String, Arc<PreparedObject>>,
}

/// The shared service of the scene and pad tests, built once.
pub fn bench() -> &'static Bench {
    static BENCH: OnceLock<Bench> = OnceLock::new();
    BENCH.get_or_init(|| {
        let state = util::ready_state(Config::default());
        let (mut id, mut objects) = (BTreeMap::new(), BTreeMap::new());
        for name in SCANS {
            let stored = util::object::put_scan(&state.service.objects, name);
            let key = stored.detail.summary.id.clone();
            objects.insert(key.clone(), scan(name));
            id.insert(name, key);
        }
        Bench { state, id, objects }
    })
}

impl Bench {
    pub fn object(&self, name: &str) -> &Arc<PreparedObject> {
        &self.objects[&self.id[name]]
    }

    /// The answer of `/v1/search`, as JSON, with `elapsed_ms` zeroed.
    pub fn search(&self, request: &Value) -> Value {
        let r = graspd::service::search::run(
            request.to_string().as_bytes(),
            &*self.state.service,
            &SearchLimits::default(),
        )
        .unwrap_or_else(|e| panic!("search refused: {e:?}"));
        let mut v = serde_json::to_value(r).unwrap();
        v["stats"]["elapsed_ms"] = 0.into();
        v
    }

    /// The pose check of `/v1/evaluate` (hand and poses), as JSON.
    pub fn check_poses(&self, request: &Value) -> Value {
        let r = graspd::service::poses::run(request.to_string().as_bytes(), &*self.state.service)
            .unwrap_or_else(|e| panic!("pose check refused: {e:?}"));
        serde_json::to_value(r).unwrap()
    }
}

/// The pose that stands scan `name` on the plane z = `floor` at (x, y), 0.5 mm above.
fn standing(name: &str, x: f64, y: f64, floor: f64) -> Value {
    let (lo, _) = bench().object(name).aabb();
    json!({"position": [x, y, floor - lo.z + 0.0005], "quaternion": [0, 0, 0, 1]})
}

/// A scan's centre of mass, taken as its vertices' mean (a scan is an open surface: it
/// has no volume to take it from).
pub fn com(name: &str) -> [f64; 3] {
    let (verts, _) = bench().object(name).mesh();
    let sum = verts.iter().fold(Vec3::zeros(), |a, v| a + v) / verts.len() as f64;
    [sum.x, sum.y, sum.z]
}

fn object_pose(pose: &Value) -> Value {
    let mut p = pose.clone();
    p["frame_id"] = "world".into();
    p
}

/// A Robotiq search on `name` at `pose` in `scene` (`Value::Null`: none).
fn request(name: &str, pose: &Value, scene: Value, top_k: usize) -> Value {
    let mut r = json!({
        "object": bench().id[name],
        "object_pose": object_pose(pose),
        "load": {"mass": 0.3, "com": com(name)},
        "hand": {"gripper": ROBOTIQ, "mu": 0.8},
        "search": {"candidates": 3000, "seed": 5, "top_k": top_k}
    });
    if !scene.is_null() {
        r["scene"] = scene;
    }
    r
}

fn table() -> Value {
    json!({"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, 0]}})
}

fn grasps(answer: &Value) -> &Vec<Value> {
    answer["grasps"].as_array().unwrap()
}

fn approaches(answer: &Value) -> Vec<Vec3> {
    grasps(answer).iter().map(|g| v3(&g["approach"])).collect()
}

fn refused_by(answer: &Value, obstacle: &str) -> u64 {
    answer["stats"]["by_obstacle"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["obstacle"] == obstacle)
        .map_or_else(
            || panic!("no obstacle {obstacle} in {}", answer["stats"]),
            |o| o["refused"].as_u64().unwrap(),
        )
}

/// Every returned grasp of `answer` clear of `scene` by the independent check.
fn assert_clear(answer: &Value, name: &str, pose: &Value, scene: &Value, skip: &[&str]) {
    let b = bench();
    let d = hands::get("robotiq-2f-85").unwrap();
    let solids = solids(scene, &b.objects);
    let object_pose = check::iso(Some(pose));
    for (i, g) in grasps(answer).iter().enumerate() {
        let found = check::breaches(
            &d,
            &JawGrasp::of(g),
            &solids,
            CLEARANCE,
            b.object(name),
            &object_pose,
            skip,
            1e-3,
        );
        assert!(
            found.is_empty(),
            "{name}: grasp {i} breaches the scene: {found:?}"
        );
        let sc = &g["scene"];
        assert!(
            sc["min_distance"].as_f64().unwrap() >= CLEARANCE - 1e-9,
            "grasp {i}: {sc}"
        );
    }
}

#[test]
fn nothing_approaches_a_part_from_under_its_table() {
    let pose = standing("banana_011", 0.4, 0.0, 0.0);
    let scene = json!({"obstacles": [table()]});
    let on_table = bench().search(&request("banana_011", &pose, scene.clone(), 30));
    assert!(!grasps(&on_table).is_empty(), "hint {}", on_table["hint"]);
    assert!(refused_by(&on_table, "table") > 0);
    assert_clear(&on_table, "banana_011", &pose, &scene, &[]);
    // Asked for approaches from below only: they exist in free space, and the table
    // refuses every one of them, saying so.
    let from_below = |scene: Value| {
        let mut r = request("banana_011", &pose, scene, 10);
        r["filters"] = json!({"approach_cone": {"axis": [0, 0, 1], "half_angle_deg": 60}});
        bench().search(&r)
    };
    let free = from_below(Value::Null);
    assert!(!grasps(&free).is_empty(), "hint {}", free["hint"]);
    let blocked = from_below(scene);
    assert!(grasps(&blocked).is_empty(), "{:?}", approaches(&blocked));
    let hint = blocked["hint"].as_str().unwrap();
    assert!(hint.contains("'table' refused the most poses"), "{hint}");
}

#[test]
fn a_shelf_above_the_part_refuses_top_approaches() {
    let pose = standing("banana_011", 0.4, 0.0, 0.0);
    let top = pose["position"][2].as_f64().unwrap() + bench().object("banana_011").aabb().1.z;
    let board = json!({"name": "shelf", "box": {"size": [0.6, 0.6, 0.01]},
                       "pose": {"position": [0.4, 0.0, top + 0.03 + 0.005]}});
    let open = bench().search(&request(
        "banana_011",
        &pose,
        json!({"obstacles": [table()]}),
        30,
    ));
    assert!(
        approaches(&open).iter().any(|a| a.z < -0.7),
        "{:?}",
        approaches(&open)
    );
    let scene = json!({"obstacles": [table(), board]});
    let shelved = bench().search(&request("banana_011", &pose, scene.clone(), 30));
    assert!(
        approaches(&shelved).iter().all(|a| a.z >= -0.7),
        "{:?}",
        approaches(&shelved)
    );
    assert!(refused_by(&shelved, "shelf") > 0, "{}", shelved["stats"]);
    if grasps(&shelved).is_empty() {
        let hint = shelved["hint"].as_str().unwrap();
        assert!(
            hint.contains("'shelf'") || hint.contains("'table'"),
            "{hint}"
        );
    }
    assert_clear(&shelved, "banana_011", &pose, &scene, &[]);
}

/// The bin, a tote 80 mm deep: floor and four walls as boxes, the power drill standing
/// at the origin with its +x side 30 mm from a wall, and three neighbours 25 mm from it
/// (`shift` moves them along x).
fn bin(shift: f64) -> Value {
    let (x0, x1, y0, y1, h) = (-0.215, 0.13, -0.178, 0.211, 0.08);
    let (cx, cy, sx, sy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0, x1 - x0, y1 - y0);
    let wall = |name: &str, c: [f64; 3], s: [f64; 3]| json!({"name": name, "box": {"size": s}, "pose": {"position": c}});
    let neighbour = |name: &str, x: f64, y: f64| json!({"object": bench().id[name], "name": name, "pose": standing(name, x + shift, y, 0.0)});
    json!({
        "obstacles": [
            wall("floor", [cx, cy, -0.005], [sx + 0.01, sy + 0.01, 0.01]),
            wall("wall +x", [x1, cy, h / 2.0], [0.01, sy, h]),
            wall("wall -x", [x0, cy, h / 2.0], [0.01, sy, h]),
            wall("wall +y", [cx, y1, h / 2.0], [sx, 0.01, h]),
            wall("wall -y", [cx, y0, h / 2.0], [sx, 0.01, h]),
        ],
        "objects": [
            {"object": bench().id[PART], "name": GRASPED, "pose": standing(PART, 0.0, 0.0, 0.0)},
            neighbour("mustard_bottle_006", -0.1466, 0.02),
            neighbour("banana_011", -0.01, 0.16),
            neighbour("scissors_037", 0.0, -0.1154),
        ]
    })
}

/// The part grasped in the bin.
const PART: &str = "power_drill_035";
const NEIGHBOURS: [&str; 3] = ["mustard_bottle_006", "banana_011", "scissors_037"];
const GRASPED: &str = "drill (grasped)";

#[test]
fn in_a_bin_the_walls_and_neighbours_refuse_what_would_hit_them() {
    let pose = standing(PART, 0.0, 0.0, 0.0);
    let free = bench().search(&request(PART, &pose, Value::Null, 40));
    assert!(
        approaches(&free).iter().any(|a| a.x < -0.7),
        "from the +x side: {:?}",
        approaches(&free)
    );
    let scene = bin(0.0);
    let binned = bench().search(&request(PART, &pose, scene.clone(), 40));
    assert!(!grasps(&binned).is_empty(), "hint {}", binned["hint"]);
    // The wall 30 mm from the +x face leaves no room for a hand coming from there.
    assert!(
        approaches(&binned).iter().all(|a| a.x >= -0.7),
        "{:?}",
        approaches(&binned)
    );
    assert!(refused_by(&binned, "wall +x") > 0, "{}", binned["stats"]);
    // The grasped part is listed among the clutter and skipped: it refuses nothing.
    assert_eq!(refused_by(&binned, GRASPED), 0);
    let by_neighbours: u64 = NEIGHBOURS.iter().map(|n| refused_by(&binned, n)).sum();
    assert!(by_neighbours > 0, "{}", binned["stats"]);
    assert_clear(&binned, PART, &pose, &scene, &[GRASPED]);

    // With the neighbours moved a metre away, grasps they would have hit come back.
    let moved = bench().search(&request(PART, &pose, bin(1.0), 40));
    let neighbours_then = solids(&scene, &bench().objects)
        .into_iter()
        .filter(|(l, _)| NEIGHBOURS.contains(&l.as_str()))
        .collect::<Vec<_>>();
    let d = hands::get("robotiq-2f-85").unwrap();
    let back = grasps(&moved)
        .iter()
        .filter(|g| {
            let found = check::breaches(
                &d,
                &JawGrasp::of(g),
                &neighbours_then,
                CLEARANCE,
                bench().object(PART),
                &check::iso(Some(&pose)),
                &[],
                1e-3,
            );
            !found.is_empty()
        })
        .count();
    assert!(
        back > 0,
        "no returned grasp would have met the neighbours where they stood"
    );
    assert!(grasps(&moved).len() >= grasps(&binned).len());
}

#[test]
fn every_grasp_found_in_a_scene_passes_the_pose_check_in_it() {
    let pose = standing(PART, 0.0, 0.0, 0.0);
    let scene = bin(0.0);
    let answer = bench().search(&request(PART, &pose, scene.clone(), 20));
    let poses: Vec<Value> = grasps(&answer).iter().map(check::tcp_pose_json).collect();
    assert!(!poses.is_empty());
    let checked = bench().check_poses(&json!({
        "object": bench().id[PART], "object_pose": object_pose(&pose),
        "hand": ROBOTIQ, "mu": 0.8, "load": {"mass": 0.3, "com": com(PART)}, "scene": scene, "poses": poses
    }));
    for (r, g) in checked["results"]
        .as_array()
        .unwrap()
        .iter()
        .zip(grasps(&answer))
    {
        assert_eq!(r["status"], "ok", "{r}");
        // The same nearest obstacle at the same distance (the pose read back through
        // its decimal form moves the hand by round-off, 1e-16 m).
        assert_eq!(r["scene"]["nearest"], g["scene"]["nearest"]);
        let (a, b) = (
            r["scene"]["min_distance"].as_f64().unwrap(),
            g["scene"]["min_distance"].as_f64().unwrap(),
        );
        assert!(
            (a - b).abs() < 1e-12,
            "the same distance to the scene: {a} vs {b}"
        );
    }
    // And the same poses in a scene they do not fit: a board just above the bottle.
    let top = pose["position"][2].as_f64().unwrap() + bench().object(PART).aabb().1.z;
    let lid = json!({"obstacles": [{"name": "lid", "box": {"size": [1, 1, 0.01]}, "pose": {"position": [0, 0, top + 0.011]}}]});
    let blocked = bench().check_poses(&json!({
        "object": bench().id[PART], "object_pose": object_pose(&pose),
        "hand": ROBOTIQ, "mu": 0.8, "load": {"mass": 0.3, "com": com(PART)}, "scene": lid,
        "poses": grasps(&answer).iter().map(check::tcp_pose_json).collect::<Vec<_>>()
    }));
    let statuses: Vec<&str> = blocked["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["status"].as_str().unwrap())
        .collect();
    assert!(
        statuses
            .iter()
            .any(|s| ["scene_collision", "approach_blocked", "retreat_blocked"].contains(s)),
        "{statuses:?}"
    );
}

#[test]
fn a_scene_gives_the_same_bytes_whatever_the_threads_and_stored_or_inline() {
    let pose = standing(PART, 0.0, 0.0, 0.0);
    let req = request(PART, &pose, bin(0.0), 8);
    let run = |threads: usize, req: &Value| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| bench().search(req)).to_string()
    };
    let one = run(1, &req);
    assert_eq!(one, run(2, &req));
    assert_eq!(one, run(3, &req));
    let spec = serde_json::from_value(bin(0.0)).unwrap();
    let (put, _) = bench()
        .state
        .service
        .scenes
        .put(spec, &*bench().state.service)
        .unwrap();
    let mut stored = req.clone();
    stored["scene"] = format!("scene:{}", put.id).into();
    assert_eq!(one, run(2, &stored));
    // An empty scene is no scene, byte for byte.
    let bare = request(PART, &pose, Value::Null, 8);
    let mut empty = bare.clone();
    empty["scene"] = json!({"obstacles": [], "objects": []});
    assert_eq!(run(2, &bare), run(2, &empty));
}

/// The bin's solids in the planning frame, for the camera: walls, the grasped part
/// (index 5) and the neighbours.
fn bin_targets(scene: &Value, pose: &Value) -> Vec<Solid> {
    let mut out: Vec<Solid> = solids(scene, &bench().objects)
        .into_iter()
        .filter(|(l, _)| l != GRASPED)
        .map(|(_, s)| s)
        .collect();
    out.insert(
        5,
        Solid::Mesh(check::iso(Some(pose)), bench().object(PART).clone()),
    );
    out
}

#[test]
fn a_depth_cameras_points_keep_the_hand_off_what_it_saw() {
    let pose = standing(PART, 0.0, 0.0, 0.0);
    let targets = bin_targets(&bin(0.0), &pose);
    let refs: Vec<&Solid> = targets.iter().collect();
    let hits = depth_camera(&Vec3::new(-0.04, 0.015, 0.8), 320, 240, 420.0, &refs);
    assert!(hits.len() > 40_000, "{}", hits.len());
    let mut bytes = Vec::with_capacity(hits.len() * 12);
    for (p, _) in &hits {
        for k in 0..3 {
            bytes.extend((p[k] as f32).to_le_bytes());
        }
    }
    let cloud = base64::engine::general_purpose::STANDARD.encode(&bytes);
    let scene = json!({"obstacles": [{"name": "camera", "points": {"points_f32": cloud}}]});
    let answer = bench().search(&request(PART, &pose, scene, 30));
    assert!(!grasps(&answer).is_empty(), "hint {}", answer["hint"]);
    assert!(refused_by(&answer, "camera") > 0, "{}", answer["stats"]);
    assert!(
        approaches(&answer).iter().all(|a| a.x >= -0.7),
        "the +x wall was seen: {:?}",
        approaches(&answer)
    );
    // The points the camera saw of everything but the grasped part, less those within
    // the service's margin of the part (two voxels, plus a cell's reach): none within
    // the clearance of the hand, wherever in its voxel a point lay.
    let object = bench().object(PART);
    let to_object = check::iso(Some(&pose)).inverse();
    let margin = 2.0 * 0.005 + 0.005 * 3f64.sqrt() / 2.0;
    let seen: Vec<Vec3> = hits
        .iter()
        .filter(|(_, k)| *k != 5)
        .map(|(p, _)| Vec3::new(p.x as f32 as f64, p.y as f32 as f64, p.z as f32 as f64))
        .filter(|p| {
            let q = (to_object * Point3::from(*p)).coords;
            let d = parry3d_f64::query::PointQuery::distance_to_point(
                object.trimesh(),
                &parry3d_f64::math::Pose::IDENTITY,
                parry3d_f64::math::Vector::new(q.x, q.y, q.z),
                true,
            );
            d > margin
        })
        .collect();
    let d = hands::get("robotiq-2f-85").unwrap();
    let object_pose = check::iso(Some(&pose));
    for (i, g) in grasps(&answer).iter().enumerate() {
        let jaw = JawGrasp::of(g);
        let near: Vec<Vec3> = seen
            .iter()
            .filter(|p| (*p - jaw.tcp.translation.vector).norm() < 0.3)
            .copied()
            .collect();
        let found = check::breaches(
            &d,
            &jaw,
            &[("camera".into(), Solid::Points(near))],
            CLEARANCE,
            object,
            &object_pose,
            &[],
            1e-3,
        );
        assert!(found.is_empty(), "grasp {i}: {found:?}");
    }
}

#[test]
fn a_multi_finger_hand_keeps_its_palm_and_fingertips_off_the_table() {
    let pose = standing(PART, 0.3, 0.0, 0.0);
    let mut req = request(PART, &pose, json!({"obstacles": [table()]}), 10);
    req["hand"] = json!({"gripper": "builtin:barrett-bh8", "mu": 0.8});
    let answer = bench().search(&req);
    assert!(!grasps(&answer).is_empty(), "hint {}", answer["hint"]);
    let d = hands::get("barrett-bh8").unwrap();
    for g in grasps(&answer) {
        let palm = check::iso(Some(&g["pose"]));
        // The palm box, from the description: palm.x by palm.y across, palm.z behind the
        // palm face (its frame's z = 0).
        let half = Vec3::new(d.palm.x / 2.0, d.palm.y / 2.0, d.palm.z / 2.0);
        let centre = palm * Isometry3::translation(0.0, 0.0, -d.palm.z / 2.0);
        let floor = Solid::Plane {
            normal: Vec3::z(),
            point: Vec3::zeros(),
        };
        assert!(
            check::gap(&floor, &centre, &half) >= CLEARANCE - 1e-9,
            "{}",
            g["pose"]
        );
        for tip in g["fingertips"].as_array().unwrap() {
            assert!(v3(&tip["position"]).z >= CLEARANCE - 1e-9, "{tip}");
        }
    }
}
