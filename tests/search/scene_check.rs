//! The independent side of the scene tests: the obstacles rebuilt as parry3d shapes from
//! the scene's JSON, a parallel jaw rebuilt from its hand description
//! (`util::hand::jaw_boxes_local`, not the search's collision objects), the approach and
//! retreat sampled every 5 mm, and a virtual depth camera that ray-casts the scene.

use graspd::force::Vec3;
use graspd::hand::{HandDescription, JawOptions};
use graspd::object::PreparedObject;
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};
use parry3d_f64::math::{Pose as PPose, Rotation as PRot, Vector as PVec};
use parry3d_f64::query::{self, PointQuery, Ray, RayCast};
use parry3d_f64::shape::{Ball, Cuboid, Cylinder, Shape};
use serde_json::Value;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Motions are sampled this often (m).
pub const STEP: f64 = 0.005;

pub use crate::util::object::scan;

pub fn v3(v: &Value) -> Vec3 {
    Vec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

/// `{position, quaternion}` (either may be missing: the identity's) as an isometry.
pub fn iso(pose: Option<&Value>) -> Isometry3<f64> {
    let Some(p) = pose.filter(|p| !p.is_null()) else {
        return Isometry3::identity();
    };
    let t = p.get("position").map_or(Vec3::zeros(), v3);
    let q = match p.get("quaternion") {
        Some(q) => {
            let c: Vec<f64> = q
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            UnitQuaternion::from_quaternion(Quaternion::new(c[3], c[0], c[1], c[2]))
        }
        None => UnitQuaternion::identity(),
    };
    Isometry3::from_parts(Translation3::from(t), q)
}

fn ppose(iso: &Isometry3<f64>) -> PPose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords;
    PPose::from_parts(
        PVec::new(t.x, t.y, t.z),
        PRot::from_xyzw(q.x, q.y, q.z, q.w),
    )
}

fn pv(v: &Vec3) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

/// One obstacle, planning frame.
pub enum Solid {
    /// Solid below the plane through `point` with outward `normal`.
    Plane { normal: Vec3, point: Vec3 },
    /// A convex parry shape at a pose.
    Convex(Isometry3<f64>, Box<dyn Shape>),
    /// A mesh at a pose.
    Mesh(Isometry3<f64>, Arc<PreparedObject>),
    /// Sensed points (raw, not voxelised).
    Points(Vec<Vec3>),
}

/// A scene's obstacles by label, rebuilt from its JSON; `objects` maps the object ids
/// the scene names to the objects themselves.
pub fn solids(
    scene: &Value,
    objects: &BTreeMap<String, Arc<PreparedObject>>,
) -> Vec<(String, Solid)> {
    let mut out = Vec::new();
    let empty = vec![];
    for (i, o) in scene["obstacles"]
        .as_array()
        .unwrap_or(&empty)
        .iter()
        .enumerate()
    {
        let label = o["name"]
            .as_str()
            .map_or(format!("obstacles/{i}"), str::to_owned);
        let pose = iso(o.get("pose"));
        let solid = if let Some(b) = o.get("box") {
            Solid::Convex(pose, Box::new(Cuboid::new(pv(&(v3(&b["size"]) / 2.0)))))
        } else if let Some(c) = o.get("cylinder") {
            // parry's cylinder runs along Y; a scene's along Z.
            let turn = Isometry3::rotation(Vec3::x() * std::f64::consts::FRAC_PI_2);
            let (r, h) = (c["radius"].as_f64().unwrap(), c["height"].as_f64().unwrap());
            Solid::Convex(pose * turn, Box::new(Cylinder::new(h / 2.0, r)))
        } else if let Some(s) = o.get("sphere") {
            Solid::Convex(pose, Box::new(Ball::new(s["radius"].as_f64().unwrap())))
        } else if let Some(p) = o.get("plane") {
            let n = pose.rotation * v3(&p["normal"]).normalize();
            let point = pose * Point3::from(p.get("point").map_or(Vec3::zeros(), v3));
            Solid::Plane {
                normal: n,
                point: point.coords,
            }
        } else if let Some(m) = o.get("mesh") {
            Solid::Mesh(pose, objects[m["object"].as_str().unwrap()].clone())
        } else {
            let pts = o["points"]["points"].as_array().unwrap();
            Solid::Points(
                pts.iter()
                    .map(|p| (pose * Point3::from(v3(p))).coords)
                    .collect(),
            )
        };
        out.push((label, solid));
    }
    for (j, c) in scene["objects"]
        .as_array()
        .unwrap_or(&empty)
        .iter()
        .enumerate()
    {
        let label = c["name"]
            .as_str()
            .map_or(format!("objects/{j}"), str::to_owned);
        out.push((
            label,
            Solid::Mesh(
                iso(c.get("pose")),
                objects[c["object"].as_str().unwrap()].clone(),
            ),
        ));
    }
    out
}

/// Inside a closed mesh by ray parity along three unrelated directions (majority).
fn inside(obj: &PreparedObject, p: &Vec3) -> bool {
    crate::util::hand::inside(obj, p)
}

/// The distance from the box (`half`, at `pose`, planning frame) to `solid` (0 when they
/// meet), or for points only those in `near` (prefiltered).
pub fn gap(solid: &Solid, pose: &Isometry3<f64>, half: &Vec3) -> f64 {
    let cuboid = Cuboid::new(pv(half));
    let at = ppose(pose);
    match solid {
        Solid::Plane { normal, point } => {
            let mut least = f64::INFINITY;
            for k in 0..8 {
                let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
                let c = pose * Point3::new(s(0) * half.x, s(1) * half.y, s(2) * half.z);
                least = least.min(normal.dot(&(c.coords - point)));
            }
            least.max(0.0)
        }
        Solid::Convex(p, shape) => {
            query::distance(&at, &cuboid, &ppose(p), shape.as_ref())
                .unwrap()
                .distance
        }
        Solid::Mesh(p, obj) => {
            // A box wholly inside the mesh meets no triangle: its centre is inside.
            let centre = p.inverse() * Point3::from(pose.translation.vector);
            if inside(obj, &centre.coords) {
                return 0.0;
            }
            query::distance(&at, &cuboid, &ppose(p), obj.trimesh())
                .unwrap()
                .distance
        }
        Solid::Points(points) => points
            .iter()
            .map(|q| cuboid.distance_to_point(&at, pv(q), true))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Whether the object (at `pose`) sinks more than `tol` into `solid`.
pub fn object_meets(
    solid: &Solid,
    object: &PreparedObject,
    pose: &Isometry3<f64>,
    tol: f64,
) -> bool {
    let (verts, _) = object.mesh();
    match solid {
        Solid::Plane { normal, point } => verts
            .iter()
            .any(|v| normal.dot(&((pose * Point3::from(*v)).coords - point)) < -tol),
        Solid::Convex(p, shape) => {
            let d = query::contact(
                &ppose(pose),
                object.trimesh(),
                &ppose(p),
                shape.as_ref(),
                0.0,
            )
            .ok()
            .flatten();
            d.is_some_and(|c| c.dist < -tol)
        }
        Solid::Mesh(p, other) => {
            // A vertex of either inside the other, by more than `tol` from its surface.
            let to_other = p.inverse() * pose;
            let sunk = |a: &PreparedObject, b: &PreparedObject, m: &Isometry3<f64>| {
                a.mesh().0.iter().step_by(7).any(|v| {
                    let q = (m * Point3::from(*v)).coords;
                    inside(b, &q)
                        && b.trimesh()
                            .distance_to_point(&PPose::IDENTITY, pv(&q), false)
                            > tol
                })
            };
            sunk(object, other, &to_other) || sunk(other, object, &to_other.inverse())
        }
        Solid::Points(points) => points.iter().any(|q| {
            let local = (pose.inverse() * Point3::from(*q)).coords;
            inside(object, &local)
                && object
                    .trimesh()
                    .distance_to_point(&PPose::IDENTITY, pv(&local), false)
                    > tol
        }),
    }
}

/// A returned jaw grasp, as the JSON of `/v1/search` gives it.
pub struct JawGrasp {
    pub tcp: Isometry3<f64>,
    pub width: f64,
    pub open: f64,
    pub approach: (Vec3, f64),
    pub retreat: (Vec3, f64),
}

impl JawGrasp {
    pub fn of(g: &Value) -> JawGrasp {
        let motion = |m: &Value| (v3(&m["direction"]), m["desired_distance"].as_f64().unwrap());
        JawGrasp {
            tcp: iso(Some(&g["pose"])),
            width: g["width"].as_f64().unwrap(),
            open: g["open_width"].as_f64().unwrap(),
            approach: motion(&g["pre_grasp_approach"]),
            retreat: motion(&g["post_grasp_retreat"]),
        }
    }
}

/// Where one check found the hand too near: what, which obstacle, how near (read
/// through `Debug` in the failure messages).
#[derive(Debug)]
#[allow(dead_code)]
pub struct Breach {
    pub phase: &'static str,
    pub offset: f64,
    pub obstacle: String,
    pub distance: f64,
}

/// The boxes `(pose, half)` of a jaw at TCP pose `tcp` closing from `open` to `width`.
fn boxes(
    d: &HandDescription,
    tcp: &Isometry3<f64>,
    width: f64,
    open: f64,
) -> Vec<(Isometry3<f64>, Vec3)> {
    let gap = JawOptions::default().pad_gap;
    crate::util::hand::jaw_boxes_local(d, width, open, gap)
        .into_iter()
        .map(|(lo, hi)| {
            (
                tcp * Isometry3::translation_from(&((lo + hi) / 2.0)),
                (hi - lo) / 2.0,
            )
        })
        .collect()
}

trait TranslationFrom {
    fn translation_from(v: &Vec3) -> Isometry3<f64>;
}
impl TranslationFrom for Isometry3<f64> {
    fn translation_from(v: &Vec3) -> Isometry3<f64> {
        Isometry3::translation(v.x, v.y, v.z)
    }
}

/// Every place where the jaw grasp `g` comes within `clearance` of an obstacle: at the
/// grasp (the fingers over their closing stroke and the palm), at every 5 mm of the
/// approach (open), and of the retreat (closed, the object held and moved along; the
/// object itself may touch but not sink in by more than `sink`). `skip` names the
/// obstacles that are the grasped object itself (a clutter entry of it).
#[allow(clippy::too_many_arguments)]
pub fn breaches(
    d: &HandDescription,
    g: &JawGrasp,
    solids: &[(String, Solid)],
    clearance: f64,
    object: &PreparedObject,
    object_pose: &Isometry3<f64>,
    skip: &[&str],
    sink: f64,
) -> Vec<Breach> {
    let mut out = Vec::new();
    let tol = 1e-6;
    let steps =
        |len: f64| (0..=((len / STEP).ceil() as usize)).map(move |k| (k as f64 * STEP).min(len));
    let mut test = |phase: &'static str, offset: f64, pieces: &[(Isometry3<f64>, Vec3)]| {
        for (label, solid) in solids {
            if skip.contains(&label.as_str()) {
                continue;
            }
            for (pose, half) in pieces {
                let d = gap(solid, pose, half);
                if d < clearance - tol {
                    out.push(Breach {
                        phase,
                        offset,
                        obstacle: label.clone(),
                        distance: d,
                    });
                    return;
                }
            }
        }
    };
    test("grasp", 0.0, &boxes(d, &g.tcp, g.width, g.open));
    for s in steps(g.approach.1) {
        let back = Isometry3::translation_from(&(-g.approach.0 * s)) * g.tcp;
        test("approach", s, &boxes(d, &back, g.open, g.open));
    }
    for s in steps(g.retreat.1) {
        let lift = Isometry3::translation_from(&(g.retreat.0 * s));
        test("retreat", s, &boxes(d, &(lift * g.tcp), g.width, g.width));
    }
    for s in steps(g.retreat.1).skip(1) {
        let lift = Isometry3::translation_from(&(g.retreat.0 * s));
        for (label, solid) in solids {
            if !skip.contains(&label.as_str())
                && object_meets(solid, object, &(lift * object_pose), sink)
            {
                out.push(Breach {
                    phase: "retreat (object)",
                    offset: s,
                    obstacle: label.clone(),
                    distance: 0.0,
                });
            }
        }
    }
    out
}

/// A pinhole camera at `eye` looking down −Z of the planning frame (image X along +X),
/// `w` × `h` pixels, focal length `f` pixels: the nearest hit of every pixel's ray among
/// `targets` (convex shapes and meshes at poses), with the index of the target it hit.
pub fn depth_camera(
    eye: &Vec3,
    w: usize,
    h: usize,
    f: f64,
    targets: &[&Solid],
) -> Vec<(Vec3, usize)> {
    let mut out = Vec::new();
    for v in 0..h {
        for u in 0..w {
            let dir = Vec3::new(
                u as f64 + 0.5 - w as f64 / 2.0,
                -(v as f64 + 0.5 - h as f64 / 2.0),
                -f,
            )
            .normalize();
            let ray = Ray::new(pv(eye), pv(&dir));
            let mut best: Option<(f64, usize)> = None;
            for (k, t) in targets.iter().enumerate() {
                let toi = match t {
                    Solid::Convex(p, s) => s.cast_ray(&ppose(p), &ray, 10.0, true),
                    Solid::Mesh(p, obj) => obj.trimesh().cast_ray(&ppose(p), &ray, 10.0, false),
                    _ => None,
                };
                if let Some(toi) = toi
                    && best.is_none_or(|(b, _)| toi < b)
                {
                    best = Some((toi, k));
                }
            }
            if let Some((toi, k)) = best {
                out.push((eye + dir * toi, k));
            }
        }
    }
    out
}

/// The hand pose of a jaw grasp in the object's frame (for the pose check's `poses`).
pub fn tcp_pose_json(g: &Value) -> Value {
    serde_json::json!({"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]})
}
