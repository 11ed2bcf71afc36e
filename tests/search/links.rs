//! A multi-finger hand checked with its URDF's links: the Allegro hand as Drake ships it
//! (`tests/fixtures/models/allegro_drake`, box links and sphere fingertips), given with
//! its URDF and no workspaces.
//!
//! - The finger chains' forward kinematics against the URDF's numbers composed here.
//! - Inverse kinematics: random joint values within the limits, their fingertip, solved
//!   back to joint values that reach it (checked by forward kinematics again).
//! - Searches: every returned grasp's joint values are within the limits and put each
//!   fingertip on its contact, by a forward kinematics of this file's own (urdf-rs and
//!   nalgebra, not the service's chains); the proximal links rebuilt from those values
//!   clear the object, and every link clears a scene's obstacles (parry3d, `scene_check`).

use super::scene_check::{self as check, Solid, v3};
use super::scenes::bench;
use graspd::force::Vec3;
use graspd::hand::HandDescription;
use graspd::hand::ik::{IK_TOLERANCE, reach};
use graspd::hand::links::FingerLinks;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::RngExt;
use rand::SeedableRng;
use serde_json::{Value, json};
use std::collections::HashMap;

const ALLEGRO: &str =
    include_str!("../fixtures/models/allegro_drake/allegro_hand_description_right.urdf");

/// graspd's palm frame on the Allegro's palm link: +Z the palm normal (the side the
/// fingers curl to, the palm link's +X), +X along the fingers (its +Z), the origin on
/// the palm's face (its collision box's front, x = 11.1 mm) half way up the palm.
const PALM_FRAME: &str = r#"<link name="graspd_palm"/>
  <joint name="graspd_palm_joint" type="fixed">
    <parent link="palm_link"/><child link="graspd_palm"/>
    <origin xyz="0.0111 0 -0.0475" rpy="3.141592653589793 -1.5707963267948966 0"/>
  </joint>
</robot>"#;

const TIPS: [&str; 4] = ["link_3_tip", "link_7_tip", "link_11_tip", "link_15_tip"];

fn urdf() -> String {
    ALLEGRO.replace("</robot>", PALM_FRAME)
}

/// The Allegro from its URDF: the palm box from the palm link's collision box, the
/// fingertips' 12 mm spheres as `tip_radius`.
fn description() -> Value {
    let finger = |name: &str, n: [f64; 3]| json!({"name": name, "pad_normal": n});
    json!({
        "name": "allegro-urdf", "type": "multi_finger",
        "min_aperture": 0.0, "max_aperture": 0.2,
        "finger_width": 0.0275, "finger_depth": 0.13, "finger_thickness": 0.0196,
        "pad_length": 0.03, "palm": {"x": 0.095, "y": 0.113, "z": 0.0408},
        "max_force": 10.0, "mu": 0.8,
        "fingertips": {"count": 4, "tip_radius": 0.012, "pad_cone_deg": 90.0, "fingers": [
            finger("index", [-1.0, 0.0, -1.0]), finger("middle", [-1.0, 0.0, -1.0]),
            finger("ring", [-1.0, 0.0, -1.0]), finger("thumb", [1.0, 0.0, -1.0])]},
        "urdf": {"xml": urdf(), "base_link": "hand_root", "tcp_link": "graspd_palm",
                 "fingertip_links": TIPS}
    })
}

fn hand() -> HandDescription {
    HandDescription::from_json(description().to_string().as_bytes()).unwrap()
}

/// The URDF's joints by child link, for the forward kinematics of this file, and its
/// links.
struct Robot {
    joints: HashMap<String, urdf_rs::Joint>,
    links: Vec<urdf_rs::Link>,
}

impl Robot {
    fn new() -> Robot {
        let robot = urdf_rs::read_from_string(&urdf()).unwrap();
        let joints = robot
            .joints
            .into_iter()
            .map(|j| (j.child.link.clone(), j))
            .collect();
        Robot {
            joints,
            links: robot.links,
        }
    }

    /// `T_palmlink_link` at joint values `q` (by name; others 0).
    fn in_palm_link(&self, link: &str, q: &HashMap<String, f64>) -> Isometry3<f64> {
        let mut t = Isometry3::identity();
        let mut at = link.to_owned();
        while at != "palm_link" {
            let j = &self.joints[&at];
            let ([x, y, z], [r, p, w]) = (j.origin.xyz.0, j.origin.rpy.0);
            let origin = Isometry3::from_parts(
                Translation3::new(x, y, z),
                UnitQuaternion::from_euler_angles(r, p, w),
            );
            let axis = nalgebra::Unit::new_normalize(Vector3::from(j.axis.xyz.0));
            let v = q.get(&j.name).copied().unwrap_or(0.0);
            let motion = match j.joint_type {
                urdf_rs::JointType::Revolute => Isometry3::rotation(axis.into_inner() * v),
                _ => Isometry3::identity(),
            };
            t = origin * motion * t;
            at = j.parent.link.clone();
        }
        t
    }

    /// `T_palm_link`: in graspd's palm frame.
    fn in_palm(&self, link: &str, q: &HashMap<String, f64>) -> Isometry3<f64> {
        self.in_palm_link("graspd_palm", q).inverse() * self.in_palm_link(link, q)
    }

    fn limits(&self, joint: &str) -> (f64, f64) {
        let j = self.joints.values().find(|j| j.name == joint).unwrap();
        (j.limit.lower, j.limit.upper)
    }
}

/// Half extents and pose (palm frame) of the `<box>` collisions of the links of one
/// finger, from the palm out, at `q`; `proximal` stops before the finger's last moving
/// joint's link (the distal one, which presses at the contact).
fn link_boxes(
    robot: &Robot,
    tip: &str,
    q: &HashMap<String, f64>,
    proximal: bool,
) -> Vec<(Isometry3<f64>, Vec3)> {
    let mut chain = Vec::new();
    let mut at = tip.to_owned();
    while at != "palm_link" {
        chain.push(at.clone());
        at = robot.joints[&at].parent.link.clone();
    }
    // tip, distal, ... : the distal link is the one under the tip's fixed joint.
    let skip = if proximal { 2 } else { 0 };
    let mut out = Vec::new();
    for name in chain.iter().skip(skip) {
        let link = robot.links.iter().find(|l| &l.name == name).unwrap();
        for c in &link.collision {
            let half = match &c.geometry {
                urdf_rs::Geometry::Box { size } => Vec3::from(size.0) / 2.0,
                urdf_rs::Geometry::Sphere { radius } => Vec3::repeat(*radius),
                _ => continue,
            };
            let [x, y, z] = c.origin.xyz.0;
            out.push((
                robot.in_palm(name, q) * Isometry3::translation(x, y, z),
                half,
            ));
        }
    }
    out
}

fn values(tip: &Value, key: &str) -> HashMap<String, f64> {
    let j = &tip["joints"];
    j["names"]
        .as_array()
        .unwrap()
        .iter()
        .zip(j[key].as_array().unwrap())
        .map(|(n, v)| (n.as_str().unwrap().to_owned(), v.as_f64().unwrap()))
        .collect()
}

#[test]
fn the_chains_forward_kinematics_is_the_urdfs_origins_composed() {
    let links = FingerLinks::of(&hand()).unwrap().unwrap();
    assert_eq!(links.fingers.len(), 4);
    assert_eq!(
        links.fingers[0].names,
        ["joint_0", "joint_1", "joint_2", "joint_3"]
    );
    // The index finger straight: joint_0 at (0, 43.5, -1.542) mm turned -5 degrees about
    // x, then 16.4 + 54 + 38.4 + 26.7 mm along its z.
    let (a, l) = (0.08726646255_f64, 0.0164 + 0.054 + 0.0384 + 0.0267);
    let old = Vec3::new(0.0, 0.0435 + l * a.sin(), -0.001542 + l * a.cos());
    // The palm frame: x = old z (from 47.5 mm down the palm), y = -old y, z = old x - 11.1 mm.
    let want = Vec3::new(old.z + 0.0475, -old.y, old.x - 0.0111);
    let got = links.fingers[0].tip(&[0.0; 4]);
    assert!((got - want).norm() < 1e-9, "{got} vs {want}");
    // And bent: this file's own kinematics agrees at random joint values.
    let robot = Robot::new();
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    for (f, chain) in links.fingers.iter().enumerate() {
        for _ in 0..50 {
            let q: Vec<f64> = chain
                .names
                .iter()
                .map(|n| {
                    let (lo, hi) = robot.limits(n);
                    rng.random_range(lo..=hi)
                })
                .collect();
            let by_name = chain.names.iter().cloned().zip(q.iter().copied()).collect();
            let want = robot.in_palm(TIPS[f], &by_name).translation.vector;
            assert!((chain.tip(&q) - want).norm() < 1e-9, "finger {f} at {q:?}");
        }
    }
}

#[test]
fn inverse_kinematics_reaches_what_forward_kinematics_gives_within_the_limits() {
    let links = FingerLinks::of(&hand()).unwrap().unwrap();
    let robot = Robot::new();
    let mut rng = rand::rngs::StdRng::seed_from_u64(11);
    let (mut tried, mut reached) = (0, 0);
    for chain in &links.fingers {
        let limits: Vec<(f64, f64)> = chain.names.iter().map(|n| robot.limits(n)).collect();
        for _ in 0..100 {
            let q: Vec<f64> = limits
                .iter()
                .map(|&(lo, hi)| rng.random_range(lo..=hi))
                .collect();
            let target = chain.tip(&q);
            let r = reach(chain, &target, None);
            tried += 1;
            for (v, &(lo, hi)) in r.q.iter().zip(&limits) {
                assert!(
                    *v >= lo - 1e-12 && *v <= hi + 1e-12,
                    "{v} outside [{lo}, {hi}]"
                );
            }
            // The miss it reports is the distance forward kinematics gives.
            assert!(((chain.tip(&r.q) - target).norm() - r.miss).abs() < 1e-12);
            if r.miss <= IK_TOLERANCE {
                reached += 1;
            }
        }
        // Beyond the finger's length: not reached, and said so.
        let far = reach(chain, &Vec3::new(0.5, 0.0, 0.5), None);
        assert!(!far.reached() && far.miss > 0.3, "{far:?}");
    }
    // Every reachable target is found from the seeds but for rare local minima at the
    // limits; measured: all 400.
    assert!(reached * 100 >= tried * 99, "{reached} of {tried}");
}

/// A search with the URDF Allegro, as JSON.
fn search(object: &str, extra: impl FnOnce(&mut Value)) -> Value {
    let mut req = json!({
        "object": object,
        "load": {"mass": 0.05},
        "hand": {"gripper": description(), "mu": 0.8, "fingers": 3},
        "search": {"candidates": 3000, "seed": 5, "top_k": 5}
    });
    extra(&mut req);
    bench().search(&req)
}

/// The palm pose of a grasp (planning frame).
fn palm_of(g: &Value) -> Isometry3<f64> {
    check::iso(Some(&g["pose"]))
}

#[test]
fn every_fingertip_is_on_its_contact_and_the_proximal_links_clear_the_object() {
    let robot = Robot::new();
    for object in ["builtin:ball-40mm", "builtin:can"] {
        let answer = search(object, |_| {});
        let grasps = answer["grasps"].as_array().unwrap();
        assert!(!grasps.is_empty(), "{object}: {}", answer["hint"]);
        let prepared = graspd::object::builtin::get(object.trim_start_matches("builtin:")).unwrap();
        for g in grasps {
            let palm = palm_of(g);
            for tip in g["fingertips"].as_array().unwrap() {
                let f = tip["finger"].as_u64().unwrap() as usize;
                let contact = &g["contacts"][tip["contact"].as_u64().unwrap() as usize];
                let q = values(tip, "grasp");
                for (name, v) in &q {
                    let (lo, hi) = robot.limits(name);
                    assert!(*v >= lo - 1e-12 && *v <= hi + 1e-12, "{name} = {v}");
                }
                // The tip sphere's centre: 12 mm out from the contact along its normal.
                let want = palm.inverse()
                    * nalgebra::Point3::from(v3(&tip["position"]) + v3(&contact["normal"]) * 0.012);
                let got = robot.in_palm(TIPS[f], &q).translation.vector;
                assert!(
                    (got - want.coords).norm() <= IK_TOLERANCE + 1e-9,
                    "{object} finger {f}: tip {got} for {want}"
                );
                for (at, half) in link_boxes(&robot, TIPS[f], &q, true) {
                    let solid = Solid::Mesh(Isometry3::identity(), prepared.clone());
                    let gap = check::gap(&solid, &(palm * at), &half);
                    assert!(
                        gap > 0.0,
                        "{object} finger {f}: a proximal link meets the object"
                    );
                }
            }
        }
    }
}

#[test]
fn every_link_clears_a_table_and_a_wall_over_the_approach_and_the_retreat() {
    let robot = Robot::new();
    // The can standing on a table, a wall 30 mm from its side.
    let (lo, hi) = graspd::object::builtin::get("can").unwrap().aabb();
    let scene = json!({"obstacles": [
        {"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, 0]}},
        {"name": "wall", "box": {"size": [0.02, 0.3, 0.3]},
         "pose": {"position": [hi.x + 0.04, 0.0, 0.15], "quaternion": [0, 0, 0, 1]}}]});
    let pose = json!({"position": [0.0, 0.0, 0.0005 - lo.z], "quaternion": [0, 0, 0, 1], "frame_id": "world"});
    let answer = search("builtin:can", |r| {
        r["scene"] = scene.clone();
        r["object_pose"] = pose.clone();
    });
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{}", answer["hint"]);
    let rejected = &answer["stats"]["rejected"];
    let refused: u64 = ["scene_collision", "approach_blocked", "retreat_blocked"]
        .iter()
        .map(|k| rejected[*k].as_u64().unwrap())
        .sum();
    assert!(refused > 0, "the scene refused nothing: {rejected}");
    // Round trip: each grasp passes the pose check in the same scene, with the same
    // joint values for each contact's finger. The contacts go back in the planning frame,
    // where the fingertips' positions are (an answer's contacts are in the object's).
    let poses: Vec<Value> = grasps
        .iter()
        .map(|g| {
            let mut tips = g["fingertips"].as_array().unwrap().clone();
            tips.sort_by_key(|t| t["contact"].as_u64());
            let mut p = g["pose"].clone();
            p["contacts"] = tips.iter().map(|t| t["position"].clone()).collect();
            p
        })
        .collect();
    let checked = bench().check_poses(&json!({
        "object": "builtin:can", "object_pose": pose, "hand": description(), "mu": 0.8,
        "load": {"mass": 0.05}, "scene": scene, "poses": poses
    }));
    for (r, g) in checked["results"].as_array().unwrap().iter().zip(grasps) {
        assert_eq!(r["status"], "ok", "{r}");
        for (k, c) in r["contacts"].as_array().unwrap().iter().enumerate() {
            let tip = g["fingertips"]
                .as_array()
                .unwrap()
                .iter()
                .find(|t| t["contact"] == k)
                .unwrap();
            assert_eq!(c["finger"], tip["finger"]);
            for key in ["grasp", "open"] {
                let (a, b) = (values(tip, key), values(c, key));
                for (name, v) in &a {
                    assert!((v - b[name]).abs() < 1e-6, "{name}: {v} vs {}", b[name]);
                }
            }
        }
    }
    let solids = check::solids(&scene, &Default::default());
    for (i, g) in grasps.iter().enumerate() {
        let palm = palm_of(g);
        let motion = |m: &Value| (v3(&m["direction"]), m["desired_distance"].as_f64().unwrap());
        let (approach, a_len) = motion(&g["pre_grasp_approach"]);
        let (retreat, r_len) = motion(&g["post_grasp_retreat"]);
        for tip in g["fingertips"].as_array().unwrap() {
            let f = tip["finger"].as_u64().unwrap() as usize;
            for (phase, key, dir, len) in [
                ("approach", "open", -approach, a_len),
                ("retreat", "grasp", retreat, r_len),
            ] {
                let q = values(tip, key);
                for (at, half) in link_boxes(&robot, TIPS[f], &q, false) {
                    let steps = (len / check::STEP).ceil() as usize;
                    for k in 0..=steps {
                        let moved = Isometry3::translation(
                            dir.x * len * k as f64 / steps as f64,
                            dir.y * len * k as f64 / steps as f64,
                            dir.z * len * k as f64 / steps as f64,
                        ) * palm
                            * at;
                        for (name, solid) in &solids {
                            let gap = check::gap(solid, &moved, &half);
                            assert!(
                                gap >= 0.005 - 1e-9,
                                "grasp {i} finger {f} {phase} step {k}: a link {gap} m from {name}"
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn a_keep_out_holds_every_link_out_at_the_grasp_and_the_opening() {
    let robot = Robot::new();
    // The can's floor as a keep-out: nothing of the hand below its bottom face.
    let (lo, _) = graspd::object::builtin::get("can").unwrap().aabb();
    let answer = search("builtin:can", |r| {
        r["hand"]["keep_out"] = json!([{"normal": [0, 0, 1], "point": [0, 0, lo.z]}]);
    });
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{}", answer["hint"]);
    for (i, g) in grasps.iter().enumerate() {
        let palm = palm_of(g);
        for tip in g["fingertips"].as_array().unwrap() {
            let f = tip["finger"].as_u64().unwrap() as usize;
            for key in ["grasp", "open"] {
                for (at, half) in link_boxes(&robot, TIPS[f], &values(tip, key), false) {
                    for k in 0..8 {
                        let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
                        let corner = palm
                            * at
                            * nalgebra::Point3::new(s(0) * half.x, s(1) * half.y, s(2) * half.z);
                        assert!(
                            corner.z >= lo.z - 1e-9,
                            "grasp {i} finger {f} ({key}): a link corner at z {}",
                            corner.z
                        );
                    }
                }
            }
        }
    }
}
