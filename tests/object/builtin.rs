//! Built-ins: the checked-in meshes equal what the generator writes, and each
//! built-in loads as a clean, closed, outward mesh with mass and COM.

use graspd::object::builtin;
use graspd::object::formats::MeshFormat;
use graspd::object::{Limits, Units, load_mesh};
use std::path::Path;

#[test]
fn checked_in_meshes_equal_the_generator() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    let write = std::env::var_os("GRASPD_WRITE_MESHES").is_some();
    if write {
        for name in builtin::NAMES {
            std::fs::write(
                dir.join(format!("{name}.obj")),
                builtin::generate(name).unwrap(),
            )
            .unwrap();
        }
    }
    for name in builtin::NAMES {
        let text = builtin::generate(name).expect("generator");
        let path = dir.join(format!("{name}.obj"));
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == text,
            "{} differs from the generator: run GRASPD_WRITE_MESHES=1 cargo test --test object builtin",
            path.display()
        );
        assert_eq!(
            builtin::embedded(name).unwrap(),
            text.as_bytes(),
            "{name}: embedded bytes are stale"
        );
    }
}

#[test]
fn generated_meshes_are_clean_and_outward() {
    for name in builtin::NAMES {
        let text = builtin::generate(name).unwrap();
        let obj = load_mesh(
            text.as_bytes(),
            MeshFormat::Obj,
            Units::M,
            &Limits::default(),
            name,
        )
        .unwrap();
        let r = &obj.report;
        // The mug's handle runs into its wall: two closed pieces whose union is the
        // surface, with hairline seams where the buried faces were cut back.
        let union = r.interior_faces_dropped > 0;
        assert!(r.watertight || union, "{name}: {r:?}");
        assert_eq!(
            (r.flipped, r.duplicates_merged, r.degenerate_removed),
            (0, 0, 0),
            "{name}"
        );
        assert!(r.volume.unwrap() > 0.0, "{name}");
        assert!(
            r.warnings
                .iter()
                .all(|w| union && (w.contains("closed pieces overlap") || w.contains("seams"))),
            "{name}: {:?}",
            r.warnings
        );
    }
}

#[test]
fn every_builtin_has_mass_and_com() {
    for name in builtin::NAMES {
        let obj = builtin::get(name).unwrap_or_else(|| panic!("{name}"));
        assert_eq!(obj.id, format!("builtin:{name}"));
        assert!(obj.mass.unwrap() > 0.0);
        let com = obj.com.expect("com");
        let (lo, hi) = obj.aabb();
        assert!(
            (0..3).all(|k| lo[k] < com[k] && com[k] < hi[k]),
            "{name}: COM {com:?} outside its box"
        );
        // Prepared once: the same Arc comes back.
        assert!(std::sync::Arc::ptr_eq(
            &obj,
            &builtin::get(&format!("builtin:{name}")).unwrap()
        ));
    }
    assert!(builtin::get("no-such-thing").is_none());
}

#[test]
fn hex_nut_is_the_papers_hexagon() {
    let nut = builtin::get("hex-nut").unwrap();
    let s3 = 3f64.sqrt() / 2.0 * 0.025;
    for corner in [[s3, -0.0125], [-s3, -0.0125], [0.0, 0.025]] {
        for z in [-0.01, 0.01] {
            let p = graspd::force::Vec3::new(corner[0], corner[1], z);
            let q = nut.project(&p);
            assert!(
                (q.position - p).norm() < 1e-15,
                "corner {p:?} is not a vertex: {:?}",
                q.position
            );
        }
    }
    let (lo, hi) = nut.aabb();
    assert!((hi.y - 0.025).abs() < 1e-15 && (lo.y + 0.025).abs() < 1e-15);
    assert!((hi.x - s3).abs() < 1e-15 && (hi.z - 0.01).abs() < 1e-15);
    assert!(nut.com.unwrap().norm() < 1e-12);
}

#[test]
fn unit_sphere_is_radius_one_at_the_origin() {
    let s = builtin::get("unit-sphere").unwrap();
    let (lo, hi) = s.aabb();
    for k in 0..3 {
        assert!((hi[k] - 1.0).abs() < 1e-12 && (lo[k] + 1.0).abs() < 1e-12);
    }
    // The paper's contacts are vertices, with radial normals.
    for p in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]] {
        let p = graspd::force::Vec3::from(p);
        let q = s.project(&p);
        assert!(
            (q.position - p).norm() < 1e-12 && (q.normal - p).norm() < 1e-9,
            "{q:?}"
        );
    }
    assert!(s.com.unwrap().norm() < 1e-9);
}

#[test]
fn benchmark_generators_give_closed_spheres() {
    let (v, f) = builtin::icosphere(3);
    assert_eq!(f.len(), 20 * 4usize.pow(3));
    let ico = graspd::object::load_triangles(v, f, Units::M, &Limits::default(), "ico").unwrap();
    assert!(ico.report.watertight && ico.report.flipped == 0);
    assert!((ico.report.volume.unwrap() - 4.0 / 3.0 * std::f64::consts::PI).abs() < 0.1);
    // About 40k triangles for the search benchmarks: 2 * 200 * 99.
    let uv = builtin::uv_sphere(0.05, 100, 200);
    assert_eq!(uv.triangles.len(), 39_600);
    let uv = graspd::object::load_triangles(
        uv.vertices,
        uv.triangles,
        Units::M,
        &Limits::default(),
        "uv",
    )
    .unwrap();
    assert!(
        uv.report.watertight && uv.report.flipped == 0,
        "{:?}",
        uv.report
    );
    assert_eq!(builtin::octasphere(1.0, 112).triangles.len(), 100_352);
}
