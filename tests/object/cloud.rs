//! Objects from a camera: clouds made here by ray-casting the YCB scans from virtual
//! depth cameras (tests/util/camera.rs), reconstructed, and judged on the true mesh.

use crate::util;
use graspd::force::Vec3;
use graspd::object::PreparedObject;
use graspd::object::Units;
use graspd::object::cloud::{CloudFormat, Sensed, Viewpoint, prepare};
use util::camera::{Camera, pcd_binary, seen};

const PARTS: [&str; 4] = [
    "banana_011",
    "mustard_bottle_006",
    "power_drill_035",
    "scissors_037",
];

/// Distances from the reconstruction's observed faces' centres to the true surface:
/// (mean, 95th percentile).
pub fn observed_error(cloud: &PreparedObject, truth: &PreparedObject) -> (f64, f64) {
    let (v, t) = cloud.mesh();
    let mut d: Vec<f64> = t
        .iter()
        .enumerate()
        .filter(|(f, _)| cloud.face_observed(*f as u32) == Some(true))
        .map(|(_, t)| {
            let c = t.iter().fold(Vec3::zeros(), |s, &i| s + v[i as usize]) / 3.0;
            (truth.project(&c).position - c).norm()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    (mean, d[d.len() * 95 / 100])
}

fn from_pcd(points: &[Vec3], viewpoint: Option<Viewpoint>, eye: Vec3) -> PreparedObject {
    let bytes = pcd_binary(points, eye);
    prepare(
        &Sensed::File {
            format: CloudFormat::Pcd,
            bytes: &bytes,
            units: Units::M,
            viewpoint,
        },
        "cloud",
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
#[ignore = "prints the reconstruction table"]
fn reconstruction_table() {
    for part in std::env::var("PART")
        .map(|p| vec![p])
        .unwrap_or(PARTS.map(String::from).to_vec())
    {
        let part = part.as_str();
        let truth = util::object::scan(part);
        for views in [1, 2, 4] {
            let (points, cams) = seen(&truth, views, 7);
            let t = std::time::Instant::now();
            let vp = if views == 1 {
                None
            } else {
                Some(Viewpoint::Outward)
            };
            let obj = from_pcd(&points, vp, cams[0].origin());
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let (mean, p95) = observed_error(&obj, &truth);
            let r = obj.report.cloud.as_ref().unwrap();
            println!(
                "{part:20} views {views} points {:6} out {:4} tris {:6} obs {:.2} cell {:.2}mm fit {:.2}/{:.2}mm truth {:.2}/{:.2}mm watertight {} comp {} closed {} bnd {} nm {} conf {} mirror {} {ms:.0} ms",
                r.points_used,
                r.dropped_outliers,
                obj.triangle_count(),
                r.observed_fraction,
                r.cell * 1e3,
                r.distance_mean * 1e3,
                r.distance_p95 * 1e3,
                mean * 1e3,
                p95 * 1e3,
                obj.report.watertight,
                obj.report.components,
                obj.report.closed_components,
                obj.report.boundary_edges,
                obj.report.non_manifold_edges,
                obj.report.orientation_conflicts,
                r.symmetry_plane.is_some()
            );
        }
    }
}

/// A cloud merged from four cameras, with no one viewpoint: its estimated normals are
/// oriented outward, consistently, on every part (at most 3% point inward, near thin
/// parts and edges where the true side is ambiguous within 3 mm).
#[test]
fn merged_clouds_get_outward_normals() {
    use graspd::object::cloud::oriented_normals;
    for part in PARTS {
        let truth = util::object::scan(part);
        let (points, _) = seen(&truth, 4, 7);
        let (pts, normals) = oriented_normals(&points, None);
        let near: Vec<bool> = pts
            .iter()
            .map(|p| (truth.project(p).position - p).norm() < 3e-3)
            .collect();
        let inward = pts
            .iter()
            .zip(&normals)
            .zip(&near)
            .filter(|((p, n), near)| **near && truth.project(p).normal.dot(n) < 0.0)
            .count();
        let total = near.iter().filter(|n| **n).count();
        assert!(
            inward * 100 <= 3 * total,
            "{part}: {inward} of {total} inward"
        );
    }
}

fn file(
    format: CloudFormat,
    bytes: &[u8],
    viewpoint: Option<Viewpoint>,
) -> Result<PreparedObject, graspd::object::LoadError> {
    prepare(
        &Sensed::File {
            format,
            bytes,
            units: Units::M,
            viewpoint,
        },
        "cloud",
    )
}

/// One view and four, on every part: the observed surface within 3 mm (p95) of the true
/// mesh from one camera and 2 mm from four; a closed solid; the report's counts add up.
#[test]
fn reconstruction_is_close_to_the_true_mesh_where_it_was_seen() {
    for part in PARTS {
        let truth = util::object::scan(part);
        for (views, limit) in [(1, 3e-3), (4, 2e-3)] {
            let (points, cams) = seen(&truth, views, 11);
            let vp = if views == 1 {
                None
            } else {
                Some(Viewpoint::Outward)
            };
            let obj = from_pcd(&points, vp, cams[0].origin());
            let (mean, p95) = observed_error(&obj, &truth);
            let r = obj.report.cloud.as_ref().expect("a cloud report");
            let what = format!("{part}, {views} views: mean {mean:.5} p95 {p95:.5}, {r:?}");
            assert!(p95 <= limit, "{what}");
            assert!(
                obj.report.watertight || obj.report.boundary_edges < 50,
                "{what}"
            );
            assert_eq!(r.points_read, points.len(), "{what}");
            assert_eq!(
                r.points_used + r.dropped_outliers + r.dropped_nan,
                r.points_read,
                "{what}"
            );
            // 1% outliers were added; most lie well off the surface.
            assert!(
                r.dropped_outliers as f64 >= 0.004 * points.len() as f64,
                "{what}"
            );
            assert!(
                r.distance_p95 <= limit && r.observed_fraction > 0.15,
                "{what}"
            );
            assert_eq!(
                r.orientation,
                if views == 1 { "viewpoint" } else { "outward" },
                "{what}"
            );
            if views == 1 {
                let eye = r.viewpoint.expect("the viewpoint");
                assert!((Vec3::from(eye) - cams[0].origin()).norm() < 1e-6, "{what}");
            }
        }
    }
}

/// The same points as PCD (ascii, binary, binary_compressed), PLY and .xyz: one object,
/// one id; other points, another id.
#[test]
fn every_cloud_format_gives_the_same_object_for_the_same_points() {
    use util::camera::{pcd_ascii, pcd_compressed, ply_points, xyz_text};
    let truth = util::object::scan("banana_011");
    let (points, cams) = seen(&truth, 1, 3);
    let eye = cams[0].origin().map(|c| c as f32 as f64);
    let vp = Some(Viewpoint::At(eye));
    let ids: Vec<(String, String, usize)> = [
        ("pcd ascii", CloudFormat::Pcd, pcd_ascii(&points, eye)),
        ("pcd binary", CloudFormat::Pcd, pcd_binary(&points, eye)),
        (
            "pcd binary_compressed",
            CloudFormat::Pcd,
            pcd_compressed(&points, eye),
        ),
        ("ply", CloudFormat::Ply, ply_points(&points)),
        ("xyz", CloudFormat::Xyz, xyz_text(&points)),
    ]
    .into_iter()
    .map(|(what, f, bytes)| {
        let obj = file(f, &bytes, vp).unwrap_or_else(|e| panic!("{what}: {e}"));
        (what.to_owned(), obj.id.clone(), obj.triangle_count())
    })
    .collect();
    for w in ids.windows(2) {
        assert_eq!(
            (&w[0].1, w[0].2),
            (&w[1].1, w[1].2),
            "{} vs {}",
            w[0].0,
            w[1].0
        );
    }
    // The PCD's own VIEWPOINT is the default viewpoint.
    let own = file(CloudFormat::Pcd, &pcd_binary(&points, eye), None).expect("pcd");
    assert_eq!(own.id, ids[0].1);
    let mut moved = points.clone();
    moved[0].x += 1e-3;
    let other = file(CloudFormat::Xyz, &xyz_text(&moved), vp).expect("xyz");
    assert_ne!(other.id, ids[0].1);
}

/// A depth image with its mask and camera: the same surface as the cloud, the camera's
/// origin as the viewpoint, and carving from the real pixels.
#[test]
fn a_depth_image_becomes_the_object_it_shows() {
    use graspd::object::cloud::{DepthImage, Intrinsics};
    let truth = util::object::scan("mustard_bottle_006");
    let (lo, hi) = truth.aabb();
    let cam = &Camera::ring((lo + hi) / 2.0, 0.5, 35.0, 20.0, 1)[0];
    let depth = cam.render(&truth, 1e-3, 5);
    let png = cam.depth_png(&depth, 1e-4);
    let mask: Vec<u8> = depth
        .iter()
        .map(|z| if *z > 0.0 { 255 } else { 0 })
        .collect();
    let mask = util::camera::png8(cam.width, cam.height, &mask);
    let image = DepthImage {
        png: &png,
        scale: 1e-4,
        intrinsics: Intrinsics {
            fx: cam.fx,
            fy: cam.fy,
            cx: cam.cx,
            cy: cam.cy,
        },
        camera_pose: cam.pose,
        mask: Some(&mask),
    };
    let obj = prepare(&Sensed::Depth(image), "depth").unwrap_or_else(|e| panic!("{e}"));
    let (_, p95) = observed_error(&obj, &truth);
    let r = obj.report.cloud.as_ref().expect("report");
    assert!(p95 <= 3e-3, "p95 {p95}: {r:?}");
    assert_eq!(r.source, "depth");
    assert_eq!(r.points_read, depth.iter().filter(|z| **z > 0.0).count());
    assert!((Vec3::from(r.viewpoint.expect("viewpoint")) - cam.origin()).norm() < 1e-9);
    assert!(
        obj.report
            .warnings
            .iter()
            .any(|w| w.contains("centre of mass")),
        "{:?}",
        obj.report.warnings
    );
}

/// Bad clouds and depth images are refused with what was wrong; NaN points are counted.
#[test]
fn bad_clouds_are_refused_with_the_reason() {
    use graspd::object::LoadErrorKind as K;
    use graspd::object::cloud::{DepthImage, Intrinsics};
    use util::camera::{png8, png16, xyz_text};
    let kind = |r: Result<PreparedObject, graspd::object::LoadError>| r.map(|_| ()).unwrap_err();
    assert_eq!(kind(file(CloudFormat::Xyz, b"", None)).kind, K::Empty);
    let few: Vec<Vec3> = (0..50)
        .map(|i| {
            Vec3::new(
                i as f64 * 1e-3,
                (i % 7) as f64 * 1e-3,
                (i % 3) as f64 * 1e-3,
            )
        })
        .collect();
    let e = kind(file(CloudFormat::Xyz, &xyz_text(&few), None));
    assert_eq!(e.kind, K::TooFewPoints, "{e}");
    assert!(e.to_string().contains("50 usable points"), "{e}");
    let e = kind(file(
        CloudFormat::Xyz,
        "nan nan nan\n".repeat(200).as_bytes(),
        None,
    ));
    assert_eq!(e.kind, K::NonFinite, "{e}");
    assert!(e.to_string().contains("all 200 points"), "{e}");
    let plane: Vec<Vec3> = (0..900)
        .map(|i| Vec3::new((i % 30) as f64 * 2e-3, (i / 30) as f64 * 2e-3, 0.5))
        .collect();
    let e = kind(file(CloudFormat::Xyz, &xyz_text(&plane), None));
    assert_eq!(e.kind, K::NoVolume, "{e}");
    assert!(e.hint().contains("second view"), "{}", e.hint());
    let e = kind(file(CloudFormat::Xyz, b"1 2\n", None));
    assert_eq!(e.kind, K::Syntax);
    assert!(e.to_string().contains("line 1"), "{e}");

    let truth = util::object::scan("banana_011");
    let (mut points, _) = seen(&truth, 1, 2);
    let n = points.len();
    points.extend([Vec3::repeat(f64::NAN); 10]);
    let obj = file(
        CloudFormat::Xyz,
        &xyz_text(&points),
        Some(Viewpoint::At(Vec3::new(0.0, 0.0, 1.0))),
    )
    .expect("nan points are dropped");
    let r = obj.report.cloud.as_ref().expect("report");
    assert_eq!((r.points_read, r.dropped_nan), (n + 10, 10));

    let k = Intrinsics {
        fx: 500.0,
        fy: 500.0,
        cx: 4.0,
        cy: 4.0,
    };
    let depth16 = png16(8, 8, &[1000; 64]);
    let zeros = png16(8, 8, &[0; 64]);
    let image = |png: &'static [u8], k: Intrinsics, mask: Option<&'static [u8]>| DepthImage {
        png,
        scale: 1e-3,
        intrinsics: k,
        camera_pose: nalgebra::Isometry3::identity(),
        mask,
    };
    let leak = |v: Vec<u8>| -> &'static [u8] { Box::leak(v.into_boxed_slice()) };
    let depth16 = leak(depth16);
    let cases = [
        (
            image(depth16, Intrinsics { fx: 0.0, ..k }, None),
            K::BadCamera,
            "fx = 0",
        ),
        (image(leak(zeros), k, None), K::BadDepth, "every pixel"),
        (
            image(leak(png8(8, 8, &[10; 64])), k, None),
            K::BadDepth,
            "16",
        ),
        (
            image(depth16, k, Some(leak(png8(4, 4, &[1; 16])))),
            K::BadDepth,
            "same size",
        ),
    ];
    for (img, want, says) in cases {
        let e = kind(prepare(&Sensed::Depth(img), "d"));
        assert_eq!(e.kind, want, "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
}

/// A real PCD cut short, its header's bytes changed one at a time, and headers that
/// declare far more than they hold: each is read or refused with a reason, never a
/// panic, and never an allocation of what a header merely claims.
#[test]
fn broken_pcd_files_are_refused_not_trusted() {
    use graspd::object::cloud::read;
    let milk = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/clouds/milk.pcd"
    ))
    .unwrap();
    let good = read(CloudFormat::Pcd, &milk).expect("the real file reads");
    assert_eq!((good.total, good.non_finite), (13_704, 0));
    let header_end = milk.windows(5).position(|w| w == b"DATA ").unwrap() + 25;
    let mut mutants: Vec<Vec<u8>> = (1..20)
        .map(|k| milk[..milk.len() * k / 20].to_vec())
        .collect();
    for i in 0..header_end {
        for b in [b'9', b' ', b'\n', 0xff] {
            let mut m = milk.clone();
            m[i] = b;
            mutants.push(m);
        }
    }
    for (n, kind) in [
        ("4000000000", "binary_compressed"),
        ("99999999", "binary"),
        ("99999999", "ascii"),
    ] {
        let head = format!(
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {n}\nHEIGHT 1\n\
             VIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {kind}\n"
        );
        let mut m = head.into_bytes();
        m.extend_from_slice(&[16, 0, 0, 0, 255, 255, 255, 127, 1, 2, 3, 4]);
        mutants.push(m);
    }
    let mut refused = 0;
    for m in &mutants {
        match read(CloudFormat::Pcd, m) {
            Ok(r) => assert!(r.points.iter().all(|p| p.iter().all(|c| c.is_finite()))),
            Err(e) => {
                refused += 1;
                assert!(!e.to_string().is_empty());
            }
        }
    }
    assert!(refused >= 20, "{refused} of {} refused", mutants.len());
}
