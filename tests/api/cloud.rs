//! Point clouds and depth images over HTTP: uploads in every format, the report's
//! numbers, refusals as problem+json, the record rebuilt to the same id after a
//! restart, and a search on what the camera saw.

use crate::util;
use graspd::force::Vec3;
use graspd::service::Config;
use util::TestServer;
use util::camera::{Camera, as_f32, pcd_binary, png8, with_outliers, xyz_text};
use util::contract::Contract;

const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];
const MULTIPART: &[(&str, &str)] = &[("content-type", "multipart/form-data; boundary=BOUNDARY")];

fn multipart(parts: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = Vec::new();
    for (name, bytes) in parts {
        out.extend_from_slice(
            format!("--BOUNDARY\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"{name}\"\r\n\r\n")
                .as_bytes(),
        );
        out.extend_from_slice(bytes);
        out.extend_from_slice(b"\r\n");
    }
    out.extend_from_slice(b"--BOUNDARY--\r\n");
    out
}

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

    // A search on what was seen: grasps, and a gravity load without mass is refused.
    let search = |s: &TestServer, id: &str, load: serde_json::Value| {
        let body = serde_json::json!({
            "object": id, "hand": "builtin:robotiq-2f-85", "load": load,
            "search": {"candidates": 2000, "top_k": 5, "seed": 1}
        });
        s.call(
            "POST",
            "/v1/search",
            &[("content-type", "application/json")],
            body.to_string().as_bytes(),
        )
    };
    let r = search(&s, &id, serde_json::json!({"mass": 0.4}));
    c.check("POST", "/v1/search", &r);
    assert_eq!(r.status, 200, "{}", r.text());
    assert!(
        !r.json()["grasps"].as_array().unwrap().is_empty(),
        "{}",
        r.text()
    );
    let r = search(&s, &id, serde_json::json!({}));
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
