//! Hand collision checks on real scanned meshes (YCB banana, mustard bottle, power
//! drill; see tests/fixtures/scans/LICENSES.md), and crease-respecting normals.
//!
//! The collision model is checked against parry's own box-mesh intersection test plus
//! an independent inside test; a known-free and a known-colliding pose are built from
//! the scan's own geometry and checked against its vertices; the Robotiq and the Franka
//! hand must find collision-free grasps on each scan (and on the YCB scissors, a thin
//! flat part), every one verified from the JSON alone; the
//! inside test holds on a scan with a hole. Crease normals: `hand_scans/crease.rs`.

mod crease;
use crate::util::hand as hand_common;
use crate::util::hand::free_space;
use crate::util::search as search_common;

use graspd::force::Vec3;
use graspd::hand::close::{CloseFailure, close_jaw};
use graspd::hand::collision::{HandBox, PAD_COMPLIANCE, Part, Rejection, check_boxes};
use graspd::hand::jaw::jaw_poses_closing;
use graspd::hand::{JawOptions, Pose, builtin as hands};
use graspd::object::{Limits, MeshFormat, PreparedObject, Units, load_mesh};
use hand_common::{grid, in_local_box, inside, jaw_boxes_local};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use parry3d_f64::math::{Pose as PPose, Rotation as PRot, Vector as PVec};
use parry3d_f64::shape::Cuboid;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

const SCANS: [&str; 3] = ["banana_011", "mustard_bottle_006", "power_drill_035"];

use crate::util::object::scan;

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
    let closed = close_jaw(
        &hand,
        &obj,
        &pose,
        0.01,
        &graspd::hand::close::PadRules::default(),
        &free_space(),
    )
    .unwrap();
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
    let got = close_jaw(
        &hand,
        &obj,
        &low,
        0.01,
        &graspd::hand::close::PadRules::default(),
        &free_space(),
    );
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

/// The scans a jaw must grasp, with their masses (kg): a curved part, a bottle, a drill
/// and a thin flat part (the scissors, 19.5 mm thick).
const TO_GRASP: [(&str, f64); 4] = [
    ("banana_011", 0.066),
    ("mustard_bottle_006", 0.6),
    ("power_drill_035", 0.9),
    ("scissors_037", 0.082),
];

#[test]
fn both_jaws_find_collision_free_grasps_on_every_scan() {
    for gripper in ["robotiq-2f-85", "franka-hand"] {
        jaw_finds_collision_free_grasps(gripper);
    }
}

fn jaw_finds_collision_free_grasps(gripper: &str) {
    let hand = hands::get(gripper).unwrap();
    let gap = JawOptions::default().pad_gap;
    for (name, mass) in TO_GRASP {
        let obj = scan(name);
        // Decimated scans are not watertight: give the centre of mass.
        let (lo, hi) = obj.aabb();
        let c = (lo + hi) / 2.0;
        let request = json!({
            "object": name,
            "load": {"mass": mass, "com": [c.x, c.y, c.z]},
            "hand": {"gripper": format!("builtin:{gripper}")},
            "search": {"candidates": 5000, "top_k": 5, "seed": 1},
        });
        let response = search_common::search_on(obj.clone(), &request).unwrap();
        let answer = serde_json::to_value(&response).unwrap();
        let stats = &answer["stats"];
        let grasps = answer["grasps"].as_array().unwrap();
        assert!(!grasps.is_empty(), "{gripper} on {name}: no grasp; {stats}");
        // Not every posed candidate is refused as a collision any more.
        let (posed, collided) = (
            stats["posed"].as_u64().unwrap(),
            stats["rejected"]["collision"].as_u64().unwrap(),
        );
        assert!(
            collided < posed,
            "{gripper} on {name}: {collided} of {posed}"
        );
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
            graspd::force::RESIDUAL_TOL,
        );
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

/// Closed boxes `(min, max)` in one OBJ mesh.
fn boxes(list: &[([f64; 3], [f64; 3])]) -> PreparedObject {
    let (v, f) = crate::util::object::boxes(list);
    let obj = crate::util::object::obj(&v, &f);
    load_mesh(&obj, MeshFormat::Obj, Units::M, &Limits::default(), "boxes").unwrap()
}

#[test]
fn a_closing_pad_stops_on_the_first_bump_it_meets() {
    let hand = hands::get("robotiq-2f-85").unwrap();
    let pose = Pose::from_xz(Vec3::zeros(), Vec3::x(), -Vec3::z());
    let block = ([-0.015, -0.05, -0.01], [0.015, 0.05, 0.01]);
    for (proud, stops_on_bump) in [(0.003, true), (0.0015, false)] {
        // A bump on the +x face, inside finger 1's pad but off its centre line.
        let bump = ([0.015, 0.005, -0.004], [0.015 + proud, 0.009, 0.004]);
        let obj = boxes(&[block, bump]);
        let closed = close_jaw(
            &hand,
            &obj,
            &pose,
            0.01,
            &graspd::hand::close::PadRules::default(),
            &free_space(),
        )
        .unwrap();
        let [a, b] = closed.contacts;
        assert!((a.position.x + 0.015).abs() < 1e-9 && a.position.y.abs() < 1e-9);
        if stops_on_bump {
            // 3 mm proud: more than the pad conforms, so the pad rests on the bump.
            assert!((b.position.x - 0.018).abs() < 1e-6, "{}", b.position);
            assert!((0.005 - 1e-6..=0.009 + 1e-6).contains(&b.position.y));
            assert!((closed.width - 0.033).abs() < 1e-6, "{}", closed.width);
        } else {
            // 1.5 mm proud: the pad conforms over it and reaches its centre line.
            assert!((b.position.x - 0.015).abs() < 1e-9 && b.position.y.abs() < 1e-9);
            assert!((closed.width - 0.03).abs() < 1e-9);
        }
    }
}
