//! Hand descriptions: the built-ins validate and carry their data-sheet figures,
//! descriptions round-trip through JSON and YAML, and bad ones name the field.

use graspd::hand::builtin;
use graspd::hand::description::{HandDescription, HandKind, PadNormal, Workspace};
use graspd::wire::WireErrorKind;

fn json(d: &HandDescription) -> serde_json::Value {
    serde_json::to_value(d).unwrap()
}

/// The Robotiq description as JSON, with `edit` applied.
fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let mut v = json(&builtin::get("robotiq-2f-85").unwrap());
    edit(&mut v);
    serde_json::to_vec(&v).unwrap()
}

fn barrett_edited(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let mut v = json(&builtin::get("barrett-bh8").unwrap());
    edit(&mut v);
    serde_json::to_vec(&v).unwrap()
}

#[test]
fn builtins_validate_with_their_data_sheet_figures() {
    for name in builtin::NAMES {
        let d = builtin::get(&format!("builtin:{name}")).unwrap();
        d.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&d.name, name);
    }
    let r = builtin::get("robotiq-2f-85").unwrap();
    assert_eq!(
        (r.kind, r.max_aperture, r.max_force),
        (HandKind::ParallelJaw, 0.085, 235.0)
    );
    let f = builtin::get("franka-hand").unwrap();
    assert_eq!(
        (f.kind, f.max_aperture, f.max_force),
        (HandKind::ParallelJaw, 0.08, 70.0)
    );
    let b = builtin::get("barrett-bh8").unwrap();
    assert_eq!((b.kind, b.finger_count()), (HandKind::MultiFinger, 3));
    let a = builtin::get("allegro").unwrap();
    assert_eq!((a.kind, a.finger_count()), (HandKind::MultiFinger, 4));
    assert_eq!(r.finger_count(), 2);
    assert!(builtin::get("builtin:nope").is_none());
}

#[test]
fn descriptions_round_trip_json_and_yaml() {
    for name in builtin::NAMES {
        let d = builtin::get(name).unwrap();
        let text = serde_json::to_vec(&d).unwrap();
        assert_eq!(HandDescription::from_json(&text).unwrap(), d, "{name} json");
        let yaml = d.to_yaml();
        assert_eq!(
            HandDescription::from_yaml(&yaml).unwrap(),
            d,
            "{name} yaml:\n{yaml}"
        );
    }
}

#[test]
fn a_hand_written_yaml_description_parses() {
    let yaml = r#"
name: my-gripper
type: multi_finger
min_aperture: 0.0
max_aperture: 0.2
finger_width: 0.02
finger_depth: 0.1
finger_thickness: 0.01
pad_length: 0.02
palm: {x: 0.1, y: 0.1, z: 0.05}
max_force: 12
mu: 0.6
fingertips:
  count: 2
  fingers:
    - name: a
      workspace: {shape: annulus, r_min: 0.0, r_max: 0.1, z_min: 0.01, z_max: 0.12, azimuth_deg: [-30, 30]}
      pad_normal: radial
    - name: b
      workspace: {shape: box, min: [-0.1, -0.02, 0.01], max: [0.0, 0.02, 0.1]}
      pad_normal: [1, 0, 0]
"#;
    let d = HandDescription::from_yaml(yaml).unwrap();
    let t = d.fingertips.as_ref().unwrap();
    assert_eq!(t.pad_cone_deg, 90.0);
    assert!(matches!(
        t.fingers[0].workspace,
        Workspace::Annulus {
            azimuth_deg: Some([-30.0, 30.0]),
            ..
        }
    ));
    assert_eq!(t.fingers[0].pad_normal, PadNormal::RADIAL);
    assert_eq!(t.fingers[1].pad_normal, PadNormal::Fixed([1.0, 0.0, 0.0]));
    assert_eq!(d.frame.approach, "+z");
}

#[track_caller]
fn invalid_at(bytes: &[u8], pointer: &str) {
    let e = HandDescription::from_json(bytes).unwrap_err();
    assert_eq!(e.pointer, pointer, "{e}");
    assert_eq!(e.kind, WireErrorKind::Invalid, "{e}");
}

#[test]
fn bad_values_name_the_field() {
    invalid_at(
        &edited(|v| v["min_aperture"] = (-0.01).into()),
        "/min_aperture",
    );
    invalid_at(
        &edited(|v| v["max_aperture"] = (-0.01).into()),
        "/max_aperture",
    );
    invalid_at(
        &edited(|v| v["min_aperture"] = 0.09.into()),
        "/min_aperture",
    );
    invalid_at(&edited(|v| v["mu"] = 0.0.into()), "/mu");
    invalid_at(&edited(|v| v["max_force"] = (-1.0).into()), "/max_force");
    invalid_at(&edited(|v| v["palm"]["y"] = 0.0.into()), "/palm/y");
    invalid_at(&edited(|v| v["pad_length"] = 1.0.into()), "/pad_length");
    invalid_at(&edited(|v| v["name"] = " ".into()), "/name");
    invalid_at(
        &edited(|v| v["frame"] = serde_json::json!({"approach": "-z", "closing": "+x"})),
        "/frame/approach",
    );
    invalid_at(
        &edited(|v| v["type"] = "multi_finger".into()),
        "/fingertips",
    );
    let tips = json(&builtin::get("barrett-bh8").unwrap())["fingertips"].clone();
    invalid_at(&edited(|v| v["fingertips"] = tips), "/fingertips");
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["count"] = 0.into()),
        "/fingertips/count",
    );
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["count"] = 2.into()),
        "/fingertips/fingers",
    );
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["count"] = 11.into()),
        "/fingertips/count",
    );
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["pad_cone_deg"] = 0.0.into()),
        "/fingertips/pad_cone_deg",
    );
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["fingers"][1]["workspace"]["r_max"] = 0.0.into()),
        "/fingertips/fingers/1/workspace/r_max",
    );
    invalid_at(
        &barrett_edited(|v| v["fingertips"]["fingers"][2]["workspace"]["z_max"] = 0.0.into()),
        "/fingertips/fingers/2/workspace/z_max",
    );
    invalid_at(
        &barrett_edited(|v| {
            v["fingertips"]["fingers"][0]["workspace"]["azimuth_deg"] = serde_json::json!([30, 10])
        }),
        "/fingertips/fingers/0/workspace/azimuth_deg",
    );
    let mut allegro = json(&builtin::get("allegro").unwrap());
    allegro["fingertips"]["fingers"][3]["workspace"]["max"][2] = (-1.0).into();
    invalid_at(
        &serde_json::to_vec(&allegro).unwrap(),
        "/fingertips/fingers/3/workspace/max/2",
    );
    let mut allegro = json(&builtin::get("allegro").unwrap());
    allegro["fingertips"]["fingers"][0]["pad_normal"] = serde_json::json!([0, 0, 0]);
    invalid_at(
        &serde_json::to_vec(&allegro).unwrap(),
        "/fingertips/fingers/0/pad_normal",
    );
}

#[test]
fn malformed_input_names_the_field() {
    let e = HandDescription::from_json(&edited(|v| v["max_aperture"] = "wide".into())).unwrap_err();
    assert_eq!(
        (e.kind, e.pointer.as_str()),
        (WireErrorKind::Malformed, "/max_aperture")
    );
    let e = HandDescription::from_json(&edited(|v| v["type"] = "suction".into())).unwrap_err();
    assert_eq!(
        (e.kind, e.pointer.as_str()),
        (WireErrorKind::Malformed, "/type")
    );
    let e = HandDescription::from_json(&edited(|v| v["stroke"] = 0.1.into())).unwrap_err();
    assert_eq!(
        e.kind,
        WireErrorKind::Malformed,
        "unknown fields are refused: {e}"
    );
    let e = HandDescription::from_json(&barrett_edited(|v| {
        v["fingertips"]["fingers"][1]["workspace"] = serde_json::json!({"shape": "sphere"})
    }))
    .unwrap_err();
    assert_eq!(
        (e.kind, e.pointer.as_str()),
        (
            WireErrorKind::Malformed,
            "/fingertips/fingers/1/workspace/shape"
        )
    );
    assert!(HandDescription::from_json(b"{").is_err());
}

#[test]
fn non_finite_yaml_numbers_name_the_field() {
    // JSON cannot spell NaN or infinity; YAML can.
    let d = builtin::get("robotiq-2f-85").unwrap();
    let yaml = d.to_yaml().replace("mu: 0.5", "mu: .nan");
    assert!(yaml.contains(".nan"));
    let e = HandDescription::from_yaml(&yaml).unwrap_err();
    assert_eq!(
        (e.kind, e.pointer.as_str()),
        (WireErrorKind::Invalid, "/mu")
    );
    let yaml = d
        .to_yaml()
        .replace("max_aperture: 0.085", "max_aperture: .inf");
    let e = HandDescription::from_yaml(&yaml).unwrap_err();
    assert_eq!(e.pointer, "/max_aperture");
    let e =
        HandDescription::from_yaml("name: x\ntype: parallel_jaw\nmin_aperture: [1]\n").unwrap_err();
    assert_eq!(
        (e.kind, e.pointer.as_str()),
        (WireErrorKind::Malformed, "/min_aperture")
    );
}

#[test]
fn duplicate_keys_are_refused_not_collapsed() {
    // A duplicate that silently kept the last value would also change the content id.
    let text = String::from_utf8(edited(|_| ())).unwrap();
    let twice = text.replacen("\"mu\":0.5", "\"mu\":0.5,\"mu\":0.9", 1);
    assert_ne!(twice, text);
    let e = HandDescription::from_json(twice.as_bytes()).unwrap_err();
    assert_eq!(e.kind, WireErrorKind::Malformed, "{e}");
    assert!(e.message.contains("duplicate field `mu`"), "{e}");
    let nested = text.replacen("\"x\":0.15", "\"x\":0.15,\"x\":0.2", 1);
    assert_ne!(nested, text);
    let e = HandDescription::from_json(nested.as_bytes()).unwrap_err();
    assert!(e.pointer.starts_with("/palm"), "{e}");
    let yaml = "name: a\nname: b\n";
    let e = HandDescription::from_yaml(yaml).unwrap_err();
    assert_eq!(e.kind, WireErrorKind::Malformed, "{e}");
}
