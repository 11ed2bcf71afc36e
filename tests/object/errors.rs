//! Every bad-input class gets its own fixture and a clear error naming what and
//! where (never a panic, never a partial object). Open and non-manifold meshes
//! load with warnings.

use crate::util::object as object_common;
use graspd::object::{Limits, LoadError, LoadErrorKind as K, MeshFormat as F, Units, load_mesh};
use object_common::*;
use proptest::prelude::*;

fn err(bytes: &[u8], f: F, u: Units, limits: &Limits) -> LoadError {
    match load_mesh(bytes, f, u, limits, "bad") {
        Ok(o) => panic!("{f} loaded: {:?}", o.report),
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.contains("how to fix"), "{msg}");
            e
        }
    }
}
fn err_m(bytes: &[u8], f: F) -> LoadError {
    err(bytes, f, Units::M, &Limits::default())
}

#[test]
fn empty_file() {
    for f in [F::Stl, F::Obj, F::Ply] {
        assert_eq!(err_m(b"", f).kind, K::Empty, "{f}");
    }
}

#[test]
fn truncated_binary_stl() {
    let (v, f) = l_block();
    let mut bytes = stl_binary(&v, &f);
    bytes.truncate(84 + 50 * 7 + 13);
    let e = err_m(&bytes, F::Stl);
    assert_eq!(e.kind, K::Truncated);
    assert!(
        e.detail.contains("announces 20 triangles") && e.detail.contains("room for 7"),
        "{e}"
    );
    assert_eq!(e.location.as_deref(), Some("triangle 7"));
    // Shorter than the header itself.
    assert_eq!(err_m(&[1u8; 40], F::Stl).kind, K::Truncated);
}

#[test]
fn ascii_stl_with_garbage() {
    let (v, f) = l_block();
    let text = String::from_utf8(stl_ascii(&v, &f)).unwrap();
    // Corrupt the third facet's first vertex line.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[1 + 7 * 2 + 2] = "      vertex 1.0 banana 3.0".into();
    let e = err_m(lines.join("\n").as_bytes(), F::Stl);
    assert_eq!(e.kind, K::Syntax);
    assert_eq!(e.location.as_deref(), Some("facet 3"), "{e}");
}

#[test]
fn nan_or_infinite_coordinates() {
    let (mut v, f) = l_block();
    v[4][1] = f64::NAN;
    let e = err_m(&stl_binary(&v, &f), F::Stl);
    assert_eq!(e.kind, K::NonFinite);
    assert!(e.location.as_deref().unwrap().starts_with("facet "), "{e}");
    v[4][1] = f64::INFINITY;
    let e = err_m(&obj(&v, &f), F::Obj);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::NonFinite, Some("line 7")),
        "{e}"
    );
    let e = err_m(&ply_binary(&v, &f), F::Ply);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::NonFinite, Some("vertex 4")),
        "{e}"
    );
    // ply-rs reads no "inf" in ASCII: a syntax error on the right line.
    let e = err_m(&ply_ascii(&v, &f), F::Ply);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::Syntax, Some("line 15")),
        "{e}"
    );
}

#[test]
fn obj_face_index_out_of_range() {
    let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n";
    let e = err_m(text.as_bytes(), F::Obj);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::BadIndex, Some("line 5"))
    );
    assert!(
        e.detail.contains("index 9") && e.detail.contains("3 vertex"),
        "{e}"
    );
    // Relative index reaching before the first vertex.
    let e = err_m(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", F::Obj);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::BadIndex, Some("line 4"))
    );
    // Texture index out of range (tobj would overflow on it).
    let e = err_m(
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-5 2/1 3/1\n",
        F::Obj,
    );
    assert_eq!(e.kind, K::BadIndex);
}

#[test]
fn obj_face_index_zero() {
    let e = err_m(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", F::Obj);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::BadIndex, Some("line 4"))
    );
    assert!(e.detail.contains("start at 1"), "{e}");
}

#[test]
fn ply_face_index_out_of_range() {
    let (v, mut f) = l_block();
    f[3][1] = 99;
    let e = err_m(&ply_binary(&v, &f), F::Ply);
    assert_eq!(
        (e.kind, e.location.as_deref()),
        (K::BadIndex, Some("face 3"))
    );
}

#[test]
fn all_triangles_degenerate() {
    let line = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
    let point = [[1.0, 2.0, 3.0]; 3];
    let e = err_m(&stl_ascii_tris(&[line, point]), F::Stl);
    assert_eq!(e.kind, K::AllDegenerate);
    assert!(e.detail.contains("all 2 triangles"), "{e}");
}

#[test]
fn extent_below_a_micrometre() {
    // A 0.5 µm object: the L block in mm declared as µm-scale by shrinking it.
    let (v, f) = l_block();
    let tiny: Vec<[f64; 3]> = v.iter().map(|p| p.map(|x| x * 1e-5)).collect();
    let e = err(&obj(&tiny, &f), F::Obj, Units::Mm, &Limits::default());
    assert_eq!(e.kind, K::TooSmall);
    assert!(e.detail.contains("below the 1 µm minimum"), "{e}");
}

#[test]
fn extent_above_a_kilometre() {
    let (v, f) = l_block();
    let huge: Vec<[f64; 3]> = v.iter().map(|p| p.map(|x| x * 25.0)).collect();
    let e = err(&obj(&huge, &f), F::Obj, Units::M, &Limits::default());
    assert_eq!(e.kind, K::TooBig);
    assert!(e.detail.contains("mm would make it"), "{e}");
}

#[test]
fn more_triangles_than_the_limit() {
    let (v, f) = l_block();
    let limits = Limits {
        max_triangles: 19,
        ..Limits::default()
    };
    for (bytes, fmt) in [
        (stl_binary(&v, &f), F::Stl),
        (stl_ascii(&v, &f), F::Stl),
        (obj(&v, &f), F::Obj),
        (ply_ascii(&v, &f), F::Ply),
    ] {
        let e = err(&bytes, fmt, Units::Mm, &limits);
        assert_eq!(e.kind, K::TooManyTriangles, "{fmt}");
        assert!(e.detail.contains("limit of 19"), "{e}");
    }
}

#[test]
fn upload_larger_than_the_byte_limit() {
    let (v, f) = l_block();
    let limits = Limits {
        max_bytes: 100,
        ..Limits::default()
    };
    assert_eq!(
        err(&obj(&v, &f), F::Obj, Units::Mm, &limits).kind,
        K::TooLarge
    );
}

#[test]
fn unsupported_format() {
    let e = "3mf".parse::<F>().unwrap_err();
    assert_eq!(e.kind, K::UnsupportedFormat);
    assert!(
        e.to_string()
            .contains("supported: stl, obj, ply, dae, gltf, glb"),
        "{e}"
    );
    let e = F::from_path("meshes/part.step").unwrap_err();
    assert_eq!(
        (e.kind, e.path.as_deref()),
        (K::UnsupportedFormat, Some("meshes/part.step"))
    );
}

#[test]
fn malformed_ply_header_names_the_line() {
    let e = err_m(
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty flaot x\nend_header\n",
        F::Ply,
    );
    assert_eq!(e.kind, K::Syntax);
    assert!(e.location.is_some(), "{e}");
}

#[test]
fn open_mesh_loads_with_a_warning() {
    let (v, mut f) = l_block();
    f.pop(); // remove one side quad
    let o = load_mesh(&obj(&v, &f), F::Obj, Units::Mm, &Limits::default(), "open").unwrap();
    assert!(!o.report.watertight);
    assert_eq!(o.report.boundary_edges, 4);
    assert_eq!((o.report.volume, o.com), (None, None));
    assert!(
        o.report
            .warnings
            .iter()
            .any(|w| w.contains("not watertight")),
        "{:?}",
        o.report.warnings
    );
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
    assert_eq!(o.sample_surface(100, &mut rng).len(), 100);
}

#[test]
fn non_manifold_mesh_loads_with_a_warning() {
    let (mut v, mut f) = l_block();
    // A fin sharing the edge 0-1 with the block: that edge has three faces.
    v.push([30.0, -20.0, 0.0]);
    f.push(vec![0, 1, 12]);
    let o = load_mesh(&obj(&v, &f), F::Obj, Units::Mm, &Limits::default(), "fin").unwrap();
    assert_eq!(o.report.non_manifold_edges, 1);
    assert!(!o.report.watertight);
    assert!(
        o.report
            .warnings
            .iter()
            .any(|w| w.contains("1 non-manifold edges")),
        "{:?}",
        o.report.warnings
    );
}

#[test]
fn bad_request_mass_and_com() {
    let (v, f) = l_block();
    let mut o = load_mesh(&obj(&v, &f), F::Obj, Units::Mm, &Limits::default(), "m").unwrap();
    for m in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            o.set_mass_properties(Some(m), None).unwrap_err().kind,
            K::BadMass
        );
    }
    let bad = graspd::force::Vec3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        o.set_mass_properties(None, Some(bad)).unwrap_err().kind,
        K::BadCom
    );
    let id = o.id.clone();
    o.set_mass_properties(Some(0.2), None).unwrap();
    assert_ne!(o.id, id, "mass is part of the content id");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Arbitrary bytes never panic any parser.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600), which in 0..3usize) {
        let f = [F::Stl, F::Obj, F::Ply][which];
        let _ = load_mesh(&bytes, f, Units::M, &Limits::default(), "fuzz");
    }

    /// Every prefix and single-byte corruption of valid files either loads or errors.
    #[test]
    fn damaged_valid_files_never_panic(cut in 0.0..1.0f64, pos in 0.0..1.0f64, byte in any::<u8>(), which in 0..5usize) {
        let (v, f) = l_block();
        let (mut bytes, fmt) = match which {
            0 => (stl_binary(&v, &f), F::Stl),
            1 => (stl_ascii(&v, &f), F::Stl),
            2 => (obj(&v, &f), F::Obj),
            3 => (ply_ascii(&v, &f), F::Ply),
            _ => (ply_binary(&v, &f), F::Ply),
        };
        let p = (pos * bytes.len() as f64) as usize % bytes.len();
        bytes[p] = byte;
        bytes.truncate((cut * bytes.len() as f64) as usize + 1);
        if let Ok(o) = load_mesh(&bytes, fmt, Units::Mm, &Limits::default(), "fuzz") {
            prop_assert!(o.triangle_count() > 0 && o.surface_area() > 0.0);
        }
    }
}

/// Files the fuzzer (`bash fuzz/run.sh`) built that make a third-party parser panic:
/// mesh-loader's COLLADA reader indexing past a source, the gltf crate indexing past
/// its accessors and subtracting past zero on a GLB header's length. Each is a clean
/// error the server answers 422, not a panic (`tests/fixtures/fuzz/`).
#[test]
fn files_that_broke_a_third_party_parser_are_clean_errors() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/fuzz");
    for (name, f) in [
        ("dae-c5638a9a99584c5331600fa06aafbc80662cbb54", F::Dae),
        ("gltf-0fca6572815fa8ddece311790f0b56b67e289d88", F::Gltf),
        ("glb-b3735751549893361d69b0fcf449cd4ac9e8b1fb", F::Glb),
    ] {
        let bytes = std::fs::read(dir.join(name)).unwrap();
        let e = err_m(&bytes, f);
        // Syntax where the parser panicked; the GLB's underflow wraps without
        // overflow checks (a release build) and is then a length error.
        assert!(
            matches!(e.kind, K::Syntax | K::Truncated),
            "{name}: {:?} {e}",
            e.kind
        );
    }
}
