//! What a scene costs: a Robotiq search of 10,000 candidates on a YCB power drill standing
//! in a tote, with a table plane, the tote's five boxes, four neighbouring YCB parts and
//! a 100,000-point cloud of the tote (a stored scene, so resolved once, as a planner
//! that searches one bin many times uses it), against the same search without a scene;
//! and voxelising 100,000 points. And what a multi-finger hand's URDF links cost: the
//! Allegro as Drake ships it (`tests/fixtures/models/allegro_drake`), checked with its
//! links against the same description's box model (same workspaces), on the built-in can.
//!
//! Run with `cargo bench --bench scene`.

use criterion::{Criterion, criterion_group, criterion_main};
use graspd::force::Vec3;
use graspd::scene::Cloud;
use graspd::service::{Limits, Service};
use graspd::wire::search::SearchLimits;
use serde_json::{Value, json};
use std::hint::black_box;

const SCANS: [&str; 4] = [
    "banana_011",
    "mustard_bottle_006",
    "power_drill_035",
    "scissors_037",
];

/// A 100,000-point cloud of the tote: its floor on a 1.2 mm grid and its walls' inner
/// faces, as a camera above it would see them (a little noise, deterministic).
fn tote_cloud() -> Vec<Vec3> {
    let (x0, x1, y0, y1) = (-0.21, 0.125, -0.173, 0.206);
    let mut out = Vec::with_capacity(100_000);
    let mut k = 0u64;
    let mut noise = || {
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((k >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.002
    };
    let step = 0.0012;
    let (nx, ny) = (((x1 - x0) / step) as usize, ((y1 - y0) / step) as usize);
    for i in 0..nx {
        for j in 0..ny {
            out.push(Vec3::new(
                x0 + i as f64 * step,
                y0 + j as f64 * step,
                noise(),
            ));
        }
    }
    // The walls, 80 mm high, until there are 100,000 points.
    let mut t = 0;
    while out.len() < 100_000 {
        let along = (t % 300) as f64 / 300.0;
        let up = (t / 300 % 60) as f64 / 60.0 * 0.08;
        let p = match t / 18_000 % 4 {
            0 => Vec3::new(x1, y0 + along * (y1 - y0), up),
            1 => Vec3::new(x0, y0 + along * (y1 - y0), up),
            2 => Vec3::new(x0 + along * (x1 - x0), y1, up),
            _ => Vec3::new(x0 + along * (x1 - x0), y0, up),
        };
        out.push(p + Vec3::repeat(noise()));
        t += 1;
    }
    out
}

fn bench_scene(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let service = Service::open(Some(dir.path()), Limits::default()).unwrap();
    let mut id = std::collections::BTreeMap::new();
    let mut floor_of = std::collections::BTreeMap::new();
    for name in SCANS {
        let stored = graspd_test_util::object::put_scan(&service.objects, name);
        floor_of.insert(name, -stored.detail.report.bbox_min[2] + 0.0005);
        id.insert(name, stored.detail.summary.id);
    }
    let at = |name: &str, x: f64, y: f64| json!({"position": [x, y, floor_of[name]], "quaternion": [0, 0, 0, 1]});
    let cloud = tote_cloud();
    let (x0, x1, y0, y1, h) = (-0.215, 0.13, -0.178, 0.211, 0.08);
    let (cx, cy, sx, sy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0, x1 - x0, y1 - y0);
    let wall = |c: [f64; 3], s: [f64; 3]| json!({"box": {"size": s}, "pose": {"position": c}});
    let scene = json!({
        "obstacles": [
            {"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, -0.01]}},
            wall([cx, cy, -0.005], [sx + 0.01, sy + 0.01, 0.01]),
            wall([x1, cy, h / 2.0], [0.01, sy, h]),
            wall([x0, cy, h / 2.0], [0.01, sy, h]),
            wall([cx, y1, h / 2.0], [sx, 0.01, h]),
            wall([cx, y0, h / 2.0], [sx, 0.01, h]),
            {"name": "camera", "points": {"points": cloud.iter().map(|p| [p.x, p.y, p.z]).collect::<Vec<_>>()}}
        ],
        "objects": [
            {"object": id["mustard_bottle_006"], "pose": at("mustard_bottle_006", -0.1466, 0.02)},
            {"object": id["banana_011"], "pose": at("banana_011", -0.01, 0.16)},
            {"object": id["scissors_037"], "pose": at("scissors_037", 0.0, -0.1154)},
            {"object": id["mustard_bottle_006"], "pose": at("mustard_bottle_006", -0.15, -0.11)}
        ]
    });
    let spec = serde_json::from_value(scene).unwrap();
    let (put, _) = service.scenes.put(spec, &*service).unwrap();
    let request = |scene: Option<String>| {
        let mut r = json!({
            "object": id["power_drill_035"],
            "object_pose": {"frame_id": "world", "position": [0.0, 0.0, floor_of["power_drill_035"]], "quaternion": [0, 0, 0, 1]},
            "load": {"mass": 0.3, "com": [0.0, 0.02, 0.08]},
            "hand": {"gripper": "builtin:robotiq-2f-85", "mu": 0.8},
            "search": {"candidates": 10000, "seed": 5, "top_k": 10}
        });
        if let Some(s) = scene {
            r["scene"] = Value::String(s);
        }
        r.to_string().into_bytes()
    };
    let bare = request(None);
    let full = request(Some(format!("scene:{}", put.id)));
    let limits = SearchLimits::default();
    let run = |body: &[u8]| graspd::service::search::run(body, &*service, &limits).unwrap();
    let (a, b) = (run(&bare), run(&full));
    eprintln!(
        "drill: {} grasps without the scene, {} in it (posed {} / {}; refused by the scene {})",
        a.grasps.len(),
        b.grasps.len(),
        a.stats.posed,
        b.stats.posed,
        b.stats.by_obstacle.iter().map(|o| o.refused).sum::<u64>()
    );

    let mut group = c.benchmark_group("scene_search");
    group.sample_size(20);
    group.bench_function("robotiq_10k_drill_no_scene", |bench| {
        bench.iter(|| black_box(run(black_box(&bare))))
    });
    group.bench_function("robotiq_10k_drill_table_tote_4_parts_100k_cloud", |bench| {
        bench.iter(|| black_box(run(black_box(&full))))
    });
    group.finish();

    let mut voxels = c.benchmark_group("scene_cloud");
    voxels.sample_size(20);
    voxels.bench_function("voxelise_100k_points_5mm", |bench| {
        bench.iter(|| black_box(Cloud::voxelise(black_box(cloud.iter().copied()), 0.005)))
    });
    voxels.finish();
}

/// The Allegro from Drake's URDF, with graspd's palm frame on its palm link (as
/// `tests/search/links.rs` gives it), as a JSON description.
fn allegro_urdf() -> Value {
    let urdf =
        include_str!("../tests/fixtures/models/allegro_drake/allegro_hand_description_right.urdf")
            .replace(
                "</robot>",
                r#"<link name="graspd_palm"/><joint name="graspd_palm_joint" type="fixed">
  <parent link="palm_link"/><child link="graspd_palm"/>
  <origin xyz="0.0111 0 -0.0475" rpy="3.141592653589793 -1.5707963267948966 0"/></joint></robot>"#,
            );
    let finger = |name: &str, n: [f64; 3]| json!({"name": name, "pad_normal": n});
    json!({
        "name": "allegro-urdf", "type": "multi_finger", "min_aperture": 0.0, "max_aperture": 0.2,
        "finger_width": 0.0275, "finger_depth": 0.13, "finger_thickness": 0.0196,
        "pad_length": 0.03, "palm": {"x": 0.095, "y": 0.113, "z": 0.0408},
        "max_force": 10.0, "mu": 0.8,
        "fingertips": {"count": 4, "tip_radius": 0.012, "fingers": [
            finger("index", [-1.0, 0.0, -1.0]), finger("middle", [-1.0, 0.0, -1.0]),
            finger("ring", [-1.0, 0.0, -1.0]), finger("thumb", [1.0, 0.0, -1.0])]},
        "urdf": {"xml": urdf, "base_link": "hand_root", "tcp_link": "graspd_palm",
                 "fingertip_links": ["link_3_tip", "link_7_tip", "link_11_tip", "link_15_tip"]}
    })
}

fn bench_finger_links(c: &mut Criterion) {
    let service = Service::open(None, Limits::default()).unwrap();
    let links = allegro_urdf();
    // The same hand as the box model: the workspaces the URDF gave, no urdf block.
    let mut boxes = serde_json::to_value(
        graspd::hand::HandDescription::from_json(links.to_string().as_bytes()).unwrap(),
    )
    .unwrap();
    boxes.as_object_mut().unwrap().remove("urdf");
    let request = |hand: &Value| {
        json!({
            "object": "builtin:can", "load": {"mass": 0.05},
            "hand": {"gripper": hand, "mu": 0.8, "fingers": 3},
            "search": {"candidates": 3000, "seed": 5, "top_k": 5}
        })
        .to_string()
        .into_bytes()
    };
    let (with_links, with_boxes) = (request(&links), request(&boxes));
    let limits = SearchLimits::default();
    let run = |body: &[u8]| graspd::service::search::run(body, &*service, &limits).unwrap();
    let mut group = c.benchmark_group("finger_links");
    group.sample_size(20);
    group.bench_function("allegro_urdf_can_3k_box_model", |bench| {
        bench.iter(|| black_box(run(black_box(&with_boxes))))
    });
    group.bench_function("allegro_urdf_can_3k_links", |bench| {
        bench.iter(|| black_box(run(black_box(&with_links))))
    });
    group.finish();
}

criterion_group!(benches, bench_scene, bench_finger_links);
criterion_main!(benches);
