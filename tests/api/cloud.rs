//! Point clouds and depth images over HTTP: uploads in every format, the report's
//! numbers, refusals as problem+json, the record rebuilt to the same id after a
//! restart, and a search on what the camera saw.

use crate::util;
use graspd::force::Vec3;
use graspd::service::Config;
use util::camera::{Camera, as_f32, pcd_binary, png8, with_outliers, xyz_text};
use util::contract::Contract;
use util::{MULTIPART, TestServer, multipart};

const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];

fn server(dir: &tempfile::TempDir) -> TestServer {
    TestServer::start(Config {
        data_dir: Some(dir.path().to_path_buf()),
        ..Config::default()
    })
}

#[test]
fn clouds_and_depth_images_upload_search_and_survive_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let c = Contract::load();
    let truth = util::object::scan("mustard_bottle_006");
    let (lo, hi) = truth.aabb();
    let cam = Camera::ring((lo + hi) / 2.0, 0.5, 35.0, 20.0, 1).remove(0);
    let depth = cam.render(&truth, 1e-3, 9);
    let points = as_f32(&with_outliers(cam.points(&depth), 0.01, 0.03, 9));
    let eye = cam.origin().map(|v| v as f32 as f64);

    let s = server(&dir);
    let r = s.call(
        "POST",
        "/v1/objects?format=pcd&name=mustard-seen",
        OCTET,
        &pcd_binary(&points, eye),
    );
    c.check("POST", "/v1/objects", &r);
    assert_eq!(r.status, 201, "{}", r.text());
    let v = r.json();
    let id = v["id"].as_str().unwrap().to_owned();
    let cloud = &v["report"]["cloud"];
    assert_eq!(cloud["points_read"], points.len());
    assert_eq!(cloud["orientation"], "viewpoint");
    assert!(
        cloud["observed_fraction"].as_f64().unwrap() > 0.15,
        "{cloud}"
    );
    assert!(cloud["distance_p95"].as_f64().unwrap() < 3e-3, "{cloud}");
    for k in 0..3 {
        assert!(
            (cloud["viewpoint"][k].as_f64().unwrap() - eye[k]).abs() < 1e-9,
            "{cloud}"
        );
    }
    // The same points as text, with the viewpoint in the query: the same object.
    let q = format!(
        "/v1/objects?format=xyz&viewpoint={},{},{}",
        eye.x, eye.y, eye.z
    );
    let r = s.call("POST", &q, OCTET, &xyz_text(&points));
    assert_eq!(
        (r.status, r.json()["id"].as_str()),
        (200, Some(id.as_str())),
        "{}",
        r.text()
    );

    // A depth image with its camera and mask.
    let png = cam.depth_png(&depth, 1e-4);
    let mask: Vec<u8> = depth.iter().map(|z| if *z > 0.0 { 1 } else { 0 }).collect();
    let mask = png8(cam.width, cam.height, &mask);
    let (k, pose) = (cam.intrinsics_json(), cam.pose_json());
    let parts = [
        ("depth", png.as_slice()),
        ("intrinsics", k.as_bytes()),
        ("camera_pose", pose.as_bytes()),
        ("mask", mask.as_slice()),
    ];
    let r = s.call(
        "POST",
        "/v1/objects?format=depth&depth_scale=0.0001",
        MULTIPART,
        &multipart(&parts),
    );
    c.check("POST", "/v1/objects", &r);
    assert_eq!(r.status, 201, "{}", r.text());
    let depth_id = r.json()["id"].as_str().unwrap().to_owned();
    assert_eq!(r.json()["report"]["cloud"]["source"], "depth");

    // A search on what one camera saw: a jaw finds few pairs of seen places to pinch
    // (the hint says why when it finds none); on the inferred surface too, it does, and
    // every contact says where it lies. A gravity load without mass is refused.
    let search = |s: &TestServer, id: &str, load: serde_json::Value, on: &str| {
        let body = serde_json::json!({
            "object": id, "hand": "builtin:robotiq-2f-85", "load": load,
            "search": {"candidates": 2000, "top_k": 5, "seed": 1, "contacts_on": on}
        });
        s.call(
            "POST",
            "/v1/search",
            &[("content-type", "application/json")],
            body.to_string().as_bytes(),
        )
    };
    let r = search(&s, &id, serde_json::json!({"mass": 0.4}), "observed");
    c.check("POST", "/v1/search", &r);
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    assert!(
        v["stats"]["rejected"]["inferred_surface"].as_u64() > Some(0),
        "{v}"
    );
    for g in v["grasps"].as_array().unwrap() {
        assert!(
            g["contacts"]
                .as_array()
                .unwrap()
                .iter()
                .all(|c| c["observed"] == true),
            "{g}"
        );
    }
    if v["grasps"].as_array().unwrap().is_empty() {
        assert!(v["hint"].as_str().unwrap().contains("did not see"), "{v}");
    }
    let r = search(&s, &id, serde_json::json!({"mass": 0.4}), "any");
    c.check("POST", "/v1/search", &r);
    let v = r.json();
    let grasps = v["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{v}");
    assert!(
        v["stats"]["rejected"].get("inferred_surface").is_none(),
        "{v}"
    );
    let flags = |g: &serde_json::Value| {
        g["contacts"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["observed"].is_boolean())
    };
    assert!(grasps.iter().all(flags), "{v}");
    let r = search(&s, &id, serde_json::json!({}), "observed");
    assert_eq!(r.status, 422, "{}", r.text());
    assert!(r.text().contains("mass"), "{}", r.text());
    drop(s);

    // Restarted on the same data directory: both records rebuild to their ids.
    let s = server(&dir);
    for want in [&id, &depth_id] {
        let r = s.get(&format!("/v1/objects/{want}"));
        assert_eq!(r.status, 200, "{}", r.text());
        assert_eq!(r.json()["id"].as_str(), Some(want.as_str()));
        let f = r.json()["format"].clone();
        assert!(f == "pcd" || f == "depth", "{f}");
    }
}

#[test]
fn bad_clouds_are_problems_that_say_what_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let c = Contract::load();
    let s = server(&dir);
    let plane: Vec<Vec3> = (0..900)
        .map(|i| Vec3::new((i % 30) as f64 * 2e-3, (i / 30) as f64 * 2e-3, 0.5))
        .collect();
    let few: Vec<Vec3> = plane[..40].to_vec();
    // A box of points and a blob of 40 two thousand kilometres off: the blob's points
    // are each other's neighbours, so the outlier test keeps them (as a fuzzer found).
    let far: Vec<Vec3> = (0..600)
        .map(|i| {
            Vec3::new(
                (i % 10) as f64 * 5e-3,
                (i / 10 % 10) as f64 * 5e-3,
                (i / 100) as f64 * 5e-3,
            )
        })
        .chain((0..40).map(|i| {
            Vec3::new(
                2e6 + (i % 4) as f64 * 5e-3,
                (i / 4 % 5) as f64 * 5e-3,
                (i / 20) as f64 * 5e-3,
            )
        }))
        .collect();
    let intrinsics = br#"{"fx": 0, "fy": 500, "cx": 4, "cy": 4}"#;
    let depth = util::camera::png16(8, 8, &[1000; 64]);
    let cases: Vec<(String, &[(&str, &str)], Vec<u8>, u16, &str)> = vec![
        (
            "/v1/objects?format=xyz".into(),
            OCTET,
            xyz_text(&plane),
            422,
            "one plane",
        ),
        (
            "/v1/objects?format=xyz".into(),
            OCTET,
            xyz_text(&few),
            422,
            "40 usable points",
        ),
        (
            "/v1/objects?format=xyz".into(),
            OCTET,
            xyz_text(&far),
            422,
            "the points span 2000000.015 m across, above the 1 km maximum",
        ),
        (
            "/v1/objects?format=xyz".into(),
            OCTET,
            b"nan nan nan\n".repeat(150),
            422,
            "NaN",
        ),
        (
            "/v1/objects?format=xyz&viewpoint=1,2".into(),
            OCTET,
            xyz_text(&plane),
            400,
            "viewpoint",
        ),
        (
            "/v1/objects?format=stl&viewpoint=1,2,3".into(),
            OCTET,
            b"solid x".to_vec(),
            400,
            "viewpoint",
        ),
        (
            "/v1/objects?format=xyz&crease_angle_deg=20".into(),
            OCTET,
            xyz_text(&plane),
            400,
            "crease",
        ),
        (
            "/v1/objects?format=depth&crease_angle_deg=20".into(),
            MULTIPART,
            multipart(&[("depth", &depth)]),
            400,
            "crease",
        ),
        (
            "/v1/objects?format=depth".into(),
            MULTIPART,
            multipart(&[("depth", &depth), ("intrinsics", intrinsics)]),
            422,
            "fx = 0",
        ),
        (
            "/v1/objects?format=depth".into(),
            MULTIPART,
            multipart(&[
                ("depth", &png8(8, 8, &[3; 64])),
                ("intrinsics", br#"{"fx":1,"fy":1,"cx":0,"cy":0}"#),
            ]),
            422,
            "16",
        ),
        (
            "/v1/objects?format=depth".into(),
            MULTIPART,
            multipart(&[("depth", &depth)]),
            422,
            "intrinsics",
        ),
    ];
    for (path, headers, body, status, says) in cases {
        let r = s.call("POST", &path, headers, &body);
        c.check("POST", "/v1/objects", &r);
        assert_eq!(r.status, status, "{path}: {}", r.text());
        assert!(r.text().contains(says), "{path}: {}", r.text());
        assert_eq!(
            r.header("content-type"),
            Some("application/problem+json"),
            "{path}"
        );
    }
}

/// What share of the grasps found on a part's cloud hold when their poses are checked
/// on the part's true mesh, for `views` cameras, over both hands.
fn transfer(s: &TestServer, part: &str, views: usize, contacts_on: &str) -> (usize, usize) {
    let truth = util::object::scan(part);
    let (lo, hi) = truth.aabb();
    let az = std::env::var("AZ")
        .ok()
        .and_then(|a| a.parse().ok())
        .unwrap_or(20.0);
    let el = std::env::var("EL")
        .ok()
        .and_then(|a| a.parse().ok())
        .unwrap_or(35.0);
    let cams = Camera::ring((lo + hi) / 2.0, 0.5, el, az, views);
    let mut points = Vec::new();
    for (i, c) in cams.iter().enumerate() {
        points.extend(c.points(&c.render(&truth, 1e-3, 40 + i as u64)));
    }
    let points = as_f32(&with_outliers(points, 0.01, 0.03, 41));
    let eye = cams[0].origin().map(|v| v as f32 as f64);
    let q = if views == 1 {
        "/v1/objects?format=pcd".to_owned()
    } else {
        "/v1/objects?format=pcd&viewpoint=outward".to_owned()
    };
    let r = s.call("POST", &q, OCTET, &pcd_binary(&points, eye));
    assert!(r.status == 201 || r.status == 200, "{part}: {}", r.text());
    let cloud_id = r.json()["id"].as_str().unwrap().to_owned();
    let com = r.json()["com"].clone();
    let r = s.call(
        "POST",
        &format!("/v1/objects?format=obj&name={part}"),
        OCTET,
        &util::object::scan_bytes(part),
    );
    assert!(r.status == 201 || r.status == 200, "{part}: {}", r.text());
    let true_id = r.json()["id"].as_str().unwrap().to_owned();
    let json = [("content-type", "application/json")];
    let (mut held, mut total) = (0, 0);
    for hand in ["builtin:robotiq-2f-85", "builtin:franka-hand"] {
        let body = serde_json::json!({
            "object": cloud_id, "hand": hand, "load": {"mass": 0.3, "com": com},
            "search": {"candidates": std::env::var("CANDIDATES").ok().and_then(|c| c.parse::<u64>().ok()).unwrap_or(3000), "top_k": 5, "seed": 3, "contacts_on": contacts_on}
        });
        let r = s.call("POST", "/v1/search", &json, body.to_string().as_bytes());
        assert_eq!(r.status, 200, "{part} {hand}: {}", r.text());
        let found = r.json();
        let grasps = found["grasps"].as_array().unwrap().clone();
        if contacts_on == "observed" {
            for g in &grasps {
                for c in g["contacts"].as_array().unwrap() {
                    assert!(c["observed"].is_boolean(), "{c}");
                }
            }
        }
        // The search's counts, for the table's reader (TRANSFER_DEBUG=1).
        if std::env::var_os("TRANSFER_DEBUG").is_some() {
            eprintln!(
                "{part} {views} {contacts_on} {hand}: {} grasps, feasible {} posed {} rejected {}",
                grasps.len(),
                found["stats"]["feasible"],
                found["stats"]["posed"],
                found["stats"]["rejected"]
            );
        }
        if grasps.is_empty() {
            let hint = found["hint"].as_str().unwrap_or("");
            if contacts_on == "observed"
                && found["stats"]["rejected"]["inferred_surface"].as_u64() > Some(0)
            {
                assert!(hint.contains("did not see"), "{part} {hand}: {hint}");
            }
            continue;
        }
        let poses: Vec<serde_json::Value> = grasps
            .iter()
            .map(|g| serde_json::json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}))
            .collect();
        let check = serde_json::json!({"object": true_id, "hand": hand, "load": {"mass": 0.3, "com": com}, "poses": poses});
        let r = s.call("POST", "/v1/evaluate", &json, check.to_string().as_bytes());
        assert_eq!(r.status, 200, "{part} {hand}: {}", r.text());
        let results = r.json()["results"].as_array().unwrap().clone();
        total += results.len();
        held += results.iter().filter(|x| x["status"] == "ok").count();
    }
    (held, total)
}

const PARTS: [&str; 5] = [
    "banana_011",
    "mustard_bottle_006",
    "power_drill_035",
    "scissors_037",
    "tomato_soup_can_005",
];

/// Grasps found on what four cameras saw, with the Robotiq and the Franka hand, hold
/// when their poses are checked on the true mesh: at least 80% over the five parts.
/// From one camera under `contacts_on = observed`, a jaw needs both pads on seen
/// surface, which few places offer: what is returned has every contact observed, and
/// when nothing is, the hint says the inferred surface is why.
#[test]
fn grasps_on_a_cloud_hold_on_the_true_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let s = server(&dir);
    let (mut held, mut total) = (0, 0);
    for part in PARTS {
        let (h, t) = transfer(&s, part, 4, "observed");
        held += h;
        total += t;
    }
    assert!(
        total >= 40,
        "only {total} grasps over {} parts",
        PARTS.len()
    );
    assert!(
        held * 100 >= 80 * total,
        "{held} of {total} hold on the true mesh"
    );
}

#[test]
#[ignore = "prints the transfer table"]
fn transfer_table() {
    let dir = tempfile::tempdir().unwrap();
    let s = server(&dir);
    let parts = std::env::var("PART")
        .map(|p| vec![p])
        .unwrap_or(PARTS.map(String::from).to_vec());
    for part in &parts {
        let part = part.as_str();
        for (views, on) in [(1, "observed"), (1, "any"), (4, "observed")] {
            let (held, total) = transfer(&s, part, views, on);
            println!(
                "{part:20} views {views} contacts_on {on:8}: {held}/{total} hold on the true mesh"
            );
        }
    }
}

/// A real sensor file: PCL's milk carton, one Kinect view stored as a binary_compressed
/// PCD in the camera's frame, uploaded as it is and searched.
#[test]
fn a_real_kinect_view_uploads_and_is_searched() {
    let dir = tempfile::tempdir().unwrap();
    let c = Contract::load();
    let s = server(&dir);
    let bytes = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/clouds/milk.pcd"
    ))
    .unwrap();
    let r = s.call("POST", "/v1/objects?format=pcd&name=milk", OCTET, &bytes);
    c.check("POST", "/v1/objects", &r);
    assert_eq!(r.status, 201, "{}", r.text());
    let v = r.json();
    let cloud = &v["report"]["cloud"];
    assert_eq!(cloud["points_read"], 13704);
    assert_eq!(cloud["dropped_nan"], 0);
    assert_eq!(cloud["orientation"], "viewpoint");
    assert_eq!(cloud["viewpoint"], serde_json::json!([0.0, 0.0, 0.0]));
    assert!(v["report"]["watertight"] == true, "{}", v["report"]);
    // A Kinect at 0.8 m has millimetres of noise; the surface follows the points.
    assert!(cloud["distance_p95"].as_f64().unwrap() < 5e-3, "{cloud}");
    assert!(
        cloud["observed_fraction"].as_f64().unwrap() > 0.15,
        "{cloud}"
    );
    let id = v["id"].as_str().unwrap();
    seen_and_inferred_are_drawn_apart(&s, id, cloud["observed_fraction"].as_f64().unwrap());
    let body = serde_json::json!({
        "object": id, "hand": "builtin:barrett-bh8", "load": {"mass": 0.25},
        "search": {"candidates": 3000, "top_k": 3, "seed": 2}
    });
    let r = s.call(
        "POST",
        "/v1/search",
        &[("content-type", "application/json")],
        body.to_string().as_bytes(),
    );
    c.check("POST", "/v1/search", &r);
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    if v["grasps"].as_array().unwrap().is_empty() {
        assert!(v["hint"].as_str().unwrap().contains("did not see"), "{v}");
    }
    for g in v["grasps"].as_array().unwrap() {
        for c in g["contacts"].as_array().unwrap() {
            assert_eq!(c["observed"], true, "{g}");
        }
    }
}

/// The object's GLB draws the seen surface (`object_mesh`) and the inferred one
/// (`object_inferred`) apart: together every face once, the seen part's area the
/// report's `observed_fraction`, and the `object` node's extras say so too.
fn seen_and_inferred_are_drawn_apart(s: &TestServer, id: &str, observed_fraction: f64) {
    let obj = s.call(
        "GET",
        &format!("/v1/objects/{id}/mesh?format=obj"),
        &[],
        &[],
    );
    assert_eq!(obj.status, 200, "{}", obj.text());
    let faces = obj.text().lines().filter(|l| l.starts_with("f ")).count();
    let glb = s.call("GET", &format!("/v1/objects/{id}/mesh"), &[], &[]);
    assert_eq!(glb.status, 200, "{}", glb.text());
    let gltf = gltf::Gltf::from_slice(&glb.body).expect("a valid glTF 2.0 binary");
    let blob = gltf.blob.as_deref().unwrap();
    // Each part's face count and area, from its own positions and indices.
    let part = |name: &str| -> (usize, f64) {
        let node = gltf.nodes().find(|n| n.name() == Some(name)).unwrap();
        let mut count = 0;
        let mut area = 0.0;
        for p in node.mesh().unwrap().primitives() {
            let r = p.reader(|_| Some(blob));
            let pos: Vec<Vec3> = r
                .read_positions()
                .unwrap()
                .map(|q| Vec3::new(q[0].into(), q[1].into(), q[2].into()))
                .collect();
            let idx: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
            for t in idx.chunks(3) {
                let [a, b, c] = [0, 1, 2].map(|k| pos[t[k] as usize]);
                area += 0.5 * (b - a).cross(&(c - a)).norm();
                count += 1;
            }
        }
        (count, area)
    };
    let (seen_faces, seen_area) = part("object_mesh");
    let (inferred_faces, inferred_area) = part("object_inferred");
    assert_eq!(seen_faces + inferred_faces, faces);
    assert!(seen_faces > 0 && inferred_faces > 0);
    let share = seen_area / (seen_area + inferred_area);
    assert!(
        (share - observed_fraction).abs() < 1e-4,
        "{share} drawn as seen, {observed_fraction} reported"
    );
    let object = gltf.nodes().find(|n| n.name() == Some("object")).unwrap();
    let extras: serde_json::Value =
        serde_json::from_str(object.extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["observed_fraction"], observed_fraction);
    assert_eq!(extras["viewpoint"], serde_json::json!([0.0, 0.0, 0.0]));
}
