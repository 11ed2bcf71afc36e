//! Grasps that survive the robot's error (issue 24), checked independently of the code
//! that found them: pads on faces, not edges, from the returned pose and the box's own
//! geometry; patch radii from the compliance geometry of a ball and a rod; the reported
//! robustness against 200 perturbed poses sent through the pose check; and the ranking
//! with and without robustness.

use super::scenes::{SCANS, bench, com};
use graspd::hand::builtin as hands;
use graspd::object::{MeshFormat, ObjectFormat, Units};
use nalgebra::{Isometry3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde_json::{Value, json};

const ROBOTIQ: &str = "builtin:robotiq-2f-85";
/// The pads' compliance (`PAD_COMPLIANCE`), the depth a patch reaches.
const COMPLIANCE: f64 = 0.002;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn v3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

/// A returned pose (`matrix`) as an isometry.
fn tcp_of(pose: &Value) -> Isometry3<f64> {
    let m = &pose["matrix"];
    let m = Matrix4::from_fn(|i, j| f(&m[i][j]));
    let r = Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
    Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

fn pose_json(t: &Isometry3<f64>) -> Value {
    let q = t.rotation.coords;
    json!({"position": [t.translation.x, t.translation.y, t.translation.z], "quaternion": [q.x, q.y, q.z, q.w]})
}

/// The load of a search on `object`: 0.2 kg at a scan's centre of mass (the scans are
/// open, so it is given), the built-ins' own.
fn load_of(object: &str) -> Value {
    match SCANS.iter().find(|n| bench().id[*n] == object) {
        Some(name) => json!({"mass": 0.2, "com": com(name)}),
        None => json!({"mass": 0.2}),
    }
}

fn jaw_search(object: &str, extra: Value) -> Value {
    let mut request = json!({
        "object": object,
        "hand": {"gripper": ROBOTIQ, "mu": 0.8},
        "load": load_of(object),
        "search": {"candidates": 3000, "seed": 1, "top_k": 5}
    });
    for (k, v) in extra.as_object().unwrap() {
        request["search"][k] = v.clone();
    }
    bench().search(&request)
}

#[test]
fn on_the_box_every_top_5_pad_lies_on_a_face_and_no_contact_on_an_edge() {
    let half = [0.05, 0.03, 0.02];
    let hand = hands::get("robotiq-2f-85").unwrap();
    let answer = jaw_search("builtin:box", json!({}));
    let grasps = answer["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), 5, "{}", answer["hint"]);
    for g in grasps {
        let tcp = tcp_of(&g["pose"]);
        let width = f(&g["width"]);
        let closing = tcp.rotation * Vector3::x();
        // The face a pad presses on is across the closing axis.
        let k = (0..3)
            .max_by(|&a, &b| closing[a].abs().total_cmp(&closing[b].abs()))
            .unwrap();
        assert!(closing[k].abs() > 0.999, "pads square to a face: {closing}");
        for (i, sign) in [(0usize, -1.0), (1, 1.0)] {
            // The pad's face, sampled, projected along the closing axis onto the face.
            let n = 60;
            let mut over = 0;
            for a in 0..n {
                for b in 0..n {
                    let y = ((a as f64 + 0.5) / n as f64 - 0.5) * hand.finger_width;
                    let z = ((b as f64 + 0.5) / n as f64 - 0.5) * hand.pad_length;
                    let p = tcp * nalgebra::Point3::new(sign * width / 2.0, y, z);
                    if (0..3).filter(|&j| j != k).all(|j| p[j].abs() <= half[j]) {
                        over += 1;
                    }
                }
            }
            let overlap = over as f64 / (n * n) as f64;
            assert!(
                overlap >= 0.5,
                "grasp {}: pad {i} overlaps its face by {overlap}",
                g["rank"]
            );
            let c = v3(&g["contacts"][i]["position"]);
            for j in (0..3).filter(|&j| j != k) {
                assert!(
                    c[j].abs() <= half[j] - 0.001,
                    "grasp {}: contact {i} within 1 mm of an edge: {c}",
                    g["rank"]
                );
            }
        }
    }
}

/// A rod of radius `r` and length `l` along Z, as OBJ text (`segments` around).
fn rod_obj(r: f64, l: f64, segments: usize) -> String {
    let mut out = String::new();
    for z in [-l / 2.0, l / 2.0] {
        for k in 0..segments {
            let t = std::f64::consts::TAU * k as f64 / segments as f64;
            out += &format!("v {} {} {}\n", r * t.cos(), r * t.sin(), z);
        }
    }
    out += &format!("v 0 0 {}\nv 0 0 {}\n", -l / 2.0, l / 2.0);
    let (bottom, top) = (2 * segments + 1, 2 * segments + 2);
    for k in 0..segments {
        let (a, b) = (k + 1, (k + 1) % segments + 1);
        let (c, d) = (a + segments, b + segments);
        out += &format!("f {a} {b} {d}\nf {a} {d} {c}\nf {bottom} {b} {a}\nf {top} {c} {d}\n");
    }
    out
}

/// The TCP orientation closing along `x` and approaching along `z` (+Y = Z × X).
fn tcp_frame(x: Vector3<f64>, z: Vector3<f64>) -> UnitQuaternion<f64> {
    let r = Rotation3::from_basis_unchecked(&[x, z.cross(&x), z]);
    UnitQuaternion::from_rotation_matrix(&r)
}

/// The pose check of the jaw at the origin, closing along X and approaching along
/// `approach`, finds each pad's patch radius within 10% of √(2Rδ): the disc (a sphere)
/// or the band's half-width (a cylinder) a surface of radius `r` pressed to the
/// compliance depth δ touches.
fn assert_compliance_radius(object: &str, approach: Vector3<f64>, r: f64) {
    let tcp = Isometry3::from_parts(Translation3::identity(), tcp_frame(Vector3::x(), approach));
    let checked = check_one(object, &tcp);
    let want = (2.0 * r * COMPLIANCE).sqrt();
    for c in checked["contacts"].as_array().unwrap() {
        let a = f(&c["patch"]["radius"]);
        assert!(
            (a - want).abs() <= 0.1 * want,
            "{object}: radius {a} against {want}: {checked}"
        );
    }
}

/// The pose check at one TCP pose (object frame), with the Robotiq.
fn check_one(object: &str, tcp: &Isometry3<f64>) -> Value {
    let answer = bench().check_poses(&json!({
        "object": object, "hand": ROBOTIQ, "mu": 0.8, "load": {"mass": 0.1},
        "poses": [pose_json(tcp)]
    }));
    answer["results"][0].clone()
}

#[test]
fn the_patch_on_a_ball_and_a_rod_is_the_compliance_geometry() {
    // Closing along X through the centre, approaching down -Z: the pads meet the ball
    // at its ±X poles. Pressed to the compliance depth, a sphere of radius R touches a
    // disc of radius √(2Rδ).
    assert_compliance_radius("builtin:ball-40mm", -Vector3::z(), 0.02);
    // A rod of radius 10 mm along Z, approached from the side (-Y): the pad's width lies
    // along the rod, its length across; the patch is a band of half-width √(2Rδ).
    let service = &bench().state.service;
    let rod = service
        .objects
        .put_mesh(
            rod_obj(0.01, 0.08, 256).as_bytes(),
            ObjectFormat::Mesh(MeshFormat::Obj),
            Units::M,
            Some("rod"),
            None,
        )
        .unwrap()
        .detail
        .summary
        .id;
    assert_compliance_radius(&rod, -Vector3::y(), 0.01);

    // Searches on both: every returned grasp holds within the torsion its patches give
    // (recomputed here from the patch radius, the forces and the torsions), and some
    // need torsion at all.
    for object in ["builtin:ball-40mm".to_owned(), rod] {
        let answer = jaw_search(&object, json!({}));
        let grasps = answer["grasps"].as_array().unwrap();
        assert!(!grasps.is_empty(), "{object}: {}", answer["hint"]);
        let mut twisted = 0.0f64;
        for g in grasps {
            for c in g["contacts"].as_array().unwrap() {
                let n = v3(&c["normal"]);
                let force = v3(&c["force"]);
                let normal = -force.dot(&n);
                let tangential = (force + n * normal).norm();
                let gamma = 2.0 / 3.0 * 0.8 * f(&c["patch"]["radius"]);
                let torsion = f(&c["torsion"]);
                twisted = twisted.max(torsion.abs());
                assert!(
                    (tangential / 0.8).hypot(torsion / (0.8 * gamma)) <= normal * (1.0 + 1e-9),
                    "{object} grasp {}: more torsion than its patch gives",
                    g["rank"]
                );
            }
        }
        assert!(twisted > 0.0, "{object}: no grasp needs torsion");
    }
}

/// The share of 200 draws of the default pose noise (σ 2 mm and 2° per axis, along the
/// TCP's axes) around `tcp` that the pose check finds `ok`.
fn share_ok(request: &Value, tcp: &Isometry3<f64>, seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
    let poses: Vec<Value> = (0..200)
        .map(|_| {
            let offset = Vector3::new(normal(), normal(), normal()) * 0.002;
            let turn = Vector3::new(normal(), normal(), normal()) * 2f64.to_radians();
            let error = Isometry3::from_parts(
                Translation3::from(offset),
                UnitQuaternion::from_scaled_axis(turn),
            );
            pose_json(&(tcp * error))
        })
        .collect();
    let mut check = request.clone();
    check["poses"] = Value::Array(poses);
    let answer = bench().check_poses(&check);
    let results = answer["results"].as_array().unwrap();
    results.iter().filter(|r| r["status"] == "ok").count() as f64 / results.len() as f64
}

/// The pose check's request for a search's object, hand and load.
fn pose_check_of(object: &str) -> Value {
    json!({"object": object, "hand": ROBOTIQ, "mu": 0.8, "load": load_of(object)})
}

#[test]
fn the_reported_robustness_agrees_with_200_perturbed_pose_checks() {
    for name in SCANS {
        let id = &bench().id[name];
        let answer = jaw_search(id, json!({}));
        for (k, g) in answer["grasps"].as_array().unwrap().iter().enumerate() {
            let reported = f(&g["robustness"]);
            let measured = share_ok(&pose_check_of(id), &tcp_of(&g["pose"]), 7 + k as u64);
            assert!(
                (reported - measured).abs() <= 0.1,
                "{name} grasp {}: robustness {reported} against {measured} of 200 perturbed poses",
                g["rank"]
            );
        }
    }
}

#[test]
fn ranking_by_robustness_raises_the_top_5s_robustness() {
    let objects: Vec<(&str, String)> = std::iter::once(("box", "builtin:box".to_owned()))
        .chain(SCANS.iter().map(|n| (*n, bench().id[n].clone())))
        .collect();
    let (mut on, mut off) = (0.0, 0.0);
    for (name, id) in &objects {
        let mean = |answer: &Value| {
            let grasps = answer["grasps"].as_array().unwrap();
            grasps
                .iter()
                .enumerate()
                .map(|(k, g)| share_ok(&pose_check_of(id), &tcp_of(&g["pose"]), 100 + k as u64))
                .sum::<f64>()
                / grasps.len().max(1) as f64
        };
        let with = mean(&jaw_search(id, json!({})));
        let without = mean(&jaw_search(id, json!({"robustness": false})));
        eprintln!("{name}: top-5 robustness {with:.3} ranked by it, {without:.3} without");
        on += with;
        off += without;
    }
    let n = objects.len() as f64;
    assert!(
        on / n > off / n,
        "mean top-5 robustness {} with, {} without",
        on / n,
        off / n
    );
}
