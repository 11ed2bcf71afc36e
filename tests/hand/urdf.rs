//! A hand from its URDF (`urdf` block of a description): the TCP offset against the
//! joint origins composed by hand, the derived fingertip workspaces against an
//! independent forward kinematics of the fixtures, and every error naming its field.
//!
//! Fixtures (hand-written, documented inside): `tests/fixtures/hand_three_finger.urdf`
//! and `tests/fixtures/hand_parallel_jaw.urdf`.

use graspd::hand::HandDescription;
use graspd::hand::description::Workspace;
use graspd::hand::urdf::PAD;
use graspd::wire::WireErrorKind;
use nalgebra::{Matrix3, Vector3};
use serde_json::{Value, json};
use std::f64::consts::FRAC_PI_2;

const THREE: &str = include_str!("../fixtures/hand_three_finger.urdf");
const JAW: &str = include_str!("../fixtures/hand_parallel_jaw.urdf");

/// The three-finger hand with its URDF and no workspaces, with `edit` applied.
fn three(edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let finger = |n: &str| json!({"name": n, "pad_normal": "radial"});
    let mut v = json!({
        "name": "urdf-three", "type": "multi_finger",
        "min_aperture": 0.0, "max_aperture": 0.2, "finger_width": 0.02, "finger_depth": 0.09,
        "finger_thickness": 0.01, "pad_length": 0.02, "palm": {"x": 0.1, "y": 0.1, "z": 0.04},
        "max_force": 10.0, "mu": 0.5,
        "fingertips": {"count": 3, "fingers": [finger("f1"), finger("f2"), finger("f3")]},
        "urdf": {"xml": THREE, "base_link": "flange", "tcp_link": "tcp",
                 "fingertip_links": ["f1_tip", "f2_tip", "f3_tip"]}
    });
    edit(&mut v);
    serde_json::to_vec(&v).unwrap()
}

/// The parallel jaw with its URDF, with `edit` applied.
fn jaw(edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let mut v = serde_json::to_value(graspd::hand::builtin::get("franka-hand").unwrap()).unwrap();
    v["name"] = "urdf-jaw".into();
    v["urdf"] = json!({"xml": JAW, "base_link": "flange", "tcp_link": "tcp"});
    edit(&mut v);
    serde_json::to_vec(&v).unwrap()
}

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}
fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}
fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

#[track_caller]
fn near(a: &[f64], b: &[f64], tol: f64) {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(d <= tol, "{a:?} vs {b:?} (off by {d})");
}

#[test]
fn the_tcp_offset_is_the_joint_origins_composed() {
    let d = HandDescription::from_json(&three(|_| ())).unwrap();
    let pose = d.tcp_in_base().expect("derived");
    // flange -> palm: xyz (0, 0, 0.05), rpy (0.1, 0.2, 0.3); palm -> tcp: xyz (0, 0, 0.03), yaw 90°.
    let r_palm = rz(0.3) * ry(0.2) * rx(0.1);
    let want_p = Vector3::new(0.0, 0.0, 0.05) + r_palm * Vector3::new(0.0, 0.0, 0.03);
    let want_r = r_palm * rz(FRAC_PI_2);
    near(pose.position().as_slice(), want_p.as_slice(), 1e-12);
    let got_r = pose.iso.rotation.to_rotation_matrix().into_inner();
    near(got_r.as_slice(), want_r.as_slice(), 1e-12);
    // The wire form: a unit quaternion with w >= 0, position as computed.
    let wire = d.urdf.as_ref().unwrap().tcp_in_base.unwrap();
    let q = wire.quaternion_xyzw;
    assert!(q[3] >= 0.0 && (q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-12);
    near(&wire.position, want_p.as_slice(), 1e-12);

    let j = HandDescription::from_json(&jaw(|_| ())).unwrap();
    let pose = j.tcp_in_base().unwrap();
    near(pose.position().as_slice(), &[0.0, 0.0, 0.16], 1e-12);
    let got_r = pose.iso.rotation.to_rotation_matrix().into_inner();
    near(
        got_r.as_slice(),
        rz(std::f64::consts::FRAC_PI_4).as_slice(),
        1e-12,
    );
    assert!(
        j.fingertips.is_none(),
        "nothing is derived for a parallel jaw's fingers"
    );
}

/// Fingertip `n` (1..=3) of the fixture in the TCP frame at joint values `q1`, `q2`.
fn tip_in_tcp(n: usize, q1: f64, q2: f64) -> Vector3<f64> {
    let a = (n as f64 - 1.0) * 120f64.to_radians();
    let mount = Vector3::new(0.04 * a.cos(), 0.04 * a.sin(), 0.02);
    let z = |l: f64| Vector3::new(0.0, 0.0, l);
    let in_palm = mount + rz(a) * ry(q1) * (z(0.05) + ry(q2) * z(0.04));
    rz(FRAC_PI_2).transpose() * (in_palm - z(0.03))
}

fn boxes(d: &HandDescription) -> Vec<([f64; 3], [f64; 3])> {
    d.fingertips
        .as_ref()
        .unwrap()
        .fingers
        .iter()
        .map(|f| match f.workspace {
            Workspace::Box { min, max } => (min, max),
            other => panic!("not a box: {other:?}"),
        })
        .collect()
}

#[test]
fn derived_workspaces_hold_every_reachable_fingertip_and_little_else() {
    let d = HandDescription::from_json(&three(|_| ())).unwrap();
    for (i, (min, max)) in boxes(&d).into_iter().enumerate() {
        let n = i + 1;
        let q2_of = |q1: f64, q2: f64| if n == 3 { 0.8 * q1 + 0.1 } else { q2 };
        let inside = |p: &Vector3<f64>| (0..3).all(|k| min[k] <= p[k] && p[k] <= max[k]);
        let zero = tip_in_tcp(n, 0.0, q2_of(0.0, 0.0));
        assert!(
            inside(&zero),
            "finger {n}: zero pose {zero:?} outside {min:?}..{max:?}"
        );
        // A dense sweep of the joint ranges: every tip inside, and the box no bigger
        // than the sweep's own box plus the padding.
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for s in 0..=60 {
            for t in 0..=60 {
                let q1 = -0.5 + 1.5 * s as f64 / 60.0;
                let p = tip_in_tcp(n, q1, q2_of(q1, 1.2 * t as f64 / 60.0));
                assert!(inside(&p), "finger {n}: {p:?} outside {min:?}..{max:?}");
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        for k in 0..3 {
            assert!(
                min[k] >= lo[k] - PAD - 1e-9 && max[k] <= hi[k] + PAD + 1e-9,
                "finger {n} axis {k}"
            );
        }
    }
    // The other fingers' tips are elsewhere: the boxes are the fingers' own.
    let b = boxes(&d);
    let p2 = tip_in_tcp(2, 0.0, 0.0);
    assert!(!(0..3).all(|k| b[0].0[k] <= p2[k] && p2[k] <= b[0].1[k]));
}

#[test]
fn a_given_workspace_is_kept_and_a_derived_description_reads_back_the_same() {
    let given = json!({"shape": "box", "min": [-0.01, -0.06, 0.0], "max": [0.01, -0.02, 0.1]});
    let d = HandDescription::from_json(&three(|v| {
        v["fingertips"]["fingers"][0]["workspace"] = given.clone()
    }))
    .unwrap();
    assert_eq!(
        serde_json::to_value(boxes(&d)[0]).unwrap(),
        json!([[-0.01, -0.06, 0.0], [0.01, -0.02, 0.1]])
    );
    // What the service stores and answers parses back to itself (same id on re-post).
    let d = HandDescription::from_json(&three(|_| ())).unwrap();
    let again = HandDescription::from_json(&serde_json::to_vec(&d).unwrap()).unwrap();
    assert_eq!(again, d);
    assert_eq!(HandDescription::from_yaml(&d.to_yaml()).unwrap(), d);
}

#[track_caller]
fn fails_at(bytes: &[u8], kind: WireErrorKind, pointer: &str, says: &str) {
    let e = HandDescription::from_json(bytes).unwrap_err();
    assert_eq!((e.kind, e.pointer.as_str()), (kind, pointer), "{e}");
    assert!(e.message.contains(says), "{e:?} should say {says:?}");
}

macro_rules! urdf_error {
    ($name:ident, $bytes:expr, $kind:ident, $pointer:expr, $says:expr) => {
        #[test]
        fn $name() {
            fails_at(&$bytes, WireErrorKind::$kind, $pointer, $says);
        }
    };
}

urdf_error!(
    unparsable_xml,
    three(|v| v["urdf"]["xml"] = "<robot name=\"x\"><link".into()),
    Invalid,
    "/urdf/xml",
    "does not parse"
);
urdf_error!(
    missing_tcp_link,
    three(|v| v["urdf"]["tcp_link"] = "nope".into()),
    Invalid,
    "/urdf/tcp_link",
    "link \"nope\" is not in the URDF; it has: flange, palm, tcp, loose, f1_root"
);
urdf_error!(
    missing_base_link,
    three(|v| v["urdf"]["base_link"] = "base".into()),
    Invalid,
    "/urdf/base_link",
    "\"base\" is not in the URDF"
);
urdf_error!(
    missing_fingertip_link,
    three(|v| v["urdf"]["fingertip_links"][1] = "f9_tip".into()),
    Invalid,
    "/urdf/fingertip_links/1",
    "link \"f9_tip\" is not in the URDF; it has: "
);
urdf_error!(
    loose_fingertip,
    three(|v| v["urdf"]["fingertip_links"][2] = "loose".into()),
    Invalid,
    "/urdf/fingertip_links/2",
    "not connected"
);
urdf_error!(
    joint_defined_twice,
    three(|v| v["urdf"]["xml"] = THREE.replace("name=\"f2_j2\"", "name=\"f1_j2\"").into()),
    Invalid,
    "/urdf/xml",
    "joint \"f1_j2\" is defined twice"
);
urdf_error!(
    loose_tcp,
    three(|v| v["urdf"]["tcp_link"] = "loose".into()),
    Invalid,
    "/urdf/tcp_link",
    "not connected"
);
urdf_error!(
    fingertip_is_the_palm,
    three(|v| v["urdf"]["fingertip_links"][0] = "tcp".into()),
    Invalid,
    "/urdf/fingertip_links/0",
    "tcp_link itself"
);
urdf_error!(
    fewer_links_than_fingers,
    three(|v| v["urdf"]["fingertip_links"] = json!(["f1_tip", "f2_tip"])),
    Invalid,
    "/urdf/fingertip_links",
    "3 fingers but fingertip_links names 2"
);
urdf_error!(
    fewer_links_than_fingers_with_workspaces,
    three(|v| {
        v["urdf"]["fingertip_links"] = json!(["f1_tip", "f2_tip"]);
        v["fingertips"]["fingers"][2]["workspace"] =
            json!({"shape": "box", "min": [0, 0, 0], "max": [1, 1, 1]});
    }),
    Invalid,
    "/urdf/fingertip_links",
    "3 fingers but fingertip_links names 2"
);
urdf_error!(
    no_urdf_no_workspace,
    three(|v| {
        v.as_object_mut().unwrap().remove("urdf");
    }),
    Malformed,
    "/fingertips/fingers/0/workspace",
    "or a urdf block"
);
urdf_error!(
    wrong_tcp_in_base,
    three(|v| v["urdf"]["tcp_in_base"] =
        json!({"position": [0, 0, 0.08], "quaternion_xyzw": [0, 0, 0, 1]})),
    Invalid,
    "/urdf/tcp_in_base",
    "derived from the URDF"
);
urdf_error!(
    unknown_urdf_field,
    three(|v| v["urdf"]["package"] = "x".into()),
    Malformed,
    "/urdf/package",
    "unknown field `package`"
);
urdf_error!(
    floating_finger_joint,
    three(|v| v["urdf"]["xml"] = THREE
        .replace(
            "name=\"f2_j1\" type=\"revolute\"",
            "name=\"f2_j1\" type=\"floating\""
        )
        .into()),
    Invalid,
    "/urdf/fingertip_links/1",
    "floating"
);
urdf_error!(
    joint_to_a_missing_link,
    three(|v| v["urdf"]["xml"] = THREE
        .replace("<child link=\"f3_tip\"/>", "<child link=\"f3_top\"/>")
        .into()),
    Invalid,
    "/urdf/xml",
    "names child link \"f3_top\", which is not in the URDF"
);
urdf_error!(
    jaw_with_three_fingertips,
    jaw(|v| v["urdf"]["fingertip_links"] = json!(["left_finger", "right_finger", "body"])),
    Invalid,
    "/urdf/fingertip_links",
    "a parallel jaw has 2 fingertips"
);

#[test]
fn a_parallel_jaw_may_name_its_fingertip_links_and_they_are_checked() {
    let d = HandDescription::from_json(&jaw(|v| {
        v["urdf"]["fingertip_links"] = json!(["left_finger", "right_finger"])
    }))
    .unwrap();
    assert_eq!(d.urdf.unwrap().fingertip_links.len(), 2);
    fails_at(
        &jaw(|v| v["urdf"]["fingertip_links"] = json!(["left_finger", "middle_finger"])),
        WireErrorKind::Invalid,
        "/urdf/fingertip_links/1",
        "\"middle_finger\" is not in the URDF",
    );
}

#[test]
fn yaml_descriptions_with_a_urdf_name_the_same_pointers() {
    let mut v: Value = serde_json::from_slice(&three(|_| ())).unwrap();
    v["urdf"]["tcp_link"] = "nope".into();
    let yaml = serde_norway::to_string(&v).unwrap();
    let e = HandDescription::from_yaml(&yaml).unwrap_err();
    assert_eq!(e.pointer, "/urdf/tcp_link", "{e}");
    v["urdf"]["tcp_link"] = "tcp".into();
    let d = HandDescription::from_yaml(&serde_norway::to_string(&v).unwrap()).unwrap();
    assert_eq!(d, HandDescription::from_json(&three(|_| ())).unwrap());
}

#[test]
fn joints_in_a_loop_are_refused_not_followed_forever() {
    let looped = THREE.replace(
        "</robot>",
        r#"<link name="ring"/>
  <joint name="ring_a" type="fixed"><parent link="loose"/><child link="ring"/></joint>
  <joint name="ring_b" type="fixed"><parent link="ring"/><child link="loose"/></joint>
</robot>"#,
    );
    fails_at(
        &three(|v| {
            v["urdf"]["xml"] = looped.clone().into();
            v["urdf"]["fingertip_links"][2] = "ring".into();
        }),
        WireErrorKind::Invalid,
        "/urdf/xml",
        "form a loop",
    );
    let mimics = THREE.replace(
        r#"<limit lower="-0.5" upper="1.0" effort="5" velocity="1"/>
  </joint>
  <joint name="f3_j2""#,
        r#"<limit lower="-0.5" upper="1.0" effort="5" velocity="1"/>
    <mimic joint="f3_j2"/>
  </joint>
  <joint name="f3_j2""#,
    );
    assert_ne!(mimics, THREE, "the fixture has the text replaced");
    fails_at(
        &three(|v| v["urdf"]["xml"] = mimics.into()),
        WireErrorKind::Invalid,
        "/urdf/xml",
        "the mimics form a loop",
    );
}

#[test]
fn limits_past_half_a_turn_are_sampled_as_given() {
    // f1_j1 over [3.5, 4.0] rad: beyond pi, and without zero.
    let xml = THREE.replacen(
        r#"<limit lower="-0.5" upper="1.0""#,
        r#"<limit lower="3.5" upper="4.0""#,
        1,
    );
    assert_ne!(xml, THREE);
    let d = HandDescription::from_json(&three(|v| v["urdf"]["xml"] = xml.into())).unwrap();
    let (min, max) = boxes(&d)[0];
    for (q1, q2) in [(3.5, 0.0), (4.0, 1.2), (3.75, 0.6)] {
        let p = tip_in_tcp(1, q1, q2);
        assert!(
            (0..3).all(|k| min[k] <= p[k] && p[k] <= max[k]),
            "{q1} {q2}: {p:?}"
        );
    }
    let rest = tip_in_tcp(1, 0.0, 0.0);
    assert!(
        !(0..3).all(|k| min[k] <= rest[k] && rest[k] <= max[k]),
        "q1 = 0 is out of the limits"
    );
}
