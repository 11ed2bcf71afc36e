//! Real-world models (fetched from public repositories, see
//! tests/fixtures/models/LICENSES.md): COLLADA and glTF standalone and inside
//! URDF bundles, pybullet's lenient URDFs, and the contact surface of a
//! VHACD-decomposed URDF checked against the visual mesh with parry's own
//! point projection.

use crate::util;

use graspd::object::{
    Limits, LoadErrorKind as K, MeshFormat, PreparedObject, Surface, Units, UrdfOptions, load_mesh,
    load_mesh_bundle, load_urdf_bundle_with,
};
use graspd::service::Config;
use parry3d_f64::math::Vector as DVec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;
use rand::SeedableRng;
use std::collections::BTreeMap;
use std::path::Path;
use util::TestServer;
use util::contract::Contract;

const MODELS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/models");

fn read(rel: &str) -> Vec<u8> {
    std::fs::read(Path::new(MODELS).join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Bundle path -> fixture path.
fn bundle(files: &[(&str, &str)]) -> BTreeMap<String, Vec<u8>> {
    files
        .iter()
        .map(|(name, rel)| (name.to_string(), read(rel)))
        .collect()
}

fn urdf(files: &BTreeMap<String, Vec<u8>>, surface: Surface) -> PreparedObject {
    try_urdf(files, surface).unwrap_or_else(|e| panic!("{e}"))
}

fn try_urdf(
    files: &BTreeMap<String, Vec<u8>>,
    surface: Surface,
) -> Result<PreparedObject, graspd::object::LoadError> {
    let limits = Limits::default();
    load_urdf_bundle_with(
        files,
        None,
        &UrdfOptions {
            units: Units::M,
            limits: &limits,
            name: "t",
            surface,
        },
    )
}

fn has_warning(o: &PreparedObject, needle: &str) -> bool {
    o.report.warnings.iter().any(|w| w.contains(needle))
}

/// An OBJ's triangles, read with tobj (the test's own reader), scaled as a URDF
/// `scale` would (the fixtures' origins are the identity).
fn obj_trimesh(rel: &str, scale: f64) -> TriMesh {
    let (models, _) = tobj::load_obj_buf(
        &mut std::io::Cursor::new(read(rel)),
        &tobj::LoadOptions {
            triangulate: true,
            ..Default::default()
        },
        |_| Err(tobj::LoadError::OpenFileFailed),
    )
    .unwrap();
    let mut v = Vec::new();
    let mut t = Vec::new();
    for m in &models {
        let base = (v.len()) as u32;
        v.extend(
            m.mesh
                .positions
                .chunks_exact(3)
                .map(|p| DVec3::new(p[0], p[1], p[2]) * scale),
        );
        t.extend(
            m.mesh
                .indices
                .chunks_exact(3)
                .map(|i| [i[0] + base, i[1] + base, i[2] + base]),
        );
    }
    TriMesh::new(v, t).unwrap()
}

// --- glTF -------------------------------------------------------------------

#[test]
fn glb_standalone_is_the_unit_box() {
    let o = load_mesh(
        &read("gltf_box/Box.glb"),
        MeshFormat::Glb,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap();
    assert_eq!(o.triangle_count(), 12);
    assert!(o.report.watertight);
    let vol = o.report.volume.unwrap();
    assert!((vol - 1.0).abs() < 1e-6, "{vol}");
    assert_eq!(o.report.scene_meshes, vec!["Mesh".to_string()]);
    assert_eq!(o.report.surface, "mesh");
}

#[test]
fn gltf_node_transforms_are_applied() {
    // The real Box with its root node's matrix replaced by scale 0.1 and a translation
    // (column-major): the box must come out 0.1 m wide, centred at (2, 0, 1).
    let text = String::from_utf8(read("gltf_box/Box-Embedded.gltf")).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["nodes"][0]["matrix"] = serde_json::json!([
        0.1, 0.0, 0.0, 0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.1, 0.0, 0.0, 2.0, 0.0, 1.0, 1.0
    ]);
    let o = load_mesh(
        doc.to_string().as_bytes(),
        MeshFormat::Gltf,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap();
    let (lo, hi) = o.aabb();
    for k in 0..3 {
        let want = [2.0, 0.0, 1.0][k];
        assert!((lo[k] - (want - 0.05)).abs() < 1e-6, "{lo:?}");
        assert!((hi[k] - (want + 0.05)).abs() < 1e-6, "{hi:?}");
    }
    assert!(
        o.report.watertight,
        "a mirror in the transform must not turn the box inside out"
    );
    assert!(o.report.volume.unwrap() > 0.0);
}

#[test]
fn gltf_with_its_bin_loads_as_a_bundle_and_matches_the_glb() {
    let files = bundle(&[
        ("box/Box.gltf", "gltf_box/Box.gltf"),
        ("box/Box0.bin", "gltf_box/Box0.bin"),
    ]);
    let o = load_mesh_bundle(&files, None, Units::M, &Limits::default(), "box").unwrap();
    let glb = load_mesh(
        &read("gltf_box/Box.glb"),
        MeshFormat::Glb,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap();
    assert_eq!(o.mesh(), glb.mesh());
    // Alone, the .gltf cannot reach its buffer: the error says which and what to do.
    let e = load_mesh(
        &read("gltf_box/Box.gltf"),
        MeshFormat::Gltf,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap_err();
    assert_eq!(e.kind, K::MissingFile);
    assert_eq!(e.location.as_deref(), Some("buffers[0]"));
    assert!(
        e.detail.contains("Box0.bin") && e.detail.contains(".glb"),
        "{e}"
    );
}

#[test]
fn gltf_and_glb_inside_a_urdf_bundle() {
    let urdf_text = r#"<robot name="boxes">
      <link name="a"><collision><origin xyz="0 0 0"/><geometry>
        <mesh filename="model://box_pkg/meshes/Box.gltf" scale="0.05 0.05 0.05"/></geometry></collision></link>
      <link name="b"><collision><origin xyz="0.2 0 0"/><geometry>
        <mesh filename="file:///home/someone/ws/src/box_pkg/meshes/Box.glb" scale="0.05 0.05 0.05"/></geometry></collision></link>
      <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 0 0"/></joint>
    </robot>"#;
    let mut files = bundle(&[
        ("box_pkg/meshes/Box.gltf", "gltf_box/Box.gltf"),
        ("box_pkg/meshes/Box0.bin", "gltf_box/Box0.bin"),
        ("box_pkg/meshes/Box.glb", "gltf_box/Box.glb"),
    ]);
    files.insert("box_pkg/boxes.urdf".into(), urdf_text.as_bytes().to_vec());
    let o = urdf(&files, Surface::Auto);
    assert_eq!(o.triangle_count(), 24);
    let (lo, hi) = o.aabb();
    assert!(
        (lo.x + 0.025).abs() < 1e-9 && (hi.x - 0.225).abs() < 1e-9,
        "{lo:?} {hi:?}"
    );
    assert_eq!(o.report.merged_links, vec!["a", "b"]);
    assert_eq!(
        o.report.scene_meshes,
        vec![
            "box_pkg/meshes/Box.gltf: Mesh",
            "box_pkg/meshes/Box.glb: Mesh"
        ]
    );
    assert!(has_warning(&o, "2 links were merged"));
    // A missing buffer names the glTF file and the buffer.
    files.remove("box_pkg/meshes/Box0.bin");
    let e = try_urdf(&files, Surface::Auto).unwrap_err();
    assert_eq!(e.kind, K::MissingFile);
    assert_eq!(e.path.as_deref(), Some("box_pkg/meshes/Box.gltf"));
    assert!(e.location.unwrap().contains("buffers[0]"));
}

#[test]
fn truncated_glb_names_the_problem() {
    let glb = read("gltf_box/Box.glb");
    let e = load_mesh(
        &glb[..glb.len() - 100],
        MeshFormat::Glb,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap_err();
    assert!(matches!(e.kind, K::Truncated | K::Syntax), "{e}");
    assert!(e.to_string().contains("how to fix"), "{e}");
    // Broken JSON: line and column.
    let text = String::from_utf8(read("gltf_box/Box-Embedded.gltf")).unwrap();
    let broken = text.replacen("\"nodes\"", "\"nodes\" 3", 1);
    let e = load_mesh(
        broken.as_bytes(),
        MeshFormat::Gltf,
        Units::M,
        &Limits::default(),
        "box",
    )
    .unwrap_err();
    assert_eq!(e.kind, K::Syntax);
    assert!(e.location.as_deref().unwrap().starts_with("line "), "{e}");
}

#[test]
fn damaged_glb_and_dae_are_errors_never_panics() {
    let limits = Limits::default();
    let glb = read("gltf_box/Box.glb");
    for i in (0..glb.len()).step_by(5) {
        for b in [0x00u8, 0xff, b'9'] {
            let mut bad = glb.clone();
            bad[i] = b;
            let _ = load_mesh(&bad, MeshFormat::Glb, Units::M, &limits, "x");
        }
        let _ = load_mesh(&glb[..i], MeshFormat::Glb, Units::M, &limits, "x");
    }
    // Accessors that lie: no elements, or more than the buffer holds, or indices past
    // the positions.
    let text = String::from_utf8(read("gltf_box/Box-Embedded.gltf")).unwrap();
    // (The first `"count": 24` is the NORMAL accessor, which graspd does not read: the
    // POSITION one is the last.)
    let last = |from: &str, to: &str| {
        let i = text.rfind(from).unwrap();
        format!("{}{to}{}", &text[..i], &text[i + from.len()..])
    };
    for (from, to) in [
        ("\"count\": 36", "\"count\": 0"),
        ("\"count\": 24", "\"count\": 2400"),
        ("\"byteLength\": 72", "\"byteLength\": 7"),
        ("\"byteOffset\": 288", "\"byteOffset\": 999"),
    ] {
        let bad = last(from, to);
        assert_ne!(bad, text, "{from}");
        let r = load_mesh(bad.as_bytes(), MeshFormat::Gltf, Units::M, &limits, "x");
        assert!(r.is_err(), "{to}: loaded");
    }
    let dae = read("robotiq_2f_85/meshes/left_knuckle.dae");
    for k in 1..40 {
        let cut = &dae[..dae.len() * k / 40];
        assert!(load_mesh(cut, MeshFormat::Dae, Units::M, &limits, "x").is_err());
    }
    let text = String::from_utf8(dae).unwrap();
    let bad = text.replacen("<p>", "<p>99999999 ", 1);
    assert!(load_mesh(bad.as_bytes(), MeshFormat::Dae, Units::M, &limits, "x").is_err());
}

// --- COLLADA ----------------------------------------------------------------

/// The triangle count a COLLADA file declares (`<triangles count>`), read with roxmltree.
fn declared_triangles(dae: &[u8]) -> usize {
    let text = std::str::from_utf8(dae).unwrap();
    let doc = roxmltree::Document::parse(text).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("triangles"))
        .map(|n| n.attribute("count").unwrap().parse::<usize>().unwrap())
        .sum()
}

#[test]
fn robotiq_dae_standalone() {
    for name in ["left_knuckle", "left_inner_knuckle", "left_finger_tip"] {
        let bytes = read(&format!("robotiq_2f_85/meshes/{name}.dae"));
        let (raw, _) = MeshFormat::Dae.parse(&bytes, &Limits::default()).unwrap();
        assert_eq!(raw.triangles.len(), declared_triangles(&bytes), "{name}");
        let o = load_mesh(&bytes, MeshFormat::Dae, Units::M, &Limits::default(), name).unwrap();
        // <unit meter="1">: a finger part a few centimetres long.
        let (lo, hi) = o.aabb();
        let extent = (hi - lo).max();
        assert!((0.01..0.1).contains(&extent), "{name}: {extent} m");
        assert!(!o.report.scene_meshes.is_empty(), "{name}");
    }
}

#[test]
fn dae_unit_is_applied() {
    // The same file declared in millimetres must come out 1000x smaller.
    let bytes = read("robotiq_2f_85/meshes/left_knuckle.dae");
    let text = String::from_utf8(bytes.clone()).unwrap();
    let mm = text.replacen(r#"meter="1""#, r#"meter="0.001""#, 1);
    let m = load_mesh(&bytes, MeshFormat::Dae, Units::M, &Limits::default(), "k").unwrap();
    let small = load_mesh(
        mm.as_bytes(),
        MeshFormat::Dae,
        Units::M,
        &Limits::default(),
        "k",
    );
    // 1000x smaller is below the 1 µm..1 km window or flagged as implausible.
    match small {
        Ok(o) => {
            let r = (o.aabb().1 - o.aabb().0).max() / (m.aabb().1 - m.aabb().0).max();
            assert!((r - 1e-3).abs() < 1e-6, "{r}");
        }
        Err(e) => assert_eq!(e.kind, K::TooSmall),
    }
}

#[test]
fn robotiq_knuckles_urdf_with_dae_meshes() {
    let files = bundle(&[
        (
            "robotiq_description/urdf/knuckles.urdf",
            "robotiq_2f_85/knuckles.urdf",
        ),
        (
            "robotiq_description/meshes/visual/2f_85/left_knuckle.dae",
            "robotiq_2f_85/meshes/left_knuckle.dae",
        ),
        (
            "robotiq_description/meshes/visual/2f_85/left_inner_knuckle.dae",
            "robotiq_2f_85/meshes/left_inner_knuckle.dae",
        ),
    ]);
    let o = urdf(&files, Surface::Auto);
    let names: Vec<&str> = o.report.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "robotiq_85_base_link",
            "robotiq_85_left_knuckle_link",
            "robotiq_85_left_inner_knuckle_link"
        ]
    );
    assert_eq!(o.report.merged_links.len(), 3);
    assert_eq!(o.report.links[0].geometry, "none");
    assert_eq!(o.report.links[1].geometry, "visual");
    assert_eq!(
        o.report.links[1].files,
        ["robotiq_description/meshes/visual/2f_85/left_knuckle.dae"]
    );
    // Both parts sit where the joint and visual origins put them (x 0.03..0.07 m).
    let (lo, hi) = o.aabb();
    assert!(lo.x > 0.0 && hi.x < 0.1 && hi.z > 0.06, "{lo:?} {hi:?}");
    // The triangles are those of the two files.
    let want: usize = ["left_knuckle", "left_inner_knuckle"]
        .iter()
        .map(|n| declared_triangles(&read(&format!("robotiq_2f_85/meshes/{n}.dae"))))
        .sum();
    assert!(o.triangle_count() <= want && o.triangle_count() > want * 9 / 10);
}

#[test]
fn broken_dae_names_file_and_line() {
    let bytes = read("robotiq_2f_85/meshes/left_knuckle.dae");
    let cut = &bytes[..bytes.len() / 2];
    let mut files = bundle(&[("r.urdf", "robotiq_2f_85/knuckles.urdf")]);
    let mut dae = |k: &str, v: &[u8]| {
        files.insert(
            format!("robotiq_description/meshes/visual/2f_85/{k}.dae"),
            v.to_vec(),
        )
    };
    dae("left_knuckle", cut);
    dae(
        "left_inner_knuckle",
        &read("robotiq_2f_85/meshes/left_inner_knuckle.dae"),
    );
    let e = try_urdf(&files, Surface::Visual).unwrap_err();
    assert_eq!(e.kind, K::Syntax, "{e}");
    assert_eq!(
        e.path.as_deref(),
        Some("robotiq_description/meshes/visual/2f_85/left_knuckle.dae")
    );
    let at = e.location.clone().unwrap();
    assert!(
        at.contains("robotiq_85_left_knuckle_link") && at.contains("line"),
        "{at}"
    );
    assert!(e.to_string().contains("how to fix"));
}

// --- lenient URDF -----------------------------------------------------------

#[test]
fn pybullet_cdf_collision_is_skipped_and_mass_zero_needs_load_mass() {
    let files = bundle(&[
        ("toys/concave_box.urdf", "pybullet/toys/concave_box.urdf"),
        ("toys/concave_box.obj", "pybullet/toys/concave_box.obj"),
    ]);
    let o = urdf(&files, Surface::Auto);
    assert!(
        has_warning(&o, "<cdf> geometry is not supported"),
        "{:?}",
        o.report.warnings
    );
    assert!(has_warning(&o, "<contact>"));
    assert_eq!(o.report.links[0].geometry, "visual");
    // mass value="0" with a non-zero inertia: stored without a mass.
    assert_eq!(o.mass, None);
    assert!(has_warning(&o, "load.mass"));
    // A search under gravity then asks for load.mass.
    let obj = std::sync::Arc::new(o);
    let resolve = move |_: &str| Some(obj.clone());
    let req = serde_json::json!({
        "object": "x",
        "hand": {"fingers": 3, "mu": 0.8},
        "search": {"candidates": 50, "seed": 1, "top_k": 1}
    });
    let e = graspd::service::search::run(
        req.to_string().as_bytes(),
        &resolve,
        &graspd::wire::search::SearchLimits::default(),
    )
    .unwrap_err()
    .into_request();
    assert_eq!(e.pointer, "/load/mass");
    assert!(e.message.contains("give load.mass"), "{}", e.message);
}

#[test]
fn pybullet_izz_zero_is_only_a_warning() {
    let files = bundle(&[
        ("000.urdf", "pybullet/random_000/000.urdf"),
        ("000.obj", "pybullet/random_000/000.obj"),
    ]);
    let o = urdf(&files, Surface::Auto);
    assert_eq!(o.mass, Some(0.1));
    assert!(
        has_warning(&o, "not positive definite"),
        "{:?}",
        o.report.warnings
    );
    // Visual and collision are the same file: the collision geometry stays.
    assert_eq!(o.report.links[0].geometry, "collision");
    assert!(o.report.links[0].reason.contains("the same"));
}

#[test]
fn a_urdf_with_nothing_usable_is_refused() {
    let text = String::from_utf8(read("pybullet/toys/concave_box.urdf")).unwrap();
    let no_visual = text.replace("concave_box.obj", "missing.obj");
    let mut files = BTreeMap::new();
    files.insert("c.urdf".to_string(), no_visual.into_bytes());
    let e = try_urdf(&files, Surface::Auto).unwrap_err();
    assert_eq!(e.kind, K::MissingFile);
    assert!(e.location.unwrap().contains("link \"base_link\" visual 1"));
}

// --- the true surface -------------------------------------------------------

fn duck(surface: Surface) -> PreparedObject {
    urdf(
        &bundle(&[
            ("duck_vhacd.urdf", "pybullet/duck_vhacd.urdf"),
            ("duck.obj", "pybullet/duck.obj"),
            ("duck_vhacd.obj", "pybullet/duck_vhacd.obj"),
        ]),
        surface,
    )
}

#[test]
fn auto_takes_the_visual_mesh_of_a_vhacd_urdf_and_contacts_lie_on_it() {
    let o = duck(Surface::Auto);
    let link = &o.report.links[0];
    assert_eq!(link.geometry, "visual", "{link:?}");
    assert!(link.reason.contains("decomposition"), "{}", link.reason);
    // The report names the surface taken and why, not only the one asked for.
    assert_eq!(o.report.surface, "visual");
    assert_eq!(o.report.surface_requested, "auto");
    assert!(
        o.report.surface_reason.contains("decomposition"),
        "{}",
        o.report.surface_reason
    );
    // Independent distance: parry's projection on the duck's visual mesh, read with tobj
    // and scaled by the URDF's 0.05.
    let visual = obj_trimesh("pybullet/duck.obj", 0.05);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let pts = o.sample_surface(2000, &mut rng);
    let worst = pts
        .iter()
        .map(|p| {
            let q = DVec3::new(p.position.x, p.position.y, p.position.z);
            visual.distance_to_local_point(q, false)
        })
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-3,
        "a sampled contact is {worst} m from the visual surface"
    );
}

#[test]
fn collision_surface_of_a_vhacd_urdf_drops_buried_faces() {
    let o = duck(Surface::Collision);
    assert_eq!(o.report.links[0].geometry, "collision");
    assert!(
        o.report.closed_components >= 2,
        "{:?}",
        o.report.closed_components
    );
    assert!(o.report.interior_faces_dropped > 0);
    assert!(has_warning(
        &o,
        "faces lying inside another piece were dropped"
    ));
    // Independent check: VHACD pieces are convex, so "strictly inside a piece" is "behind
    // every face plane of it". No sampled contact may be.
    let text = String::from_utf8(read("pybullet/duck_vhacd.obj")).unwrap();
    let pieces = convex_pieces(&text, 0.05);
    assert!(pieces.len() >= 2);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for p in o.sample_surface(3000, &mut rng) {
        let x = [p.position.x, p.position.y, p.position.z];
        for (i, planes) in pieces.iter().enumerate() {
            let depth = planes
                .iter()
                .map(|(n, d)| d - (n[0] * x[0] + n[1] * x[1] + n[2] * x[2]))
                .fold(f64::INFINITY, f64::min);
            assert!(depth < 1e-4, "contact {x:?} is {depth} m inside piece {i}");
        }
    }
}

/// Per `o` group of an OBJ: the outward face planes (unit normal, offset) of its convex hull.
fn convex_pieces(text: &str, scale: f64) -> Vec<Vec<([f64; 3], f64)>> {
    let mut verts: Vec<[f64; 3]> = Vec::new();
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for line in text.lines() {
        let mut t = line.split_whitespace();
        match t.next() {
            Some("o") => groups.push(Vec::new()),
            Some("v") => {
                let c: Vec<f64> = t
                    .take(3)
                    .map(|x| x.parse::<f64>().unwrap() * scale)
                    .collect();
                verts.push([c[0], c[1], c[2]]);
                if let Some(g) = groups.last_mut() {
                    g.push(verts.len() - 1);
                }
            }
            _ => {}
        }
    }
    groups
        .iter()
        .filter(|g| g.len() >= 4)
        .map(|g| {
            let pts: Vec<DVec3> = g
                .iter()
                .map(|&i| DVec3::new(verts[i][0], verts[i][1], verts[i][2]))
                .collect();
            let centre = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
            let (hv, hi) = parry3d_f64::transformation::convex_hull(&pts);
            hi.iter()
                .filter_map(|t| {
                    let [a, b, c] = t.map(|i| hv[i as usize]);
                    let n = (b - a).cross(c - a).try_normalize()?;
                    // Face the plane away from the piece's centre.
                    let n = if n.dot(a - centre) < 0.0 { -n } else { n };
                    Some(([n.x, n.y, n.z], n.dot(a)))
                })
                .collect()
        })
        .collect()
}

#[test]
fn a_convex_hull_collision_gives_way_to_the_visual_mesh() {
    // The duck's collision replaced by one convex hull of its visual mesh (derived here
    // with parry's hull), as many exporters write it.
    let visual = obj_trimesh("pybullet/duck.obj", 1.0);
    let (hv, hi) = parry3d_f64::transformation::convex_hull(visual.vertices());
    let mut hull = String::new();
    for p in &hv {
        hull += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    for t in &hi {
        hull += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    let text = String::from_utf8(read("pybullet/duck_vhacd.urdf")).unwrap();
    let mut files = bundle(&[("duck.obj", "pybullet/duck.obj")]);
    files.insert(
        "duck.urdf".into(),
        text.replace("duck_vhacd.obj", "hull.obj").into_bytes(),
    );
    files.insert("hull.obj".into(), hull.into_bytes());
    let o = urdf(&files, Surface::Auto);
    assert_eq!(o.report.links[0].geometry, "visual");
    assert!(
        o.report.links[0].reason.contains("convex hull"),
        "{}",
        o.report.links[0].reason
    );
    let c = urdf(&files, Surface::Collision);
    assert_eq!(c.report.links[0].geometry, "collision");
    assert_eq!(c.report.closed_components, 1);
}

#[test]
fn tray_of_overlapping_boxes_with_mass_zero() {
    let files = bundle(&[
        ("tray/traybox.urdf", "pybullet/tray/traybox.urdf"),
        ("tray/tray_textured.obj", "pybullet/tray/tray_textured.obj"),
    ]);
    let auto = urdf(&files, Surface::Auto);
    assert_eq!(auto.mass, None);
    assert_eq!(auto.report.links[0].geometry, "visual");
    let col = urdf(&files, Surface::Collision);
    assert_eq!(col.report.closed_components, 5);
    assert!(col.report.interior_faces_dropped > 0);
    // The union has less area than the five boxes' sum.
    let boxes: f64 = [
        [0.6, 0.6, 0.02],
        [0.02, 0.6, 0.15],
        [0.02, 0.6, 0.15],
        [0.6, 0.02, 0.15],
        [0.6, 0.02, 0.15],
    ]
    .iter()
    .map(|s| 2.0 * (s[0] * s[1] + s[1] * s[2] + s[0] * s[2]))
    .sum();
    assert!(
        col.surface_area() < boxes - 1e-4,
        "{} vs {boxes}",
        col.surface_area()
    );
    // The visual surface asked for explicitly.
    let vis = urdf(&files, Surface::Visual);
    assert_eq!(vis.mesh(), auto.mesh());
}

#[test]
fn open_and_non_manifold_real_meshes_load_with_warnings() {
    // The Robotiq 2F-85 finger tip as published: 16 open and 3 non-manifold edges.
    let o = load_mesh(
        &read("robotiq_2f_85/meshes/left_finger_tip.dae"),
        MeshFormat::Dae,
        Units::M,
        &Limits::default(),
        "tip",
    )
    .unwrap();
    let r = &o.report;
    assert!(!r.watertight);
    assert!(r.boundary_edges > 0 && r.non_manifold_edges > 0, "{r:?}");
    assert!(has_warning(&o, "not watertight"), "{:?}", r.warnings);
    assert!(r.volume.is_none());
    // The tray's visual mesh is five overlapping closed boxes: their union, with a volume.
    let t = load_mesh(
        &read("pybullet/tray/tray_textured.obj"),
        MeshFormat::Obj,
        Units::M,
        &Limits::default(),
        "tray",
    )
    .unwrap();
    assert_eq!(t.report.closed_components, 5);
    assert!(t.report.interior_faces_dropped > 0);
    assert!(t.report.volume.unwrap() > 0.0);
    assert!(has_warning(&t, "hairline open edges"));
}

// --- over HTTP, against openapi.yaml ----------------------------------------------

fn multipart(parts: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let mut out = Vec::new();
    for (name, bytes) in parts {
        out.extend_from_slice(
            format!("--B0UNDARY\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"f\"\r\n\r\n")
                .as_bytes(),
        );
        out.extend_from_slice(bytes);
        out.extend_from_slice(b"\r\n");
    }
    out.extend_from_slice(b"--B0UNDARY--\r\n");
    out
}

const MULTIPART: &[(&str, &str)] = &[("content-type", "multipart/form-data; boundary=B0UNDARY")];
const OCTET: &[(&str, &str)] = &[("content-type", "application/octet-stream")];

#[test]
fn uploads_of_the_new_formats_match_the_contract() {
    let s = TestServer::start(Config::default());
    let c = Contract::load();
    let post =
        |path: &str, headers: &'static [(&'static str, &'static str)], body: &[u8], status: u16| {
            let r = s.call("POST", path, headers, body);
            assert_eq!(r.status, status, "{path}: {}", r.text());
            c.check("POST", "/v1/objects", &r);
            r
        };
    let r = post(
        "/v1/objects?format=glb",
        OCTET,
        &read("gltf_box/Box.glb"),
        201,
    );
    assert_eq!(r.json()["format"], "glb");
    let glb_id = r.json()["id"].clone();
    assert_eq!(r.json()["report"]["scene_meshes"][0], "Mesh");
    let r = post(
        "/v1/objects?format=dae&name=knuckle",
        OCTET,
        &read("robotiq_2f_85/meshes/left_knuckle.dae"),
        201,
    );
    assert_eq!(r.json()["format"], "dae");
    // A .gltf and its .bin as a bundle.
    let body = multipart(&[
        ("Box.gltf", read("gltf_box/Box.gltf")),
        ("Box0.bin", read("gltf_box/Box0.bin")),
    ]);
    // The same box as the .glb above: the same geometry is the same object, whatever
    // its file and name (200, the stored record's id).
    let r = post("/v1/objects?format=gltf", MULTIPART, &body, 200);
    assert_eq!(r.json()["id"], glb_id);
    assert_eq!(r.json()["report"]["triangle_count"], 12);
    let id = r.json()["id"].as_str().unwrap().to_owned();
    let shown = s.get(&format!("/v1/objects/{id}"));
    c.check("GET", "/v1/objects/{id}", &shown);
    // The decomposed duck: auto takes the visual mesh, collision drops buried faces.
    let duck = || {
        multipart(&[
            ("duck_vhacd.urdf", read("pybullet/duck_vhacd.urdf")),
            ("duck.obj", read("pybullet/duck.obj")),
            ("duck_vhacd.obj", read("pybullet/duck_vhacd.obj")),
        ])
    };
    let r = post("/v1/objects?format=urdf", MULTIPART, &duck(), 201);
    assert_eq!(r.json()["report"]["links"][0]["geometry"], "visual");
    assert_eq!(r.json()["report"]["surface"], "visual");
    assert_eq!(r.json()["report"]["surface_requested"], "auto");
    let r = post(
        "/v1/objects?format=urdf&surface=collision",
        MULTIPART,
        &duck(),
        201,
    );
    assert!(
        r.json()["report"]["interior_faces_dropped"]
            .as_u64()
            .unwrap()
            > 0
    );
    // surface is for URDFs; a broken .glb is a 422 naming the problem, never a 500.
    post(
        "/v1/objects?format=glb&surface=visual",
        OCTET,
        &read("gltf_box/Box.glb"),
        400,
    );
    let glb = read("gltf_box/Box.glb");
    let r = post("/v1/objects?format=glb", OCTET, &glb[..glb.len() / 2], 422);
    assert!(!r.text().contains(MODELS), "{}", r.text());
}

#[test]
fn stored_gltf_bundles_and_auto_urdfs_rebuild_to_the_same_id() {
    use graspd::object::store::{ObjectStore, Source, Upload};
    let dir = tempfile::tempdir().unwrap();
    let uploads = [
        Upload {
            name: "box".into(),
            source: Source::MeshBundle {
                files: bundle(&[
                    ("Box.gltf", "gltf_box/Box.gltf"),
                    ("Box0.bin", "gltf_box/Box0.bin"),
                ]),
                main: None,
            },
            units: Units::M,
            mass: None,
            com: None,
            surface: Surface::Auto,
            crease_angle_deg: None,
        },
        Upload {
            name: "duck".into(),
            source: Source::Urdf {
                files: bundle(&[
                    ("duck_vhacd.urdf", "pybullet/duck_vhacd.urdf"),
                    ("duck.obj", "pybullet/duck.obj"),
                    ("duck_vhacd.obj", "pybullet/duck_vhacd.obj"),
                ]),
                urdf_path: None,
            },
            units: Units::M,
            mass: None,
            com: None,
            surface: Surface::Collision,
            crease_angle_deg: None,
        },
    ];
    let mut ids = Vec::new();
    {
        let store = ObjectStore::open(dir.path(), Limits::default(), 1 << 20).unwrap();
        for u in &uploads {
            let put = store.put(u).unwrap();
            ids.push((put.object.id.clone(), put.object.triangle_count()));
        }
        assert_eq!(
            store.meta(&ids[0].0).unwrap().unwrap().format,
            graspd::object::ObjectFormat::Mesh(graspd::object::MeshFormat::Gltf)
        );
        assert_eq!(
            store.meta(&ids[1].0).unwrap().unwrap().surface,
            Surface::Collision
        );
    }
    // A fresh store re-derives each object from its record (and checks the content id).
    let store = ObjectStore::open(dir.path(), Limits::default(), 1 << 20).unwrap();
    for (id, triangles) in &ids {
        let o = store.get(id).unwrap_or_else(|e| panic!("{id}: {e}"));
        assert_eq!(o.triangle_count(), *triangles);
    }
    assert_eq!(store.get(&ids[1].0).unwrap().report.surface, "collision");
}

#[test]
fn search_contacts_on_a_vhacd_urdf_lie_on_the_visual_surface() {
    // The issue's measure: the contacts of the top grasps of a 3-finger search, against the
    // visual mesh (parry's projection on the duck read with tobj).
    let obj = std::sync::Arc::new(duck(Surface::Auto));
    let resolve = move |_: &str| Some(obj.clone());
    let req = serde_json::json!({
        "object": "duck",
        "hand": {"fingers": 3, "mu": 0.8},
        "search": {"candidates": 1500, "seed": 4, "top_k": 10}
    });
    let r = graspd::service::search::run(
        req.to_string().as_bytes(),
        &resolve,
        &graspd::wire::search::SearchLimits::default(),
    )
    .unwrap();
    assert!(!r.grasps.is_empty(), "{:?}", r.hint);
    let visual = obj_trimesh("pybullet/duck.obj", 0.05);
    for g in &r.grasps {
        for c in &g.contacts {
            let q = DVec3::new(c.position[0], c.position[1], c.position[2]);
            let d = visual.distance_to_local_point(q, false);
            assert!(
                d < 1e-3,
                "contact {:?} is {d} m off the visual surface",
                c.position
            );
        }
    }
}

/// The largest side of `o`'s bounding box (m).
fn largest_side(o: &PreparedObject) -> f64 {
    let (lo, hi) = o.aabb();
    (hi - lo).max()
}

fn dae(bytes: &[u8], units: Units) -> Result<PreparedObject, graspd::object::LoadError> {
    load_mesh(bytes, MeshFormat::Dae, units, &Limits::default(), "knuckle")
}

/// COLLADA units (issue 25): a file without `<unit>` takes the upload's `units`; a file
/// with one is in its own unit, and a `units` that names another is refused; the report
/// says the unit applied.
#[test]
fn collada_units_apply_where_the_file_names_none() {
    // ROS-Industrial's inner knuckle: millimetres, no <unit> element.
    let mm_file = read("robotiq_arg2f_85/robotiq_arg2f_85_inner_knuckle.dae");
    assert!(!String::from_utf8_lossy(&mm_file).contains("<unit"));
    let in_mm = dae(&mm_file, Units::Mm).unwrap();
    let side = largest_side(&in_mm);
    // The 2F-85's inner knuckle is a few centimetres long (it was 55 m before).
    assert!((0.02..0.1).contains(&side), "{side} m");
    assert_eq!(in_mm.report.units, Units::Mm);
    let in_m = dae(&mm_file, Units::M).unwrap();
    let ratio = largest_side(&in_m) / side;
    assert!((ratio / 1000.0 - 1.0).abs() < 1e-9, "{ratio}");
    // PickNik's knuckle declares <unit meter="1">: metres whatever the default says...
    let m_file = read("robotiq_2f_85/meshes/left_inner_knuckle.dae");
    let text = String::from_utf8(m_file.clone()).unwrap();
    assert!(text.contains(r#"meter="1""#));
    let own = dae(&m_file, Units::M).unwrap();
    assert_eq!(own.report.units, Units::M);
    // ... and units=mm contradicts it: refused, naming both.
    let e = dae(&m_file, Units::Mm).err().expect("a conflict");
    assert_eq!(e.kind, K::UnitsConflict, "{e}");
    assert!(e.to_string().contains("units=mm"), "{e}");
    // The same file declaring millimetres agrees with units=mm, and is 1000 times smaller.
    let declared_mm = text.replace(r#"meter="1""#, r#"meter="0.001""#);
    for units in [Units::M, Units::Mm] {
        let o = dae(declared_mm.as_bytes(), units).unwrap();
        let r = largest_side(&own) / largest_side(&o);
        // mesh-loader reads and scales in f32.
        assert!((r / 1000.0 - 1.0).abs() < 1e-6, "{units}: {r}");
        assert_eq!(o.report.units, Units::Mm, "the unit applied");
    }
    // Without its <unit> element the file takes units=: metres by default, as before.
    let start = text.find("<unit ").unwrap();
    let end = start + text[start..].find("/>").unwrap() + 2;
    let no_unit = format!("{}{}", &text[..start], &text[end..]);
    let o = dae(no_unit.as_bytes(), Units::M).unwrap();
    assert!((largest_side(&o) - largest_side(&own)).abs() < 1e-12);
    let o = dae(no_unit.as_bytes(), Units::Cm).unwrap();
    let r = largest_side(&own) / largest_side(&o);
    assert!((r / 100.0 - 1.0).abs() < 1e-6, "{r}");
}
