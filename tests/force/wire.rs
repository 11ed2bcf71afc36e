//! The `evaluate` JSON contract: field names, defaults, errors by JSON pointer.

use graspd::service::evaluate::run;
use graspd::wire::WireError;
use graspd::wire::error::WireErrorKind;
use graspd::wire::evaluate::{ObjectRef, parse_request};
use serde_json::{Value, json};

/// Example (a) of the paper as a request (the exact hexagon: docs/method.md,
/// "Reproducing the printed examples").
fn example_a() -> Value {
    let s = 0.025 * 30f64.to_radians().cos();
    json!({
        "contacts": [
            {"position": [s, -0.0125, 0.0], "normal": [s, -0.0125, 0.0], "mu": 0.25},
            {"position": [-s, -0.0125, 0.0], "normal": [-s, -0.0125, 0.0], "mu": 0.25},
            {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}
        ],
        "load": {"force": [0.0, 0.0, 10.0], "point": [0.0, 0.0, 0.0], "couple": [0.0, 0.0, 1.0]},
        "optimal": true
    })
}

fn err(v: &Value) -> WireError {
    run(v.to_string().as_bytes()).expect_err("must be rejected")
}

/// `err!(name, json-mutation, pointer, kind)`: one rejected request per line.
macro_rules! rejects {
    ($name:ident, |$v:ident| $mutate:expr, $pointer:expr, $kind:ident) => {
        #[test]
        fn $name() {
            let mut $v = example_a();
            $mutate;
            let e = err(&$v);
            assert_eq!(e.pointer, $pointer, "{e}");
            assert_eq!(e.kind, WireErrorKind::$kind, "{e}");
        }
    };
}

rejects!(
    mu_zero,
    |v| v["contacts"][2]["mu"] = json!(0.0),
    "/contacts/2/mu",
    Invalid
);
rejects!(
    mu_negative,
    |v| v["contacts"][1]["mu"] = json!(-1),
    "/contacts/1/mu",
    Invalid
);
rejects!(
    mu_missing,
    |v| v["contacts"][0].as_object_mut().unwrap().remove("mu"),
    "/contacts/0",
    Malformed
);
rejects!(
    mu_string,
    |v| v["contacts"][2]["mu"] = json!("a"),
    "/contacts/2/mu",
    Malformed
);
rejects!(
    short_position,
    |v| v["contacts"][1]["position"] = json!([1.0, 2.0]),
    "/contacts/1/position",
    Malformed
);
rejects!(
    long_normal,
    |v| v["contacts"][0]["normal"] = json!([1, 2, 3, 4]),
    "/contacts/0/normal",
    Malformed
);
rejects!(
    zero_normal,
    |v| v["contacts"][0]["normal"] = json!([0, 0, 0]),
    "/contacts/0/normal",
    Invalid
);
rejects!(
    short_force,
    |v| v["load"]["force"] = json!([1]),
    "/load/force",
    Malformed
);
rejects!(
    one_contact,
    |v| v["contacts"] = json!([v["contacts"][0].clone()]),
    "/contacts",
    Invalid
);
rejects!(
    seventeen_contacts,
    |v| v["contacts"] = json!(vec![v["contacts"][0].clone(); 17]),
    "/contacts",
    TooLarge
);
rejects!(safety_zero, |v| v["safety"] = json!(0), "/safety", Invalid);
rejects!(
    method_unknown,
    |v| v["method"] = json!("III"),
    "/method",
    Malformed
);
rejects!(
    interaction_unknown,
    |v| v["interaction"] = json!("lp"),
    "/interaction",
    Malformed
);
rejects!(
    object_empty,
    |v| v["object"] = json!("builtin:"),
    "/object",
    Invalid
);
rejects!(
    load_missing,
    |v| v.as_object_mut().unwrap().remove("load"),
    "",
    Malformed
);
rejects!(
    optimal_not_bool,
    |v| v["optimal"] = json!(1),
    "/optimal",
    Malformed
);

#[test]
fn out_of_range_number_names_its_field() {
    let text = example_a().to_string().replace("10.0", "1e400");
    let e = run(text.as_bytes()).unwrap_err();
    assert_eq!(e.pointer, "/load/force/2", "{e}");
    assert_eq!(e.kind, WireErrorKind::Malformed);
}

#[test]
fn invalid_json_and_trailing_bytes_are_malformed() {
    for bad in [&b"{"[..], b"", b"nul", b"[]", b"{} {}", b"\xff\xfe"] {
        let e = run(bad).unwrap_err();
        assert_eq!(e.kind, WireErrorKind::Malformed, "{e}");
    }
    let mut text = example_a().to_string();
    text.push_str(" x");
    assert!(
        run(text.as_bytes())
            .unwrap_err()
            .message
            .contains("trailing")
    );
}

#[test]
fn example_a_response_has_the_contract_fields() {
    let resp = run(example_a().to_string().as_bytes()).unwrap();
    let v = serde_json::to_value(&resp).unwrap();
    assert_eq!(v["status"], "ok");
    assert_eq!(v["reason"], Value::Null);
    for k in ["direction", "point", "force", "moment", "pitch"] {
        assert!(v["wrench_axis"].get(k).is_some(), "wrench_axis.{k}");
    }
    for k in [
        "force",
        "equilibrating_force",
        "interaction_force",
        "interaction_magnitude",
        "lower_bound",
        "tan_phi_predicted",
        "tan_phi_actual",
        "normal_force",
        "slips",
    ] {
        assert!(v["fingers"][0].get(k).is_some(), "fingers[0].{k}");
    }
    for k in [
        "lp_max_interaction",
        "socp_max_finger_force",
        "socp_sum_normal",
        "socp_status",
    ] {
        assert!(v["optimal"].get(k).is_some(), "optimal.{k}");
    }
    assert!(v["residual"]["force"].as_f64().unwrap() < 1e-12);
    let f3 = &v["fingers"][2];
    assert!((f3["interaction_force"][1].as_f64().unwrap() + 54.9747).abs() < 0.01);
    assert!((f3["equilibrating_force"][0].as_f64().unwrap() + 13.3333).abs() < 0.01);
    assert!((f3["tan_phi_actual"].as_f64().unwrap() - 0.25).abs() < 1e-9);
    assert_eq!(f3["slips"], false);
    assert_eq!(v["normals_source"], "request");
    assert_eq!(v["method"], "I");
    assert_eq!(v["interaction"], "combinatorial");
}

#[test]
fn defaults_and_optional_fields() {
    let mut v = example_a();
    v.as_object_mut().unwrap().remove("optimal");
    v["load"].as_object_mut().unwrap().remove("point");
    for c in v["contacts"].as_array_mut().unwrap() {
        c.as_object_mut().unwrap().remove("normal");
    }
    let resp = serde_json::to_value(run(v.to_string().as_bytes()).unwrap()).unwrap();
    assert!(resp.get("optimal").is_none(), "optimal only when asked");
    assert_eq!(resp["fingers"][0]["tan_phi_actual"], Value::Null);
    assert_eq!(resp["fingers"][0]["slips"], Value::Null);
    assert_eq!(resp["normals_source"], "postulated");
    assert!((resp["fingers"][0]["tan_phi_predicted"].as_f64().unwrap() - 0.25).abs() < 1e-9);
}

#[test]
fn safety_builds_for_the_design_mu() {
    let mut v = example_a();
    v["safety"] = json!(2.0);
    let resp = run(v.to_string().as_bytes()).unwrap();
    for f in &resp.fingers {
        assert!((f.design_mu - 0.125).abs() < 1e-15);
        assert!((f.tan_phi_predicted.unwrap() - 0.125).abs() < 1e-9);
        assert_eq!(f.slips, Some(false));
    }
}

#[test]
fn zero_load_force_is_a_status_not_an_error() {
    let mut v = example_a();
    v["load"]["force"] = json!([0, 0, 0]);
    let resp = run(v.to_string().as_bytes()).unwrap();
    assert_eq!(resp.status, graspd::force::Status::IllPosed);
    assert!(resp.reason.unwrap().contains("zero"));
    assert!(resp.wrench_axis.is_none());
}

#[test]
fn object_field_is_carried() {
    let mut v = example_a();
    v["object"] = json!("builtin:hexnut");
    let req = parse_request(v.to_string().as_bytes()).unwrap();
    assert_eq!(req.object_ref(), Some(ObjectRef::Builtin("hexnut")));
    v["object"] = json!("9f2c");
    let req = parse_request(v.to_string().as_bytes()).unwrap();
    assert_eq!(req.object_ref(), Some(ObjectRef::Id("9f2c")));
    let (contacts, _, options, optimal) = req.to_problem();
    assert_eq!(contacts.len(), 3);
    assert_eq!(options.safety, 1.0);
    assert!(optimal);
}
