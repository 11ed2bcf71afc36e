//! A client's mistake is never a 500: arbitrary bytes, and valid requests with one
//! value replaced by an arbitrary JSON value, sent to every body-taking route
//! through the Router (`oneshot`). Every answer is a success or a 4xx problem
//! whose document validates against openapi.yaml.

use crate::util;

use graspd::api::AppState;
use graspd::service::Config;
use proptest::prelude::*;
use serde_json::{Value, json};
use std::sync::OnceLock;
use util::contract::Contract;
use util::{EXAMPLE_A, oneshot, ready_state};

fn state() -> &'static AppState {
    static STATE: OnceLock<AppState> = OnceLock::new();
    STATE.get_or_init(|| ready_state(Config::default()))
}

fn contract() -> &'static Contract {
    static C: OnceLock<Contract> = OnceLock::new();
    C.get_or_init(Contract::load)
}

fn runtime() -> &'static tokio::runtime::Runtime {
    static RT: OnceLock<tokio::runtime::Runtime> = OnceLock::new();
    RT.get_or_init(|| {
        tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .unwrap()
    })
}

/// Sends `body` and checks the answer is no 5xx and matches the contract.
fn probe(
    path: &str,
    template: &str,
    content_type: &str,
    body: Vec<u8>,
) -> Result<(), TestCaseError> {
    let resp = runtime().block_on(oneshot(
        state(),
        "POST",
        path,
        &[("content-type", content_type)],
        body.clone(),
    ));
    prop_assert!(
        resp.status < 500,
        "{path} answered {} to {:?}: {}",
        resp.status,
        String::from_utf8_lossy(&body),
        resp.text()
    );
    contract().check("POST", template, &resp);
    Ok(())
}

fn search_request() -> Value {
    json!({
        "object": "builtin:box",
        "load": {"gravity": [0, 0, -9.81]},
        "hand": {"fingers": 2, "mu": 0.5},
        "search": {"candidates": 50, "seed": 3, "top_k": 2}
    })
}

/// Arbitrary JSON values, including the numbers that break naive code.
fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(|i| json!(i)),
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(1e300),
            Just(-1e300),
            Just(5e-324),
            any::<f64>()
        ]
        .prop_map(|f| serde_json::Number::from_f64(f).map_or(Value::Null, Value::Number)),
        "[a-z:/.-]{0,12}".prop_map(Value::String),
    ];
    leaf.prop_recursive(3, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::btree_map("[a-z]{1,6}", inner, 0..3)
                .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
}

/// Replaces the value at the `pick`-th node (in a fixed walk) of `v` by `new`.
fn replace_nth(v: &mut Value, pick: &mut usize, new: &Value) -> bool {
    if *pick == 0 {
        *v = new.clone();
        return true;
    }
    *pick -= 1;
    match v {
        Value::Array(a) => a.iter_mut().any(|x| replace_nth(x, pick, new)),
        Value::Object(m) => m.values_mut().any(|x| replace_nth(x, pick, new)),
        _ => false,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_are_never_a_500(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        probe("/v1/evaluate", "/v1/evaluate", "application/json", bytes.clone())?;
        probe("/v1/search", "/v1/search", "application/json", bytes.clone())?;
        for format in ["stl", "obj", "ply"] {
            probe(&format!("/v1/objects?format={format}"), "/v1/objects", "application/octet-stream", bytes.clone())?;
        }
        probe("/v1/objects?format=urdf", "/v1/objects", "multipart/form-data; boundary=B", bytes)?;
    }

    #[test]
    fn one_wrong_value_in_an_evaluate_request_is_never_a_500(pick in 0usize..40, new in any_json()) {
        let mut req: Value = serde_json::from_str(EXAMPLE_A).unwrap();
        let mut p = pick;
        replace_nth(&mut req, &mut p, &new);
        probe("/v1/evaluate", "/v1/evaluate", "application/json", req.to_string().into_bytes())?;
        if let Some(m) = req.as_object_mut() {
            m.insert("optimal".into(), json!(true));
        }
        probe("/v1/evaluate", "/v1/evaluate", "application/json", req.to_string().into_bytes())?;
    }

    #[test]
    fn one_wrong_value_in_a_search_request_is_never_a_500(pick in 0usize..20, new in any_json()) {
        let mut req = search_request();
        let mut p = pick;
        replace_nth(&mut req, &mut p, &new);
        probe("/v1/search", "/v1/search", "application/json", req.to_string().into_bytes())?;
    }

    #[test]
    fn arbitrary_numbers_in_meshes_are_never_a_500(xs in prop::collection::vec(prop_oneof![any::<f32>(), Just(f32::NAN), Just(1e30)], 9..36)) {
        let mut obj = String::new();
        for v in xs.chunks(3).filter(|c| c.len() == 3) {
            obj.push_str(&format!("v {} {} {}\n", v[0], v[1], v[2]));
        }
        let n = xs.len() / 3;
        for i in 1..n.saturating_sub(1) {
            obj.push_str(&format!("f 1 {} {}\n", i + 1, i + 2));
        }
        probe("/v1/objects?format=obj&units=mm", "/v1/objects", "application/octet-stream", obj.into_bytes())?;
    }
}

const THREE_FINGER_URDF: &str = include_str!("../fixtures/hand_three_finger.urdf");

/// A multi-finger hand whose workspaces come from its URDF.
fn urdf_hand() -> Value {
    let finger = |n: &str| json!({"name": n, "pad_normal": "radial"});
    json!({
        "name": "fuzz-hand", "type": "multi_finger",
        "min_aperture": 0.0, "max_aperture": 0.2, "finger_width": 0.02, "finger_depth": 0.09,
        "finger_thickness": 0.01, "pad_length": 0.02, "palm": {"x": 0.1, "y": 0.1, "z": 0.04},
        "max_force": 10.0, "mu": 0.5,
        "fingertips": {"count": 3, "pad_cone_deg": 90.0,
                       "fingers": [finger("f1"), finger("f2"), finger("f3")]},
        "urdf": {"xml": THREE_FINGER_URDF, "base_link": "flange", "tcp_link": "tcp",
                 "fingertip_links": ["f1_tip", "f2_tip", "f3_tip"]}
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_as_a_hand_are_never_a_500(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        probe("/v1/hands", "/v1/hands", "application/json", bytes.clone())?;
        probe("/v1/hands", "/v1/hands", "application/yaml", bytes)?;
    }

    #[test]
    fn one_wrong_value_in_a_hand_description_is_never_a_500(
        pick in 0usize..40,
        new in any_json(),
        yaml in any::<bool>(),
    ) {
        let mut d = urdf_hand();
        let mut p = pick;
        replace_nth(&mut d, &mut p, &new);
        if yaml {
            probe("/v1/hands", "/v1/hands", "application/yaml", serde_norway::to_string(&d).unwrap().into_bytes())?;
        } else {
            probe("/v1/hands", "/v1/hands", "application/json", d.to_string().into_bytes())?;
        }
    }

    #[test]
    fn a_cut_or_garbled_urdf_is_never_a_500(cut in 0usize..4000, at in 0usize..4000, junk in "[0-9a-z<>\"/=. -]{0,8}") {
        let xml = THREE_FINGER_URDF;
        let cut = cut.min(xml.len());
        let at = at.min(xml.len());
        // (The fixture is ASCII, but stay on char boundaries all the same.)
        let boundary = |i: usize| (0..=i).rev().find(|&k| xml.is_char_boundary(k)).unwrap_or(0);
        let (cut, at) = (boundary(cut), boundary(at));
        for xml in [xml[..cut].to_owned(), format!("{}{junk}{}", &xml[..at], &xml[at..])] {
            let mut d = urdf_hand();
            d["urdf"]["xml"] = xml.into();
            probe("/v1/hands", "/v1/hands", "application/json", d.to_string().into_bytes())?;
        }
    }
}

/// A search with a hand model, a planning frame and every pose filter.
fn hand_search_request() -> Value {
    json!({
        "object": "builtin:box",
        "object_pose": {"frame_id": "world", "position": [0.5, 0, 0.7], "quaternion": [0, 0, 0, 1]},
        "hand": {"gripper": "builtin:robotiq-2f-85"},
        "search": {"candidates": 200, "seed": 3, "top_k": 2},
        "filters": {"approach_cone": {"axis": [0, 0, -1], "half_angle_deg": 60},
                    "workspace": {"min": [-1, -1, -1], "max": [2, 2, 2]},
                    "min_score": 0.1, "pose_nms": {"translation": 0.01, "rotation_deg": 10}}
    })
}

/// A pose check with a jaw pose that closes on the box.
fn pose_check_request() -> Value {
    use std::f64::consts::FRAC_1_SQRT_2;
    json!({
        "object": "builtin:box", "hand": "builtin:robotiq-2f-85",
        "object_pose": {"frame_id": "world", "position": [0, 0, 0], "quaternion": [0, 0, 0, 1]},
        "poses": [{"position": [0, 0, 0], "quaternion": [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0, 0]}],
        "safety": 1.5, "clearance": 0.01
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Any one value of a hand search or a pose check replaced by any JSON (NaN-like
    /// numbers, huge ones, wrong types) is answered below 500 and as the contract says.
    #[test]
    fn one_wrong_value_in_a_hand_search_or_pose_check_is_never_a_500(pick in 0usize..40, new in any_json()) {
        let mut req = hand_search_request();
        let mut p = pick;
        replace_nth(&mut req, &mut p, &new);
        probe("/v1/search", "/v1/search", "application/json", req.to_string().into_bytes())?;
        let mut req = pose_check_request();
        let mut p = pick;
        replace_nth(&mut req, &mut p, &new);
        probe("/v1/evaluate", "/v1/evaluate", "application/json", req.to_string().into_bytes())?;
    }
}
