//! The format from the content (issue 27): an upload whose bytes are recognisably
//! another format than the one declared is told which, by name; one sent without
//! `format` is read as what its bytes are. Real files: a YCB scan (OBJ), the glTF
//! sample box (GLB), a Robotiq COLLADA mesh, a PyBullet URDF.

use super::domain::cube_stl;
use crate::util;
use graspd::service::Config;
use util::TestServer;
use util::contract::Contract;

const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];

fn fixture(path: &str) -> Vec<u8> {
    std::fs::read(format!(
        "{}/tests/fixtures/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn a_file_sent_as_another_format_is_told_what_it_looks_like() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let obj = fixture("scans/banana_011.obj");
    let glb = fixture("models/gltf_box/Box.glb");
    let dae = fixture("models/robotiq_2f_85/meshes/left_knuckle.dae");
    let urdf = fixture("models/pybullet/duck_vhacd.urdf");
    let stl = cube_stl(0.05);
    for (declared, body, looks, fix) in [
        ("stl", &obj, "an OBJ file", "format=obj"),
        ("obj", &stl, "an STL file", "format=stl"),
        ("glb", &stl, "an STL file", "format=stl"),
        ("gltf", &glb, "a binary glTF (.glb) file", "format=glb"),
        ("ply", &dae, "a COLLADA (.dae) file", "format=dae"),
        ("dae", &urdf, "a URDF", "format=urdf"),
    ] {
        let r = s.call(
            "POST",
            &format!("/v1/objects?format={declared}"),
            OCTET,
            body,
        );
        assert_eq!(r.status, 422, "{declared}: {}", r.text());
        c.check("POST", "/v1/objects", &r);
        let detail = r.json()["detail"].as_str().unwrap().to_owned();
        assert!(
            detail.contains(&format!("this looks like {looks}, not {declared}"))
                && detail.contains(fix),
            "{declared}: {detail}"
        );
        assert_eq!(r.json()["code"], "wrong_format", "{}", r.text());
    }
}

#[test]
fn format_may_be_left_out_when_the_bytes_say_it() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    for (body, format) in [
        (fixture("scans/banana_011.obj"), "obj"),
        (fixture("models/gltf_box/Box.glb"), "glb"),
        (
            fixture("models/robotiq_2f_85/meshes/left_knuckle.dae"),
            "dae",
        ),
        (cube_stl(0.05), "stl"),
    ] {
        let r = s.call("POST", "/v1/objects", OCTET, &body);
        assert!(r.status == 201 || r.status == 200, "{format}: {}", r.text());
        c.check("POST", "/v1/objects", &r);
        let answer = r.json();
        assert_eq!(answer["report"]["detected_format"], format, "{answer}");
        assert_eq!(answer["format"], format, "{answer}");
        // The same bytes declared get the same object, without the detection note.
        let declared = s.call(
            "POST",
            &format!("/v1/objects?format={format}"),
            OCTET,
            &body,
        );
        assert_eq!(declared.status, 200, "{}", declared.text());
        assert_eq!(declared.json()["id"], answer["id"]);
        assert!(declared.json()["report"].get("detected_format").is_none());
    }
    for (body, says) in [
        (
            b"hello, not a mesh\n".to_vec(),
            "not recognisably any format",
        ),
        (Vec::new(), "the body is empty"),
        (
            fixture("models/pybullet/duck_vhacd.urdf"),
            "multipart/form-data with format=urdf",
        ),
    ] {
        let r = s.call("POST", "/v1/objects", OCTET, &body);
        assert_eq!(r.status, 400, "{}", r.text());
        c.check("POST", "/v1/objects", &r);
        let detail = r.json()["detail"].as_str().unwrap().to_owned();
        assert!(
            detail.contains("format") && detail.contains(says),
            "{detail}"
        );
    }
}
