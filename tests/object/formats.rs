//! One mesh written by the test in every format (and in mm) loads as the same
//! prepared object: same bounding box in metres to 1e-9, same area and volume.

use crate::util::object as object_common;
use graspd::object::{Limits, MeshFormat, PreparedObject, Units, load_mesh};
use object_common::*;

fn load(bytes: &[u8], f: MeshFormat, u: Units) -> PreparedObject {
    load_mesh(bytes, f, u, &Limits::default(), "l-block").unwrap_or_else(|e| panic!("{f}: {e}"))
}

#[test]
fn every_format_gives_the_same_object() {
    let (v, f) = l_block();
    let v_m: Vec<[f64; 3]> = v.iter().map(|p| p.map(|x| x / 1000.0)).collect();
    let cases: Vec<(&str, PreparedObject)> = vec![
        (
            "stl binary mm",
            load(&stl_binary(&v, &f), MeshFormat::Stl, Units::Mm),
        ),
        (
            "stl ascii mm",
            load(&stl_ascii(&v, &f), MeshFormat::Stl, Units::Mm),
        ),
        ("obj mm", load(&obj(&v, &f), MeshFormat::Obj, Units::Mm)),
        (
            "ply ascii mm",
            load(&ply_ascii(&v, &f), MeshFormat::Ply, Units::Mm),
        ),
        (
            "ply binary mm",
            load(&ply_binary(&v, &f), MeshFormat::Ply, Units::Mm),
        ),
        (
            "obj cm",
            load(
                &obj(
                    &v.iter().map(|p| p.map(|x| x / 10.0)).collect::<Vec<_>>(),
                    &f,
                ),
                MeshFormat::Obj,
                Units::Cm,
            ),
        ),
        ("obj m", load(&obj(&v_m, &f), MeshFormat::Obj, Units::M)),
    ];
    for (what, o) in &cases {
        let (lo, hi) = o.aabb();
        for k in 0..3 {
            assert!(lo[k].abs() < 1e-9, "{what}: min {lo:?}");
        }
        assert!(
            (hi - graspd::force::Vec3::new(0.06, 0.05, 0.03)).norm() < 1e-9,
            "{what}: max {hi:?}"
        );
        assert!(
            (o.surface_area() - 0.0102).abs() < 1e-12,
            "{what}: area {}",
            o.surface_area()
        );
        let r = &o.report;
        assert!(r.watertight, "{what}: {r:?}");
        assert_eq!(
            (r.triangle_count, r.vertex_count, r.flipped),
            (20, 12, 0),
            "{what}"
        );
        assert!(
            (r.volume.unwrap() - 5.4e-5).abs() < 1e-15,
            "{what}: volume {:?}",
            r.volume
        );
        let c = o.com.unwrap();
        let first = cases[0].1.com.unwrap();
        assert!((c - first).norm() < 1e-9, "{what}: COM {c:?} vs {first:?}");
    }
    // Unindexed STL facets were merged back into 12 shared vertices.
    assert_eq!(cases[0].1.report.duplicates_merged, 20 * 3 - 12);
    // Same mesh and parameters, same content id, whatever the format.
    assert_eq!(cases[0].1.id, cases[3].1.id);
}

#[test]
fn binary_stl_whose_header_starts_with_solid_is_still_binary() {
    let (v, f) = l_block();
    let mut bytes = stl_binary(&v, &f);
    bytes[..12].copy_from_slice(b"solid export");
    let o = load(&bytes, MeshFormat::Stl, Units::Mm);
    assert_eq!(o.report.triangle_count, 20);
}

#[test]
fn ascii_stl_without_a_name_loads() {
    let (v, f) = l_block();
    let text = String::from_utf8(stl_ascii(&v, &f))
        .unwrap()
        .replacen("solid test", "solid", 1);
    assert_eq!(
        load(text.as_bytes(), MeshFormat::Stl, Units::Mm)
            .report
            .triangle_count,
        20
    );
}

#[test]
fn mm_mesh_declared_as_metres_is_flagged() {
    let (v, f) = l_block();
    // 60 "m" is implausible for a grasped object; the warning suggests mm.
    let o = load(&obj(&v, &f), MeshFormat::Obj, Units::M);
    assert!(
        o.report
            .warnings
            .iter()
            .any(|w| w.contains("declared units look wrong") && w.contains("in mm")),
        "{:?}",
        o.report.warnings
    );
}

#[test]
fn format_names_parse_and_list_the_supported_ones() {
    assert_eq!("STL".parse::<MeshFormat>().unwrap(), MeshFormat::Stl);
    assert_eq!(MeshFormat::from_path("a/b.Ply").unwrap(), MeshFormat::Ply);
    let e = "3ds".parse::<MeshFormat>().unwrap_err();
    assert_eq!(e.kind, graspd::object::LoadErrorKind::UnsupportedFormat);
    assert!(e.to_string().contains("stl, obj, ply"), "{e}");
}

#[test]
fn obj_with_materials_groups_and_negative_indices_loads() {
    // A material library that is not uploaded is ignored; groups are merged; negative
    // (relative) indices resolve against the vertices seen so far.
    let text = "mtllib missing.mtl\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl red\ng one\nf 1 3 2\nf 1 2 4\ng two\nf -4 -1 -2\nf 2 3 4\n";
    let o = load(text.as_bytes(), MeshFormat::Obj, Units::M);
    assert!(o.report.watertight, "{:?}", o.report);
    assert!((o.report.volume.unwrap() - 1.0 / 6.0).abs() < 1e-15);
}
