//! Hand collision checks on real scanned meshes (YCB banana, mustard bottle, power
//! drill; see tests/fixtures/scans/LICENSES.md), and crease-respecting normals.
//!
//! The collision model is checked against parry's own box-mesh intersection test plus
//! an independent inside test; a known-free and a known-colliding pose are built from
//! the scan's own geometry and checked against its vertices; the Robotiq must find
//! collision-free grasps on each scan, every one verified from the JSON alone.

mod hand_common;
mod search_common;

use graspd::force::Vec3;
use graspd::hand::close::{CloseFailure, close_jaw};
use graspd::hand::collision::{HandBox, PAD_COMPLIANCE, Part, Rejection, check_boxes};
use graspd::hand::jaw::jaw_poses_closing;
use graspd::hand::{JawOptions, Pose, builtin as hands};
use graspd::object::{Limits, MeshFormat, PreparedObject, Units, builtin, load_mesh};
use hand_common::{grid, in_local_box, inside, jaw_boxes_local};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use parry3d_f64::math::{Pose as PPose, Rotation as PRot, Vector as PVec};
use parry3d_f64::shape::Cuboid;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::sync::Arc;

const SCANS: [&str; 3] = ["banana_011", "mustard_bottle_006", "power_drill_035"];

fn scan(name: &str) -> Arc<PreparedObject> {
    let path = format!(
        "{}/tests/fixtures/scans/{name}.obj",
        env!("CARGO_MANIFEST_DIR")
    );
    let bytes = std::fs::read(&path).unwrap();
    Arc::new(load_mesh(&bytes, MeshFormat::Obj, Units::M, &Limits::default(), name).unwrap())
}

/// Parry's own answer for one box: its cuboid overlaps a triangle of the mesh, or the
/// box's centre is inside the mesh (three-ray majority, `hand_common::inside`).
fn parry_says_collides(obj: &PreparedObject, b: &HandBox) -> bool {
    let t = b.pose.position();
    let q = b.pose.iso.rotation.quaternion();
    let pose = PPose::from_parts(
        PVec::new(t.x, t.y, t.z),
        PRot::from_xyzw(q.i, q.j, q.k, q.w),
    );
    let cuboid = Cuboid::new(PVec::new(b.half.x, b.half.y, b.half.z));
    parry3d_f64::query::intersection_test(&pose, &cuboid, &PPose::IDENTITY, obj.trimesh())
        .unwrap()
        .intersecting
        || inside(obj, &t)
}

/// How far the deepest vertex of `obj` lies inside box `(lo, hi)` of frame `pose` (m; 0 if none).
fn deepest_vertex(obj: &PreparedObject, pose: &Pose, lo: &Vec3, hi: &Vec3) -> f64 {
    let (verts, _) = obj.mesh();
    verts
        .iter()
        .map(|v| {
            let q = pose.to_local(v);
            (0..3)
                .map(|k| (q[k] - lo[k]).min(hi[k] - q[k]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_box_test_agrees_with_parry_on_every_scan_pose() {
    // Every box of every approach of antipodal pairs on each scan: a refusal as
    // `collision` is exactly parry's overlap (or containment), nothing more.
    let hand = hands::get("robotiq-2f-85").unwrap();
    let gap = JawOptions::default().pad_gap;
    for name in SCANS {
        let obj = scan(name);
        let (mut boxes, mut hits) = (0, 0);
        for (a, b) in hand_common::antipodal_pairs(&obj, 40, 11, 15.0) {
            let closing = b.position - a.position;
            let width = closing.norm();
            if width > hand.max_aperture {
                continue;
            }
            let open = (width + 0.02).min(hand.max_aperture);
            let poses =
                jaw_poses_closing(&a.position, &b.position, &closing, &Vec3::z(), 6).unwrap();
            for pose in poses {
                for bx in graspd::hand::collision::jaw_boxes_swept(&hand, &pose, width, open, gap) {
                    let ours = check_boxes(&obj, &[bx], &[]);
                    let theirs = parry_says_collides(&obj, &bx);
                    assert_eq!(
                        ours.is_err(),
                        theirs,
                        "{name}: {:?} box at {} ours {ours:?}",
                        bx.part,
                        bx.pose.position()
                    );
                    boxes += 1;
                    hits += theirs as usize;
                }
            }
        }
        // Both verdicts occur, so the agreement says something.
        assert!(
            boxes > 100 && hits > 0 && hits < boxes,
            "{name}: {hits} of {boxes}"
        );
    }
}

/// A pose from above across the banana at `x0`: closing across the slice of the scan
/// near `x0`, approach down (-z), TCP at the slice's centre. Built from the vertices alone.
fn across_the_banana(obj: &PreparedObject, x0: f64) -> Pose {
    let (verts, _) = obj.mesh();
    let slice: Vec<&Vec3> = verts.iter().filter(|v| (v.x - x0).abs() < 0.004).collect();
    assert!(slice.len() > 10);
    let lo = slice
        .iter()
        .fold(Vec3::repeat(f64::INFINITY), |m, v| m.inf(v));
    let hi = slice
        .iter()
        .fold(Vec3::repeat(f64::NEG_INFINITY), |m, v| m.sup(v));
    Pose::from_xz((lo + hi) / 2.0, Vec3::y(), -Vec3::z())
}

#[test]
fn a_known_free_and_a_known_colliding_pose_on_the_banana_scan() {
    let hand = hands::get("robotiq-2f-85").unwrap();
    let obj = scan("banana_011");
    let pose = across_the_banana(&obj, 0.02);
    // Free: the pads close on the banana's sides, and no vertex of the scan is inside
    // any box (the fingers' beyond the pads' compliance), nor any grid point of a box
    // inside the banana.
    let closed = close_jaw(&hand, &obj, &pose, 0.01, PAD_COMPLIANCE, &[]).unwrap();
    assert!(
        closed.width > 0.02 && closed.width < 0.06,
        "{}",
        closed.width
    );
    let shift = ((closed.contacts[0].position + closed.contacts[1].position) / 2.0
        - pose.position())
    .dot(&pose.closing());
    let mut on_contacts = pose;
    on_contacts.iso.translation.vector += pose.closing() * shift;
    let local = jaw_boxes_local(&hand, closed.width, closed.open_width, PAD_COMPLIANCE);
    for (k, (lo, hi)) in local.iter().enumerate() {
        let frame = if k < 2 { &on_contacts } else { &pose };
        assert_eq!(deepest_vertex(&obj, frame, lo, hi), 0.0, "box {k}");
        assert!(
            grid(frame, lo, hi, 6).iter().all(|p| !inside(&obj, p)),
            "box {k}"
        );
    }
    // The old 0.1 mm pad allowance would have refused it: the scan stands proud of the
    // contact planes by more than that inside the pads, though by less than 2 mm.
    let strict = jaw_boxes_local(&hand, closed.width, closed.width, 1e-4);
    let proud = (0..2)
        .map(|k| deepest_vertex(&obj, &on_contacts, &strict[k].0, &strict[k].1))
        .fold(0.0, f64::max);
    assert!(proud > 1e-4 && proud < PAD_COMPLIANCE, "{proud}");

    // Colliding: the same pose 30 mm lower puts the palm into the banana, deep enough to
    // swallow scan vertices (independently of the box test), and the check says so.
    let mut low = pose;
    low.iso.translation.vector += pose.approach() * 0.03;
    let got = close_jaw(&hand, &obj, &low, 0.01, PAD_COMPLIANCE, &[]);
    let palm = &local[2];
    assert!(deepest_vertex(&obj, &low, &palm.0, &palm.1) > 0.005);
    assert!(
        matches!(got, Err(CloseFailure::Pose(Rejection::Collision { .. }))),
        "{got:?}"
    );
    let palm_box = graspd::hand::collision::jaw_boxes(&hand, &low, closed.width, PAD_COMPLIANCE)[2];
    assert_eq!(
        check_boxes(&obj, &[palm_box], &[]),
        Err(Rejection::Collision { part: Part::Palm })
    );
}

fn pose_of(g: &Value) -> Pose {
    let v = |x: &Value| {
        Vec3::new(
            x[0].as_f64().unwrap(),
            x[1].as_f64().unwrap(),
            x[2].as_f64().unwrap(),
        )
    };
    let q = &g["pose"]["quaternion"];
    let q = [0, 1, 2, 3].map(|k| q[k].as_f64().unwrap());
    Pose {
        iso: Isometry3::from_parts(
            Translation3::from(v(&g["pose"]["position"])),
            UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2])),
        ),
    }
}

#[test]
fn the_robotiq_finds_collision_free_grasps_on_every_scan() {
    let hand = hands::get("robotiq-2f-85").unwrap();
    let gap = JawOptions::default().pad_gap;
    for (name, mass) in SCANS.iter().zip([0.066, 0.6, 0.9]) {
        let obj = scan(name);
        // Decimated scans are not watertight: give the centre of mass.
        let (lo, hi) = obj.aabb();
        let c = (lo + hi) / 2.0;
        let request = json!({
            "object": name,
            "load": {"mass": mass, "com": [c.x, c.y, c.z]},
            "hand": {"gripper": "builtin:robotiq-2f-85"},
            "search": {"candidates": 5000, "top_k": 5, "seed": 1},
        });
        let response = search_common::search_on(obj.clone(), &request).unwrap();
        let answer = serde_json::to_value(&response).unwrap();
        let stats = &answer["stats"];
        let grasps = answer["grasps"].as_array().unwrap();
        assert!(!grasps.is_empty(), "{name}: no grasp; {stats}");
        // Not every posed candidate is refused as a collision any more.
        let (posed, collided) = (
            stats["posed"].as_u64().unwrap(),
            stats["rejected"]["collision"].as_u64().unwrap(),
        );
        assert!(collided < posed, "{name}: {collided} of {posed}");
        let surface = obj.sample_surface(4000, &mut ChaCha8Rng::seed_from_u64(2));
        let (verts, _) = obj.mesh();
        for g in grasps {
            let pose = pose_of(g);
            let width = g["width"].as_f64().unwrap();
            let open = g["open_width"].as_f64().unwrap();
            assert!(width <= hand.max_aperture && open <= hand.max_aperture);
            for (lo, hi) in jaw_boxes_local(&hand, width, open, gap) {
                for p in surface.iter().map(|s| &s.position).chain(verts.iter()) {
                    assert!(
                        !in_local_box(&pose, &lo, &hi, p, 1e-7),
                        "{name}: {p} in a box"
                    );
                }
                for p in grid(&pose, &lo, &hi, 5) {
                    assert!(!inside(&obj, &p), "{name}: box point {p} inside");
                }
            }
        }
        search_common::assert_physically_valid_within(
            &response,
            hand.mu,
            graspd::force::evaluate::RESIDUAL_TOL,
        );
    }
}

// ---- crease-respecting normals ----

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
            let on = graspd::object::SurfacePoint {
                position: point_at(&obj, f, edge),
                normal: at,
                face: f as u32,
            };
            let beside = graspd::object::SurfacePoint {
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
    let got = close_jaw(&hand, &diamond, &pose, 0.01, PAD_COMPLIANCE, &[]);
    assert!(matches!(got, Err(CloseFailure::OnCrease(_))), "{got:?}");
    // Square on, the same box is fine.
    let cube = hand_common::box_object([0.04, 0.04, 0.04], "cube");
    assert!(close_jaw(&hand, &cube, &pose, 0.01, PAD_COMPLIANCE, &[]).is_ok());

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
            let on = graspd::object::SurfacePoint {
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

#[test]
fn the_inside_test_holds_on_a_scan_with_a_hole() {
    let closed = scan("banana_011");
    // The same scan with the top of its middle cut away: an open mesh, as raw scans
    // often are (a hole about 40 x 15 mm).
    let (v, t) = closed.mesh();
    let cut = |f: &[u32; 3]| {
        let c: Vec3 = f.iter().map(|&i| v[i as usize]).sum::<Vec3>() / 3.0;
        c.z > 0.025 && c.x.abs() < 0.02
    };
    let open = graspd::object::load_triangles(
        v.iter().map(|p| [p.x, p.y, p.z]).collect(),
        t.iter().filter(|f| !cut(f)).copied().collect(),
        Units::M,
        &Limits::default(),
        "open-banana",
    )
    .unwrap();
    assert!(open.report.boundary_edges > 10, "{:?}", open.report);
    // Points 1.5 mm either side of the surface, and random points of the bounding box,
    // below the cut: the open scan's answer is the closed one's (three-ray parity on
    // the closed scan is the reference).
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (lo, hi) = closed.aabb();
    let mut points = Vec::new();
    for s in closed.sample_surface(600, &mut rng) {
        points.push(s.position - s.normal * 0.0015);
        points.push(s.position + s.normal * 0.0015);
    }
    for _ in 0..600 {
        use rand::RngExt;
        points.push(Vec3::from_fn(|k, _| rng.random_range(lo[k]..hi[k])));
    }
    let (mut checked, mut parity_wrong, mut insides) = (0, 0, 0);
    for p in points.iter().filter(|p| p.z < 0.015) {
        let want = inside(&closed, p);
        assert_eq!(closed.contains(p), want, "closed scan at {p}");
        assert_eq!(open.contains(p), want, "open scan at {p}");
        parity_wrong += (inside(&open, p) != want) as usize;
        insides += want as usize;
        checked += 1;
    }
    assert!(
        checked > 500 && insides > 100,
        "{checked} points, {insides} inside"
    );
    // Ray parity is fooled by the hole; the pseudo-normal test is not.
    assert!(parity_wrong > 0, "ray parity never fooled");
}
