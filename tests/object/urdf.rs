//! URDF bundles: geometry, origins, scale, package:// and relative paths, fixed
//! joints merged, inertial data; and each bad URDF class with its own fixture.

use crate::util::object as object_common;
use graspd::force::Vec3;
use graspd::object::{Limits, LoadError, LoadErrorKind as K, Units, bundle, load_urdf_bundle};
use object_common::*;
use std::collections::BTreeMap;

const INERTIA: &str = r#"<inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>"#;

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="thing">{body}</robot>"#)
}

fn link(name: &str, mass: Option<(f64, [f64; 3])>, geometry: &str) -> String {
    let inertial = mass
        .map(|(m, c)| {
            format!(
                r#"<inertial><origin xyz="{} {} {}"/><mass value="{m}"/>{INERTIA}</inertial>"#,
                c[0], c[1], c[2]
            )
        })
        .unwrap_or_default();
    format!(r#"<link name="{name}">{inertial}{geometry}</link>"#)
}

fn fixed(name: &str, parent: &str, child: &str, xyz: [f64; 3]) -> String {
    format!(
        r#"<joint name="{name}" type="fixed"><origin xyz="{} {} {}" rpy="0 0 0"/><parent link="{parent}"/><child link="{child}"/></joint>"#,
        xyz[0], xyz[1], xyz[2]
    )
}

fn bundle_of(files: &[(&str, Vec<u8>)]) -> BTreeMap<String, Vec<u8>> {
    files
        .iter()
        .map(|(k, v)| (k.to_string(), v.clone()))
        .collect()
}

fn load(files: &BTreeMap<String, Vec<u8>>) -> Result<graspd::object::PreparedObject, LoadError> {
    load_urdf_bundle(files, None, Units::M, &Limits::default(), "urdf")
}

fn err(files: &BTreeMap<String, Vec<u8>>) -> LoadError {
    let e = load(files).map(|o| o.report).unwrap_err();
    assert!(e.to_string().contains("how to fix"), "{e}");
    e
}

#[test]
fn two_links_fixed_joint_mesh_and_primitive() {
    let (v, f) = l_block();
    // The block in mm via scale, referenced with package://; a box via a relative path's sibling link.
    let base = link(
        "base",
        Some((0.3, [0.0, 0.0, 0.0])),
        r#"<visual><geometry><sphere radius="5"/></geometry></visual>
           <collision><origin xyz="0 0 0"/><geometry><box size="0.02 0.02 0.02"/></geometry></collision>"#,
    );
    let arm = link(
        "arm",
        Some((0.1, [0.0, 0.0, 0.04])),
        r#"<collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><mesh filename="package://thing/meshes/block.stl" scale="0.001 0.001 0.001"/></geometry></collision>"#,
    );
    let tip = link(
        "tip",
        None,
        r#"<visual><origin xyz="0 0 0"/><geometry><mesh filename="../meshes/block.obj" scale="0.001 0.001 0.001"/></geometry></visual>"#,
    );
    let urdf = robot(
        &(base
            + &arm
            + &tip
            + &fixed("j1", "base", "arm", [0.1, 0.0, 0.0])
            + &fixed("j2", "arm", "tip", [0.0, 0.2, 0.0])),
    );
    let files = bundle_of(&[
        ("urdf/thing.urdf", urdf.into_bytes()),
        ("thing/meshes/block.stl", stl_binary(&v, &f)),
        ("meshes/block.obj", obj(&v, &f)),
    ]);
    let o = load(&files).unwrap();
    // Mass and COM: 0.3 kg at the root origin, 0.1 kg at (0.1, 0, 0.04).
    assert!((o.mass.unwrap() - 0.4).abs() < 1e-12);
    assert!(
        (o.com.unwrap() - Vec3::new(0.025, 0.0, 0.01)).norm() < 1e-12,
        "{:?}",
        o.com
    );
    let (lo, hi) = o.aabb();
    // Box (collision, not the 5 m visual sphere) from -0.01; arm block at x 0.1..0.16, z 0.01..0.04;
    // tip block (visual, no collision) at x 0.1..0.16, y 0.2..0.25.
    assert!(
        (lo - Vec3::new(-0.01, -0.01, -0.01)).norm() < 1e-9,
        "{lo:?}"
    );
    assert!((hi - Vec3::new(0.16, 0.25, 0.04)).norm() < 1e-9, "{hi:?}");
    assert_eq!(o.report.components, 3);
    assert!(
        o.report
            .warnings
            .iter()
            .any(|w| w.contains("\"tip\" has no collision geometry")),
        "{:?}",
        o.report.warnings
    );
}

#[test]
fn rotated_origin_and_cylinder() {
    // A cylinder along z, turned 90° about x: it then runs along y.
    let l = link(
        "c",
        None,
        r#"<collision><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.01" length="0.1"/></geometry></collision>"#,
    );
    let o = load(&bundle_of(&[("c.urdf", robot(&l).into_bytes())])).unwrap();
    let (lo, hi) = o.aabb();
    assert!(
        (hi.y - 0.05).abs() < 1e-9 && (lo.y + 0.05).abs() < 1e-9,
        "{lo:?} {hi:?}"
    );
    assert!(hi.z <= 0.01 + 1e-9 && hi.x <= 0.01 + 1e-9);
    assert!(o.report.watertight);
    assert_eq!((o.mass, o.report.flipped), (None, 0));
}

fn box_link(name: &str) -> String {
    link(
        name,
        Some((0.2, [0.0; 3])),
        r#"<collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>"#,
    )
}

#[test]
fn malformed_xml() {
    let e = err(&bundle_of(&[(
        "a.urdf",
        b"<robot name='x'><link name='a'></robot>".to_vec(),
    )]));
    assert_eq!((e.kind, e.path.as_deref()), (K::Xml, Some("a.urdf")));
}

#[test]
fn no_links() {
    assert_eq!(
        err(&bundle_of(&[("a.urdf", robot("").into_bytes())])).kind,
        K::NoLinks
    );
}

#[test]
fn no_geometry() {
    let l = link("a", Some((1.0, [0.0; 3])), "");
    assert_eq!(
        err(&bundle_of(&[("a.urdf", robot(&l).into_bytes())])).kind,
        K::NoGeometry
    );
}

#[test]
fn missing_mesh_file() {
    let l = link(
        "a",
        None,
        r#"<collision><geometry><mesh filename="meshes/gone.stl"/></geometry></collision>"#,
    );
    let e = err(&bundle_of(&[("robot/a.urdf", robot(&l).into_bytes())]));
    assert_eq!(e.kind, K::MissingFile);
    assert!(e.detail.contains("robot/meshes/gone.stl"), "{e}");
    assert!(
        e.location
            .as_deref()
            .unwrap()
            .contains("link \"a\" collision 1"),
        "{e}"
    );
}

#[test]
fn mesh_path_escaping_the_bundle() {
    for path in [
        "../../etc/passwd.stl",
        "/etc/passwd.stl",
        "file://../x.stl",
        "package://p/../../x.stl",
    ] {
        let l = link(
            "a",
            None,
            &format!(r#"<collision><geometry><mesh filename="{path}"/></geometry></collision>"#),
        );
        let e = err(&bundle_of(&[("a.urdf", robot(&l).into_bytes())]));
        assert_eq!(e.kind, K::PathEscape, "{path}: {e}");
    }
    // A file:// URI is looked up inside the bundle by its tail, never on the server's disk.
    let l = link(
        "a",
        None,
        r#"<collision><geometry><mesh filename="file:///etc/x.stl"/></geometry></collision>"#,
    );
    let e = err(&bundle_of(&[("a.urdf", robot(&l).into_bytes())]));
    assert_eq!(e.kind, K::MissingFile, "{e}");
    // A bundle entry whose own name escapes.
    let e = err(&bundle_of(&[
        ("a.urdf", robot(&box_link("a")).into_bytes()),
        ("../x.stl", vec![1]),
    ]));
    assert_eq!(e.kind, K::PathEscape);
}

#[cfg(unix)]
#[test]
fn symlink_in_a_bundle_directory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.urdf"), robot(&box_link("a"))).unwrap();
    std::os::unix::fs::symlink("/etc/hostname", dir.path().join("mesh.stl")).unwrap();
    let e = bundle::read_dir(dir.path(), &Limits::default()).unwrap_err();
    assert_eq!(
        (e.kind, e.path.as_deref()),
        (K::PathEscape, Some("mesh.stl"))
    );
    std::fs::remove_file(dir.path().join("mesh.stl")).unwrap();
    let files = bundle::read_dir(dir.path(), &Limits::default()).unwrap();
    assert!(load(&files).is_ok());
}

fn with_mass(mass: &str, inertia: &str) -> BTreeMap<String, Vec<u8>> {
    let l = format!(
        r#"<link name="a"><inertial><mass value="{mass}"/>{inertia}</inertial><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>"#
    );
    bundle_of(&[("a.urdf", robot(&l).into_bytes())])
}

#[test]
fn negative_mass() {
    let e = err(&with_mass("-1", INERTIA));
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::BadMass, Some("link \"a\" <inertial>"))
    );
}

#[test]
fn zero_mass() {
    // pybullet's static body: no usable mass, stored without one (with or without inertia).
    let zero = r#"<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#;
    for inertia in [zero, INERTIA] {
        let o = load(&with_mass("0", inertia)).unwrap();
        assert_eq!(o.mass, None);
        assert!(
            o.report.warnings.iter().any(|w| w.contains("load.mass")),
            "{:?}",
            o.report.warnings
        );
    }
}

#[test]
fn non_finite_mass() {
    assert_eq!(err(&with_mass("NaN", INERTIA)).kind, K::BadMass);
    assert_eq!(err(&with_mass("inf", INERTIA)).kind, K::BadMass);
}

#[test]
fn inertia_not_positive_definite() {
    // graspd never uses the tensor: a bad one is a warning, mass and COM are kept.
    // Off-diagonal too large: eigenvalues 0.001 ± 0.002.
    let bad = r#"<inertia ixx="0.001" ixy="0.002" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>"#;
    let negative = r#"<inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>"#;
    for inertia in [bad, negative] {
        let o = load(&with_mass("1", inertia)).unwrap();
        assert_eq!(o.mass, Some(1.0));
        assert!(
            o.report
                .warnings
                .iter()
                .any(|w| w.contains("link \"a\" <inertial>") && w.contains("not positive definite")),
            "{:?}",
            o.report.warnings
        );
    }
}

#[test]
fn moving_joint_is_refused() {
    let j = r#"<joint name="hinge" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;
    let e = err(&bundle_of(&[(
        "a.urdf",
        robot(&(box_link("a") + &box_link("b") + j)).into_bytes(),
    )]));
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::MovingJoint, Some("joint \"hinge\""))
    );
    assert!(e.detail.contains("revolute"), "{e}");
}

#[test]
fn unjoined_links_are_refused() {
    let e = err(&bundle_of(&[(
        "a.urdf",
        robot(&(box_link("a") + &box_link("b"))).into_bytes(),
    )]));
    assert_eq!(e.kind, K::Disconnected);
    assert!(e.detail.contains("a, b"), "{e}");
}

#[test]
fn which_urdf_to_load() {
    let one = robot(&box_link("a")).into_bytes();
    let two = bundle_of(&[("a.urdf", one.clone()), ("b.urdf", one.clone())]);
    assert_eq!(err(&two).kind, K::MissingFile);
    assert!(load_urdf_bundle(&two, Some("b.urdf"), Units::M, &Limits::default(), "b").is_ok());
    assert_eq!(err(&bundle_of(&[("x.stl", one)])).kind, K::MissingFile);
}
