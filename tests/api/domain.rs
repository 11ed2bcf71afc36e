//! The routes that need the force core, the objects and the search (issues 2-4),
//! through the real server, every response also validated against openapi.yaml:
//! the paper's Example (a), projection onto a mesh, searches, uploads, the store
//! across a restart, and the CLI's success path.

use crate::util;

use graspd::service::Config;
use serde_json::{Value, json};
use util::contract::Contract;
use util::{EXAMPLE_A, MULTIPART, Resp, TestServer, multipart};

/// `|a - b| < tol`, with a message.
fn near(a: &Value, b: f64, tol: f64, what: &str) {
    let a = a
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: {a} is not a number"));
    assert!((a - b).abs() < tol, "{what}: {a} is not {b} ± {tol}");
}

fn near3(v: &Value, want: [f64; 3], what: &str) {
    for (i, w) in want.iter().enumerate() {
        near(&v[i], *w, 0.01, &format!("{what}[{i}]"));
    }
}

/// POSTs JSON and checks the answer against the contract.
fn post(s: &TestServer, c: &Contract, path: &str, body: &Value) -> Resp {
    let r = s.post_json(path, &body.to_string());
    c.check("POST", path, &r);
    r
}

fn example_a() -> Value {
    serde_json::from_str(EXAMPLE_A).unwrap()
}

#[test]
fn example_a_reproduces_the_paper_through_http() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let r = post(&s, &c, "/v1/evaluate", &example_a());
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    assert_eq!(v["status"], "ok");
    let f = &v["fingers"];
    near3(
        &f[1]["equilibrating_force"],
        [6.6667, -11.5470, 3.3333],
        "F2",
    );
    near3(&f[2]["equilibrating_force"], [-13.3333, 0.0, 3.3333], "F3");
    near3(&f[0]["interaction_force"], [-47.6095, 27.4874, 0.0], "F1I");
    near3(&f[2]["interaction_force"], [0.0, -54.9747, 0.0], "F3I");
    for i in 0..3 {
        near(&f[i]["tan_phi_predicted"], 0.25, 0.01, "tan phi predicted");
        near(&f[i]["tan_phi_actual"], 0.25, 0.01, "tan phi actual");
        assert_eq!(f[i]["slips"], false);
    }
    near(&v["wrench_axis"]["pitch"], 0.1, 1e-9, "pitch");
    assert!(v["residual"]["force"].as_f64().unwrap() < 1e-9);
    assert!(v["residual"]["moment"].as_f64().unwrap() < 1e-9);
}

#[test]
fn optimal_baselines_ride_along_and_agree_when_n_minus_k_is_1() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let mut req = example_a();
    req["optimal"] = json!(true);
    let r = post(&s, &c, "/v1/evaluate", &req);
    assert_eq!(r.status, 200, "{}", r.text());
    let v = r.json();
    let lp = v["optimal"]["lp_max_interaction"]
        .as_f64()
        .expect("LP solved");
    let sub = v["max_interaction"].as_f64().unwrap();
    assert!(
        (lp - sub).abs() <= 1e-3 * (1.0 + sub),
        "LP {lp} vs sub-optimal {sub}"
    );
    let socp = v["optimal"]["socp_max_finger_force"]
        .as_f64()
        .expect("SOCP solved");
    assert!(
        socp <= v["max_finger_force"].as_f64().unwrap() + 1e-6,
        "the optimum is no worse"
    );
}

#[test]
fn evaluate_errors_name_the_field() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let mut bad_mu = example_a();
    bad_mu["contacts"][2]["mu"] = json!(0);
    let mut one = example_a();
    one["contacts"] = json!([one["contacts"][0].clone()]);
    let mut string_mu = example_a();
    string_mu["contacts"][1]["mu"] = json!("high");
    let mut unknown = example_a();
    unknown["object"] = json!("builtin:no-such-thing");
    let mut missing = example_a();
    missing["object"] = json!("0123456789abcdef");
    for (req, status, pointer) in [
        (bad_mu, 422, "/contacts/2/mu"),
        (one, 422, "/contacts"),
        (string_mu, 400, "/contacts/1/mu"),
        (unknown, 404, "/object"),
        (missing, 404, "/object"),
    ] {
        let r = post(&s, &c, "/v1/evaluate", &req);
        assert_eq!(r.status, status, "{}", r.text());
        assert_eq!(r.json()["pointer"], pointer, "{}", r.text());
    }
}

/// The paper's Example (b) contacts on the unit sphere.
fn example_b(object: Option<&str>, scale: f64) -> Value {
    let k = 1.0 / 3f64.sqrt();
    let pts = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [-k, -k, -k],
    ];
    let contacts: Vec<Value> = pts
        .iter()
        .map(|p| {
            let mut c = json!({"position": [p[0] * scale, p[1] * scale, p[2] * scale], "mu": 0.25});
            if object.is_none() {
                c["normal"] = json!(p);
            }
            c
        })
        .collect();
    let mut req = json!({
        "contacts": contacts,
        "load": {"force": [1, 1, 1], "point": [0.5, 1.0, 0.5], "couple": [0, 0, 1]}
    });
    if let Some(o) = object {
        req["object"] = json!(o);
    }
    req
}

#[test]
fn an_object_projects_the_contacts_and_supplies_true_normals() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    // Contacts 20% outside the sphere, projected by the service...
    let projected = post(
        &s,
        &c,
        "/v1/evaluate",
        &example_b(Some("builtin:unit-sphere"), 1.2),
    );
    assert_eq!(projected.status, 200, "{}", projected.text());
    // ...match the exact points with radial normals, up to the mesh's faceting.
    let exact = post(&s, &c, "/v1/evaluate", &example_b(None, 1.0));
    assert_eq!(exact.status, 200);
    let (p, e) = (projected.json(), exact.json());
    assert_eq!(p["normals_source"], "mesh");
    for i in 0..4 {
        let tp = p["fingers"][i]["tan_phi_actual"]
            .as_f64()
            .expect("true normals were attached");
        let te = e["fingers"][i]["tan_phi_actual"].as_f64().unwrap();
        assert!((tp - te).abs() < 0.05, "finger {i}: {tp} vs {te}");
    }
    // The paper's printed actual values: 0.43, 0.32, 0.23, 0.00.
    for (i, want) in [0.43, 0.32, 0.23, 0.0].iter().enumerate() {
        near(
            &e["fingers"][i]["tan_phi_actual"],
            *want,
            0.01,
            "Example (b) actual",
        );
    }
}

fn search_request() -> Value {
    json!({
        "object": "builtin:unit-sphere",
        "load": {"gravity": [0, 0, 0], "force": [0, 0, 1]},
        "hand": {"fingers": 3, "mu": 0.5},
        "search": {"candidates": 400, "seed": 7, "top_k": 3}
    })
}

#[test]
fn search_ranks_grasps_deterministically_and_counts_candidates() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let a = post(&s, &c, "/v1/search", &search_request());
    assert_eq!(a.status, 200, "{}", a.text());
    let b = post(&s, &c, "/v1/search", &search_request());
    let (mut a, mut b) = (a.json(), b.json());
    assert!(!a["grasps"].as_array().unwrap().is_empty(), "{a}");
    assert_eq!(a["grasps"][0]["rank"], 1);
    let evaluated = a["stats"]["evaluated"].as_u64().unwrap();
    assert!(evaluated > 0);
    a["stats"]["elapsed_ms"] = json!(0);
    b["stats"]["elapsed_ms"] = json!(0);
    assert_eq!(a, b, "same request and seed, same answer");
    let m = s.get("/metrics").text();
    assert!(
        m.contains(&format!(
            "graspd_candidates_evaluated_total {}",
            2 * evaluated
        )),
        "{m}"
    );
}

#[test]
fn search_errors_name_the_field() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let mut unknown = search_request();
    unknown["object"] = json!("builtin:no-such-thing");
    let mut fingers = search_request();
    fingers["hand"]["fingers"] = json!(11);
    let mut mu = search_request();
    mu["hand"]["mu"] = json!(0);
    let mut string = search_request();
    string["hand"]["fingers"] = json!("three");
    for (req, status, pointer) in [
        (unknown, 404, "/object"),
        (fingers, 422, "/hand/fingers"),
        (mu, 422, "/hand/mu"),
        (string, 400, "/hand/fingers"),
    ] {
        let r = post(&s, &c, "/v1/search", &req);
        assert_eq!(r.status, status, "{}", r.text());
        assert_eq!(r.json()["pointer"], pointer, "{}", r.text());
    }
}

/// A binary STL of an axis-aligned cube of side `side` (in the file's units).
pub(crate) fn cube_stl(side: f32) -> Vec<u8> {
    let v = |x: f32, y: f32, z: f32| [x * side, y * side, z * side];
    let faces: [[[f32; 3]; 3]; 12] = [
        [v(0., 0., 0.), v(0., 1., 0.), v(1., 1., 0.)],
        [v(0., 0., 0.), v(1., 1., 0.), v(1., 0., 0.)],
        [v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.)],
        [v(0., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)],
        [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.)],
        [v(0., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)],
        [v(0., 1., 0.), v(0., 1., 1.), v(1., 1., 1.)],
        [v(0., 1., 0.), v(1., 1., 1.), v(1., 1., 0.)],
        [v(0., 0., 0.), v(0., 0., 1.), v(0., 1., 1.)],
        [v(0., 0., 0.), v(0., 1., 1.), v(0., 1., 0.)],
        [v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.)],
        [v(1., 0., 0.), v(1., 1., 1.), v(1., 0., 1.)],
    ];
    let mut out = vec![0u8; 80];
    out.extend_from_slice(&(faces.len() as u32).to_le_bytes());
    for f in faces {
        out.extend_from_slice(&[0u8; 12]);
        for p in f {
            for x in p {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend_from_slice(&[0u8; 2]);
    }
    out
}

const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];

#[test]
fn uploads_are_content_addressed_listed_shown_deleted_and_survive_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let config = || Config {
        data_dir: Some(dir.path().to_path_buf()),
        ..Config::default()
    };
    let c = Contract::load();
    let s = TestServer::start(config());
    let stl = cube_stl(20.0);
    let r = s.call(
        "POST",
        "/v1/objects?format=stl&units=mm&name=cube",
        OCTET,
        &stl,
    );
    c.check("POST", "/v1/objects", &r);
    assert_eq!(r.status, 201, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_owned();
    assert_eq!(
        r.header("location"),
        Some(format!("/v1/objects/{id}").as_str())
    );
    let again = s.call(
        "POST",
        "/v1/objects?format=stl&units=mm&name=cube",
        OCTET,
        &stl,
    );
    assert_eq!(again.status, 200, "the same object again");
    assert_eq!(again.json()["id"], id.as_str());
    assert_eq!(again.json()["report"]["crease_angle_deg"], 30.0);
    // Another crease angle is another object, and its report says so.
    let creased = s.call(
        "POST",
        "/v1/objects?format=stl&units=mm&name=cube&crease_angle_deg=15",
        OCTET,
        &stl,
    );
    c.check("POST", "/v1/objects", &creased);
    assert_eq!(creased.status, 201, "{}", creased.text());
    assert_eq!(creased.json()["report"]["crease_angle_deg"], 15.0);
    let creased_id = creased.json()["id"].as_str().unwrap().to_owned();
    assert_ne!(creased_id, id);
    for bad in ["-5", "181", "nan", "steep"] {
        let r = s.call(
            "POST",
            &format!("/v1/objects?format=stl&crease_angle_deg={bad}"),
            OCTET,
            &stl,
        );
        assert_eq!(r.status, 400, "{bad}: {}", r.text());
        assert!(r.text().contains("crease_angle_deg"), "{}", r.text());
    }
    let shown = s.get(&format!("/v1/objects/{id}"));
    c.check("GET", "/v1/objects/{id}", &shown);
    assert_eq!(shown.status, 200);
    assert_eq!(shown.json()["builtin"], false);
    // A search on the upload works like one on a built-in.
    let mut req = search_request();
    req["object"] = json!(id);
    req["load"] = json!({"gravity": [0, 0, -9.81], "mass": 0.1});
    req["hand"]["fingers"] = json!(2);
    let found = post(&s, &c, "/v1/search", &req);
    assert_eq!(found.status, 200, "{}", found.text());
    let m = s.get("/metrics").text();
    // The cube, and the cube with another crease angle.
    assert!(m.contains("graspd_objects_stored 2"), "{m}");
    s.stop();

    let s = TestServer::start(config());
    let list = s.get("/v1/objects");
    c.check("GET", "/v1/objects", &list);
    let ids: Vec<String> = list.json()["objects"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["id"].as_str().unwrap().to_owned())
        .collect();
    assert!(
        ids.contains(&id),
        "the upload survived the restart: {ids:?}"
    );
    // Re-derived from its record with its crease angle (else its id would not match).
    let creased = s.get(&format!("/v1/objects/{creased_id}"));
    assert_eq!(creased.status, 200, "{}", creased.text());
    assert_eq!(creased.json()["report"]["crease_angle_deg"], 15.0);
    assert!(ids.contains(&"builtin:hex-nut".to_owned()));
    let gone = s.call("DELETE", &format!("/v1/objects/{id}"), &[], b"");
    c.check("DELETE", "/v1/objects/{id}", &gone);
    assert_eq!(gone.status, 200);
    let r = s.get(&format!("/v1/objects/{id}"));
    assert_eq!(r.status, 404);
    c.check("GET", "/v1/objects/{id}", &r);
}

#[test]
fn bad_uploads_are_4xx_problems() {
    let mut config = Config::default();
    config.limits.max_triangles = 10;
    let s = TestServer::start(config);
    let c = Contract::load();
    for (path, body, status) in [
        ("/v1/objects?format=stl", cube_stl(1.0), 413),
        (
            "/v1/objects?format=stl",
            b"solid x\nfacet normal 0 0 1\nendsolid\n".to_vec(),
            422,
        ),
        ("/v1/objects?format=stl", Vec::new(), 422),
        (
            "/v1/objects?format=obj",
            b"v 0 0 0\nv 1 0 0\nf 1 2 7\n".to_vec(),
            422,
        ),
    ] {
        let r = s.call("POST", path, OCTET, &body);
        assert_eq!(r.status, status, "{path}: {}", r.text());
        c.check("POST", "/v1/objects", &r);
    }
}

#[test]
fn urdf_bundles_load_from_their_own_parts_only() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let urdf = |mesh: &str| {
        format!(
            r#"<?xml version="1.0"?><robot name="r"><link name="l">
            <inertial><mass value="0.2"/><origin xyz="0.01 0.01 0.01"/>
            <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial>
            <collision><geometry><mesh filename="{mesh}" scale="0.001 0.001 0.001"/></geometry></collision>
            </link></robot>"#
        )
    };
    let stl = cube_stl(20.0);
    let good = urdf("meshes/cube.stl");
    let body = multipart(&[("robot.urdf", good.as_bytes()), ("meshes/cube.stl", &stl)]);
    let r = s.call("POST", "/v1/objects?format=urdf", MULTIPART, &body);
    c.check("POST", "/v1/objects", &r);
    assert_eq!(r.status, 201, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_owned();
    let shown = s.get(&format!("/v1/objects/{id}")).json();
    near(&shown["mass"], 0.2, 1e-12, "URDF mass");
    for escape in ["../cube.stl", "/etc/passwd", "package://other/../../x.stl"] {
        let bad = urdf(escape);
        let body = multipart(&[("robot.urdf", bad.as_bytes()), ("meshes/cube.stl", &stl)]);
        let r = s.call("POST", "/v1/objects?format=urdf", MULTIPART, &body);
        assert_eq!(r.status, 422, "{escape}: {}", r.text());
        c.check("POST", "/v1/objects", &r);
    }
}

#[test]
fn builtins_have_reports_and_mass_properties() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    for name in graspd::object::builtin::NAMES {
        let r = s.get(&format!("/v1/objects/builtin:{name}"));
        c.check("GET", "/v1/objects/{id}", &r);
        assert_eq!(r.status, 200, "{name}");
        let v = r.json();
        assert!(v["triangles"].as_u64().unwrap() > 0, "{name}: {v}");
        assert!(v["mass"].as_f64().unwrap() > 0.0, "{name}");
    }
}

#[test]
fn cli_evaluate_prints_the_same_json_as_the_api() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.json");
    std::fs::write(&file, EXAMPLE_A).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_graspd"))
        .arg("evaluate")
        .arg(&file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty());
    let cli: Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = TestServer::start(Config::default());
    let api = s.post_json("/v1/evaluate", EXAMPLE_A).json();
    assert_eq!(cli, api);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_graspd"))
        .args(["search", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .and_then(|mut child| {
            use std::io::Write;
            child
                .stdin
                .take()
                .unwrap()
                .write_all(search_request().to_string().as_bytes())?;
            child.wait_with_output()
        })
        .unwrap();
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(!v["grasps"].as_array().unwrap().is_empty());
}

#[test]
fn a_corrupted_stored_object_is_reported_never_served() {
    let dir = tempfile::tempdir().unwrap();
    let config = || Config {
        data_dir: Some(dir.path().to_path_buf()),
        ..Config::default()
    };
    let s = TestServer::start(config());
    let r = s.call(
        "POST",
        "/v1/objects?format=stl&units=mm",
        OCTET,
        &cube_stl(20.0),
    );
    assert_eq!(r.status, 201);
    let id = r.json()["id"].as_str().unwrap().to_owned();
    s.stop();
    // Flip one byte of the stored record's payload.
    let record = crate::util::files_under(dir.path())
        .into_iter()
        .find(|p| p.to_string_lossy().contains(&id))
        .expect("record file");
    let mut bytes = std::fs::read(&record).unwrap();
    let last = bytes.len() - 1;
    bytes[last] ^= 0xff;
    std::fs::write(&record, bytes).unwrap();

    let s = TestServer::start(config());
    let c = Contract::load();
    let r = s.get(&format!("/v1/objects/{id}"));
    c.check("GET", "/v1/objects/{id}", &r);
    // Not the client's mistake, so a 5xx; but named, with what to do about it.
    assert_eq!(r.status, 500, "{}", r.text());
    assert_eq!(r.json()["type"], "urn:graspd:problem:corrupted");
    assert!(
        r.json()["detail"]
            .as_str()
            .unwrap()
            .contains("upload it again")
    );
    assert_no_server_path(&r, dir.path());
    let mut req = search_request();
    req["object"] = json!(id);
    let r = s.post_json("/v1/search", &req.to_string());
    assert_eq!(
        r.status,
        500,
        "a corrupted object is never searched: {}",
        r.text()
    );
    assert_eq!(r.json()["type"], "urn:graspd:problem:corrupted");
    assert_no_server_path(&r, dir.path());
    let listed = s.get("/v1/objects").text();
    assert!(!listed.contains(&id), "not listed either");
    // Deleting it is how the user recovers.
    assert_eq!(
        s.call("DELETE", &format!("/v1/objects/{id}"), &[], b"")
            .status,
        200
    );
    assert_eq!(s.get(&format!("/v1/objects/{id}")).status, 404);
}

/// Every JSON route refuses an unknown field, at any depth, with a 400 whose pointer
/// names where it is (a typo such as `"safty"` must not pass unnoticed).
#[test]
fn every_json_route_refuses_unknown_fields_with_their_pointer() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let pose_check = json!({
        "object": "builtin:box",
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "load": {"mass": 0.1},
        "poses": [{"position": [0, 0, 0], "quaternion": [0, 0, 0, 1]}]
    });
    let mut cases: Vec<(&str, Value, &str, &str)> = Vec::new();
    let mut top = example_a();
    top["safty"] = json!(2);
    cases.push(("/v1/evaluate", top, "safty", ""));
    let mut contact = example_a();
    contact["contacts"][1]["normall"] = json!([0, 0, 1]);
    cases.push(("/v1/evaluate", contact, "normall", "/contacts/1"));
    let mut load = example_a();
    load["load"]["torque"] = json!([0, 0, 1]);
    cases.push(("/v1/evaluate", load, "torque", "/load"));
    let mut quality = example_a();
    quality["quality"] = json!({"cone_edge": 8});
    cases.push(("/v1/evaluate", quality, "cone_edge", "/quality"));
    let mut pose = pose_check.clone();
    pose["clearence"] = json!(0.01);
    cases.push(("/v1/evaluate", pose, "clearence", ""));
    let mut search = search_request();
    search["search"]["candidate"] = json!(10);
    cases.push(("/v1/search", search, "candidate", "/search"));
    let mut hand = search_request();
    hand["hand"]["safty"] = json!(2);
    cases.push(("/v1/search", hand, "safty", "/hand"));
    for (path, body, field, under) in cases {
        let r = post(&s, &c, path, &body);
        assert_eq!(r.status, 400, "{path} with {field}: {}", r.text());
        let p = r.json();
        assert_eq!(p["type"], "urn:graspd:problem:malformed", "{}", r.text());
        assert!(
            p["detail"].as_str().unwrap().contains(field),
            "{path}: the detail names {field}: {}",
            r.text()
        );
        let pointer = p["pointer"].as_str().unwrap();
        assert!(
            pointer == under || pointer == format!("{under}/{field}"),
            "{path}: pointer {pointer:?} for {field} under {under:?}"
        );
    }
}

/// `r` names no file or directory of the server: not the data directory, not a record file.
fn assert_no_server_path(r: &Resp, data_dir: &std::path::Path) {
    let text = r.text();
    let dir = data_dir.display().to_string();
    assert!(!text.contains(&dir), "the data dir {dir} leaks: {text}");
    for leak in [".gobj", "/objects/", "/tmp/", "src/", ".rs:"] {
        assert!(!text.contains(leak), "{leak:?} leaks: {text}");
    }
}

/// A record whose header and payload hash agree but whose files are another object's is
/// found out only when first loaded, after the server started: that answer carries no
/// path either, and neither do the answers after a restart.
#[test]
fn a_record_found_corrupted_on_first_load_answers_without_server_paths() {
    let dir = tempfile::tempdir().unwrap();
    let config = || Config {
        data_dir: Some(dir.path().to_path_buf()),
        ..Config::default()
    };
    let s = TestServer::start(config());
    let up = |size: f32| {
        let r = s.call(
            "POST",
            "/v1/objects?format=stl&units=mm",
            OCTET,
            &cube_stl(size),
        );
        assert_eq!(r.status, 201, "{}", r.text());
        r.json()["id"].as_str().unwrap().to_owned()
    };
    let (a, b) = (up(20.0), up(30.0));
    s.stop();
    // Record b's bytes under a's id: a consistent record, of the wrong object.
    let records = crate::util::files_under(dir.path());
    let path_of = |id: &str| {
        records
            .iter()
            .find(|p| p.to_string_lossy().contains(id))
            .unwrap()
            .clone()
    };
    let mut record = std::fs::read(path_of(&b)).unwrap();
    let at = record
        .windows(b.len())
        .position(|w| w == b.as_bytes())
        .unwrap();
    record[at..at + a.len()].copy_from_slice(a.as_bytes());
    std::fs::write(path_of(&a), &record).unwrap();
    for restart in [false, true] {
        let s = TestServer::start(config());
        let c = Contract::load();
        let r = s.get(&format!("/v1/objects/{a}"));
        c.check("GET", "/v1/objects/{id}", &r);
        assert_eq!(
            (r.status, r.json()["type"].as_str()),
            (500, Some("urn:graspd:problem:corrupted")),
            "restart {restart}: {}",
            r.text()
        );
        assert!(
            r.json()["detail"]
                .as_str()
                .unwrap()
                .contains("content hash mismatch"),
            "{}",
            r.text()
        );
        assert_no_server_path(&r, dir.path());
        let mut req = search_request();
        req["object"] = json!(a);
        let r = s.post_json("/v1/search", &req.to_string());
        assert_eq!(r.status, 500, "{}", r.text());
        assert_no_server_path(&r, dir.path());
        // The other object is untouched.
        assert_eq!(s.get(&format!("/v1/objects/{b}")).status, 200);
        s.stop();
    }
}
