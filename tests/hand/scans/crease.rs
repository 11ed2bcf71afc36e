//! Crease-respecting normals: on a thin sharp-edged plate with one smooth bevel, on a
//! box turned edge-on to a jaw, and on the built-ins.

use super::{close_jaw, hands, search_common};
use crate::util::hand::free_space;
use graspd::force::Vec3;
use graspd::hand::Pose;
use graspd::hand::close::CloseFailure;
use graspd::object::{Limits, PreparedObject, SurfacePoint, Units, builtin};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

/// A thin plate, 60 x 40 x 3 mm, whose +x end is bevelled: the top face meets a
/// chamfer sloping 20° (a smooth edge at the default crease angle) that drops to a 1 mm
/// end face; every other edge is sharp (70° or 90°).
fn bevelled_plate(crease: Option<f64>) -> PreparedObject {
    let (l, w, t, te) = (0.03, 0.02, 0.003, 0.001);
    let cx = l - (t - te) / 20f64.to_radians().tan();
    let v = vec![
        [-l, -w, 0.0],
        [l, -w, 0.0],
        [l, w, 0.0],
        [-l, w, 0.0],
        [-l, -w, t],
        [cx, -w, t],
        [cx, w, t],
        [-l, w, t],
        [l, -w, te],
        [l, w, te],
    ];
    let f = vec![
        [0, 2, 1],
        [0, 3, 2], // bottom
        [4, 5, 6],
        [4, 6, 7], // top
        [5, 8, 9],
        [5, 9, 6], // chamfer
        [1, 2, 9],
        [1, 9, 8], // +x end
        [0, 4, 7],
        [0, 7, 3], // -x end
        [0, 1, 8],
        [0, 8, 5],
        [0, 5, 4], // -y side
        [3, 7, 6],
        [3, 6, 9],
        [3, 9, 2], // +y side
    ];
    let mut obj =
        graspd::object::load_triangles(v, f, Units::M, &Limits::default(), "plate").unwrap();
    if let Some(d) = crease {
        obj.set_crease_angle(d).unwrap();
    }
    obj
}

/// Unit normal of triangle `f` of `obj` from its corners.
fn face_normal(obj: &PreparedObject, f: usize) -> Vec3 {
    let (v, t) = obj.mesh();
    let [a, b, c] = t[f].map(|i| v[i as usize]);
    (b - a).cross(&(c - a)).normalize()
}

/// Every edge `k` of every face `f` with the face across it (by shared corners).
fn edges(obj: &PreparedObject) -> Vec<(usize, usize, usize)> {
    let (_, t) = obj.mesh();
    let mut out = Vec::new();
    for (f, tf) in t.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tf[k], tf[(k + 1) % 3]);
            if let Some(g) =
                (0..t.len()).find(|&g| g != f && t[g].contains(&a) && t[g].contains(&b))
            {
                out.push((f, k, g));
            }
        }
    }
    out
}

/// Barycentric coordinates of the point a fraction `s` along edge `k`, moved `inset`
/// (barycentric) towards the third corner.
fn on_edge(k: usize, s: f64, inset: f64) -> [f64; 3] {
    let mut b = [0.0; 3];
    b[k] = (1.0 - s) * (1.0 - inset);
    b[(k + 1) % 3] = s * (1.0 - inset);
    b[(k + 2) % 3] = inset;
    b
}

fn point_at(obj: &PreparedObject, f: usize, bary: [f64; 3]) -> Vec3 {
    let (v, t) = obj.mesh();
    (0..3).map(|i| v[t[f][i] as usize] * bary[i]).sum()
}

#[test]
fn beside_a_crease_the_normal_is_the_face_normal_and_on_it_there_is_none() {
    let obj = bevelled_plate(None);
    assert_eq!(obj.report.crease_angle_deg, 30.0);
    let (_, t) = obj.mesh();
    let (mut creases, mut smooth) = (0, 0);
    for (f, k, g) in edges(&obj) {
        let (nf, ng) = (face_normal(&obj, f), face_normal(&obj, g));
        let angle = nf.angle(&ng).to_degrees();
        let (a, b) = (t[f][k], t[f][(k + 1) % 3]);
        // Whether faces at these corners of f could blend into its normal (less than 30°
        // off, not coplanar): where none could, the normal must be the face's own.
        let blends = |corners: &[u32]| {
            (0..t.len()).any(|h| {
                corners.iter().any(|c| t[h].contains(c))
                    && (1e-6..30.0).contains(&nf.angle(&face_normal(&obj, h)).to_degrees())
            })
        };
        let (edge_blends, face_blends) = (blends(&[a, b]), blends(&t[f]));
        for s in [0.2, 0.5, 0.8] {
            let edge = on_edge(k, s, 0.0);
            let at = obj.normal_at_face(f as u32, edge).unwrap();
            let on = SurfacePoint {
                position: point_at(&obj, f, edge),
                normal: at,
                face: f as u32,
            };
            let beside = SurfacePoint {
                position: point_at(&obj, f, on_edge(k, s, 1e-6)),
                normal: obj.normal_at_face(f as u32, on_edge(k, s, 1e-6)).unwrap(),
                face: f as u32,
            };
            assert!(
                !obj.on_crease(&beside),
                "a hair beside an edge is a contact"
            );
            if angle > 30.0 {
                creases += 1;
                assert!(
                    obj.on_crease(&on),
                    "face {f} edge {k}: on a {angle:.0}° crease"
                );
                if !edge_blends {
                    assert!(
                        (at - nf).norm() < 1e-9,
                        "face {f} edge {k}: {:?}",
                        at.as_slice()
                    );
                }
                if !face_blends {
                    assert!(
                        (beside.normal - nf).norm() < 1e-9,
                        "face {f} {:?} edge {k} s {s}: {:?} {:?} vs {:?}",
                        t[f],
                        at.as_slice(),
                        beside.normal.as_slice(),
                        nf.as_slice()
                    );
                }
                // Nothing of the other side is blended in.
                assert!(at.angle(&ng) > 30f64.to_radians(), "face {f}: {at} vs {ng}");
            } else if angle > 1e-6 {
                smooth += 1;
                // Smoothed across: both sides agree on the edge, between the two faces.
                let kg = (0..3)
                    .find(|&j| t[g][j] == b && t[g][(j + 1) % 3] == a)
                    .unwrap();
                let other = obj
                    .normal_at_face(g as u32, on_edge(kg, 1.0 - s, 0.0))
                    .unwrap();
                assert!((at - other).norm() < 1e-9, "{at} vs {other}");
                assert!(at.angle(&nf) < angle.to_radians() && at.angle(&ng) < angle.to_radians());
                assert!(!obj.on_crease(&on));
            }
        }
    }
    assert!(
        creases > 60 && smooth == 6,
        "{creases} creases, {smooth} smooth"
    );

    // With a 15° crease the chamfer's edge is sharp too: the face normal everywhere.
    let sharp = bevelled_plate(Some(15.0));
    assert_eq!(sharp.report.crease_angle_deg, 15.0);
    assert_eq!(sharp.crease_angle_deg(), 15.0);
    assert_ne!(
        sharp.id, obj.id,
        "the crease angle is part of the content id"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let p = sharp.sample_point(&mut rng);
        assert!((p.normal - face_normal(&sharp, p.face as usize)).norm() < 1e-9);
    }
    // Back to the default: the default's normals and id.
    let mut back = bevelled_plate(Some(15.0));
    back.set_crease_angle(30.0).unwrap();
    assert_eq!(back.id, obj.id);
    for bad in [-1.0, 180.5, f64::NAN] {
        let e = bevelled_plate(None).set_crease_angle(bad).unwrap_err();
        assert_eq!(e.kind.code(), "bad_crease_angle");
    }
}

#[test]
fn the_pose_check_refuses_a_pad_on_a_crease_edge_and_the_search_never_returns_one() {
    let hand = hands::get("robotiq-2f-85").unwrap();
    // A 40 mm box turned 45° about z: the pads, closing along x, meet its vertical edges.
    let diamond = {
        let m = builtin::cuboid([0.04, 0.04, 0.04]);
        let r =
            nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), 45f64.to_radians());
        let v = m
            .vertices
            .iter()
            .map(|p| (r * Vec3::from(*p)).into())
            .collect();
        graspd::object::load_triangles(v, m.triangles, Units::M, &Limits::default(), "diamond")
            .unwrap()
    };
    let pose = Pose::from_xz(Vec3::zeros(), Vec3::x(), -Vec3::z());
    let got = close_jaw(
        &hand,
        &diamond,
        &pose,
        0.01,
        &graspd::hand::close::PadRules::default(),
        &free_space(),
    );
    assert!(matches!(got, Err(CloseFailure::OnCrease(_))), "{got:?}");
    // Square on, the same box is fine.
    let cube = super::hand_common::box_object([0.04, 0.04, 0.04], "cube");
    assert!(
        close_jaw(
            &hand,
            &cube,
            &pose,
            0.01,
            &graspd::hand::close::PadRules::default(),
            &free_space()
        )
        .is_ok()
    );

    // No contact of a search on the built-ins lies on a crease edge.
    for name in ["box", "hex-nut", "can", "mug"] {
        let obj = builtin::get(name).unwrap();
        let request = json!({
            "object": format!("builtin:{name}"),
            "hand": {"fingers": 3},
            "search": {"candidates": 600, "top_k": 5, "seed": 4},
        });
        let answer = search_common::search(&request).unwrap();
        for g in &answer.grasps {
            for c in &g.contacts {
                let p = obj.project(&Vec3::from(c.position));
                assert!(
                    !obj.on_crease(&p),
                    "{name}: contact {:?} on a crease",
                    c.position
                );
            }
        }
    }
}

#[test]
fn built_in_normals_respect_their_creases() {
    for name in builtin::NAMES {
        let obj = builtin::get(name).unwrap();
        assert_eq!(obj.report.crease_angle_deg, 30.0);
        let flat = {
            let (v, t) = obj.mesh();
            let v: Vec<[f64; 3]> = v.iter().map(|p| [p.x, p.y, p.z]).collect();
            let mut o =
                graspd::object::load_triangles(v, t.to_vec(), Units::M, &Limits::default(), name)
                    .unwrap();
            o.set_crease_angle(0.0).unwrap();
            o
        };
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..300 {
            let p = obj.sample_point(&mut rng);
            let n_face = face_normal(&obj, p.face as usize);
            // A smooth normal never turns against its face, and a crease angle of 0
            // gives the face normal itself.
            assert!(p.normal.dot(&n_face) > 0.0, "{name}");
            let q = flat.project(&(p.position + n_face * 1e-6));
            assert!(
                (q.normal - face_normal(&flat, q.face as usize)).norm() < 1e-9,
                "{name}"
            );
        }
        // On every crease edge there is no contact; on a flat face beside one, and on
        // every face of the box and the nut's flats, the face normal.
        let (_, t) = obj.mesh();
        for (f, k, g) in edges(&obj).into_iter().step_by(5) {
            let nf = face_normal(&obj, f);
            let angle = nf.angle(&face_normal(&obj, g)).to_degrees();
            let edge = on_edge(k, 0.5, 0.0);
            let on = SurfacePoint {
                position: point_at(&obj, f, edge),
                normal: nf,
                face: f as u32,
            };
            assert_eq!(
                obj.on_crease(&on),
                angle > 30.0,
                "{name} face {f} edge {k}: {angle}°"
            );
            let _ = t;
        }
    }
}
