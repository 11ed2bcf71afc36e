//! Multi-finger hand: a contact set becomes a palm pose and fingertip targets in the
//! palm frame, accepted only when every contact lies in its finger's workspace with its
//! pad pushing into the surface, and the palm clears the object and the keep-outs.
//!
//! Search, all of it deterministic and built from the inputs alone (so a rigid motion
//! of the object, contacts, centre and hint moves the palm pose by exactly that motion):
//! 1. Palm axis candidates (+Z, towards the object): against the outward direction from
//!    the object's `centre` through the contact centroid; the normal of the contacts'
//!    best-fit plane, first the sense nearer `hint`, then the other; `hint` itself.
//! 2. For each axis, `azimuth_samples` turns about it, measured from contact 0.
//! 3. For each turn, every assignment of contacts to fingers (all permutations up to 4
//!    fingers; in order beyond). The palm offset is then solved exactly: each workspace
//!    bounds the offset along Z (and along X and Y for box workspaces) by an interval;
//!    the offset is the middle of their intersection (in-plane: the point nearest the
//!    axis through the centroid when an annulus is involved).

use super::collision::{Rejection, check_boxes, palm_box};
use super::description::{Finger, Fingertips, HandDescription, HandKind, PadNormal, Workspace};
use super::fingers::{FingerJoints, FingertipTarget, pose_fingers};
use super::links::FingerLinks;
use super::patch::Patch;
use super::pose::Pose;
use super::surroundings::Surroundings;
use crate::force::Vec3;
use crate::object::{PreparedObject, SurfacePoint};
use nalgebra::{Matrix3, SymmetricEigen, Unit, UnitQuaternion};

/// Options of [`plan_palm`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PalmOptions<'a> {
    /// Turns about each palm-axis candidate (`>= 1`).
    pub azimuth_samples: usize,
    /// The fingers' links from the hand's URDF ([`FingerLinks::of`]); `None`: each
    /// finger is a box from the palm to its tip ([`super::fingers`]).
    pub links: Option<&'a FingerLinks>,
}

impl Default for PalmOptions<'_> {
    fn default() -> Self {
        // 10 degree steps.
        PalmOptions {
            azimuth_samples: 36,
            links: None,
        }
    }
}

/// A planned multi-finger grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct PalmGrasp {
    /// `T_obj_palm`.
    pub pose: Pose,
    /// One target per contact, in contact order.
    pub targets: Vec<FingertipTarget>,
    /// Largest distance between two contacts (m).
    pub span: f64,
    /// Each contact's fingertip patch, in contact order ([`super::tip::tip_patches`]:
    /// `None` for tips without a `tip_radius`), filled by the caller that holds the
    /// overlap rule; empty until then.
    pub patches: Vec<Option<Patch>>,
    /// Each target's joint values, in target order, when the hand has finger links
    /// (empty without).
    pub joints: Vec<FingerJoints>,
}

/// Whether palm-frame point `p` lies in workspace `w`.
pub fn in_workspace(w: &Workspace, p: &Vec3) -> bool {
    const EPS: f64 = 1e-9;
    match *w {
        Workspace::Box { min, max } => (0..3).all(|k| p[k] >= min[k] - EPS && p[k] <= max[k] + EPS),
        Workspace::Annulus {
            r_min,
            r_max,
            z_min,
            z_max,
            azimuth_deg,
        } => {
            let r = p.x.hypot(p.y);
            let inside =
                r >= r_min - EPS && r <= r_max + EPS && p.z >= z_min - EPS && p.z <= z_max + EPS;
            inside
                && match azimuth_deg {
                    // On the axis every azimuth is the same point.
                    Some([lo, hi]) if r > 1e-9 => {
                        let a = p.y.atan2(p.x).to_degrees();
                        (a - lo).rem_euclid(360.0) <= hi - lo + 1e-9
                    }
                    _ => true,
                }
        }
    }
}

/// Whether finger `f`'s pad, at palm-frame point `p`, pushes into a surface of outward
/// normal `n` (palm frame) within `cone_deg`. Strict: a pad sliding along the surface
/// (exactly at the cone's edge, e.g. perpendicular for 90 degrees) does not push.
pub fn pad_pushes(f: &Finger, p: &Vec3, n: &Vec3, cone_deg: f64) -> bool {
    let pad = match f.pad_normal {
        PadNormal::Fixed(v) => Vec3::new(v[0], v[1], v[2]).normalize(),
        PadNormal::Radial(_) => {
            let r = Vec3::new(-p.x, -p.y, 0.0);
            // On the palm axis "towards the axis" has no direction: refuse rather than guess.
            if r.norm() < 1e-9 {
                return false;
            }
            r.normalize()
        }
    };
    cone_deg >= 180.0 || pad.dot(&-n) > cone_deg.to_radians().cos() + 1e-9
}

/// The fingertips of a multi-finger `desc`, when it can take `contacts` contacts.
fn fingertips_for(desc: &HandDescription, contacts: usize) -> Result<&Fingertips, Rejection> {
    match (&desc.kind, &desc.fingertips) {
        (HandKind::MultiFinger, Some(t)) if contacts > 0 && contacts <= t.count => Ok(t),
        _ => Err(Rejection::Fingers { contacts }),
    }
}

/// The largest distance between two contacts, refused with `aperture` when it lies
/// outside the hand's opening range.
fn span_within_aperture(
    desc: &HandDescription,
    contacts: &[SurfacePoint],
) -> Result<f64, Rejection> {
    let span = contacts
        .iter()
        .flat_map(|a| {
            contacts
                .iter()
                .map(move |b| (a.position - b.position).norm())
        })
        .fold(0.0, f64::max);
    if span > desc.max_aperture || span < desc.min_aperture {
        return Err(Rejection::Aperture { width: span });
    }
    Ok(span)
}

/// Plans a palm pose and fingertip targets for `contacts` (object frame). `centre` is
/// the object's reference point (its centre of mass or box centre), `hint` a preferred
/// approach direction; both in the object frame.
pub fn plan_palm(
    desc: &HandDescription,
    object: &PreparedObject,
    contacts: &[SurfacePoint],
    centre: &Vec3,
    hint: &Vec3,
    world: &Surroundings<'_>,
    options: &PalmOptions,
) -> Result<PalmGrasp, Rejection> {
    let tips = fingertips_for(desc, contacts.len())?;
    let n = contacts.len();
    let finite = |v: &Vec3| v.iter().all(|x| x.is_finite());
    if !contacts
        .iter()
        .all(|c| finite(&c.position) && finite(&c.normal))
        || !finite(centre)
        || !finite(hint)
    {
        return Err(Rejection::Degenerate);
    }
    let span = span_within_aperture(desc, contacts)?;
    let c = contacts.iter().map(|p| p.position).sum::<Vec3>() / n as f64;
    let assignments = assignments(tips.count, n);
    let mut collided = None;
    for z in axis_candidates(contacts, &c, centre, hint) {
        let x0 = super::pose::perpendicular(&z, &reference(contacts, &c, &z));
        let axis = Unit::new_unchecked(z);
        for j in 0..options.azimuth_samples.max(1) {
            let turn = std::f64::consts::TAU * j as f64 / options.azimuth_samples.max(1) as f64;
            let x = UnitQuaternion::from_axis_angle(&axis, turn) * x0;
            let frame = Pose::from_xz(c, x, z);
            // Contacts relative to the centroid, in the turned frame.
            let local = in_frame(&frame, contacts);
            let q: Vec<Vec3> = local.iter().map(|(p, _)| *p).collect();
            for assign in &assignments {
                let Some(t) = solve_offset(&tips.fingers, assign, &q) else {
                    continue;
                };
                let ok = assign.iter().enumerate().all(|(i, &f)| {
                    let p = q[i] - t;
                    let finger = &tips.fingers[f];
                    in_workspace(&finger.workspace, &p)
                        && pad_pushes(finger, &p, &local[i].1, tips.pad_cone_deg)
                });
                if !ok {
                    continue;
                }
                let pose = Pose::from_xz(frame.to_parent(&t), x, z);
                let targets = targets(assign, &in_frame(&pose, contacts));
                match check_boxes(object, &[palm_box(desc, &pose)], world.keep_out).and_then(|()| {
                    pose_fingers(desc, options.links, object, &pose, &targets, world)
                }) {
                    Ok(joints) => {
                        return Ok(PalmGrasp {
                            pose,
                            targets,
                            span,
                            patches: Vec::new(),
                            joints,
                        });
                    }
                    // A scene's refusal tells more than a collision with the
                    // object: that palm pose missed the object.
                    Err(r) => {
                        if collided.is_none_or(|c: Rejection| {
                            c.obstacle().is_none() && r.obstacle().is_some()
                        }) {
                            collided = Some(r);
                        }
                    }
                }
            }
        }
    }
    Err(collided.unwrap_or(Rejection::Workspace))
}

/// Palm +Z candidates, in order of preference (see the module documentation).
fn axis_candidates(contacts: &[SurfacePoint], c: &Vec3, centre: &Vec3, hint: &Vec3) -> Vec<Vec3> {
    let mut out: Vec<Vec3> = Vec::with_capacity(4);
    let scale = contacts
        .iter()
        .map(|p| (p.position - c).norm())
        .fold(0.0, f64::max)
        .max(1e-9);
    let outward = c - centre;
    if outward.norm() > 1e-6 * scale {
        out.push(-outward.normalize());
    }
    if contacts.len() >= 3 {
        let mut cov = Matrix3::zeros();
        for p in contacts {
            let d = p.position - c;
            cov += d * d.transpose();
        }
        let e = SymmetricEigen::new(cov);
        let (mut lo, mut mid) = (0, 1);
        for k in 0..3 {
            if e.eigenvalues[k] < e.eigenvalues[lo] {
                lo = k;
            }
        }
        for k in 0..3 {
            if k != lo && (mid == lo || e.eigenvalues[k] < e.eigenvalues[mid]) {
                mid = k;
            }
        }
        // A plane is defined only when the contacts spread in two directions.
        if e.eigenvalues[mid] > 1e-12 * scale * scale
            && e.eigenvalues[mid] > 4.0 * e.eigenvalues[lo]
        {
            let v: Vec3 = e.eigenvectors.column(lo).into();
            let v = if v.dot(hint) < 0.0 { -v } else { v };
            out.push(v);
            out.push(-v);
        }
    }
    if hint.norm() > 1e-12 {
        out.push(hint.normalize());
    }
    out
}

/// The direction the azimuth turns are measured from: the first contact off the axis.
fn reference(contacts: &[SurfacePoint], c: &Vec3, z: &Vec3) -> Vec3 {
    contacts
        .iter()
        .map(|p| {
            let d = p.position - c;
            d - z * z.dot(&d)
        })
        .find(|d| d.norm() > 1e-9)
        .unwrap_or_else(|| contacts[0].normal)
}

/// Every injective map contact -> finger to try: all of them up to 4 fingers, the
/// identity beyond.
fn assignments(fingers: usize, contacts: usize) -> Vec<Vec<usize>> {
    if fingers > 4 {
        return vec![(0..contacts).collect()];
    }
    let mut out = Vec::new();
    let mut current = Vec::with_capacity(contacts);
    fn rec(fingers: usize, contacts: usize, current: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if current.len() == contacts {
            out.push(current.clone());
            return;
        }
        for f in 0..fingers {
            if !current.contains(&f) {
                current.push(f);
                rec(fingers, contacts, current, out);
                current.pop();
            }
        }
    }
    rec(fingers, contacts, &mut current, &mut out);
    out
}

/// The palm offset `t` (turned frame) with `q_i - t` in finger `assign[i]`'s workspace
/// along every separable coordinate, or `None` if those intervals do not meet.
fn solve_offset(fingers: &[Finger], assign: &[usize], q: &[Vec3]) -> Option<Vec3> {
    let mut lo = Vec3::repeat(f64::NEG_INFINITY);
    let mut hi = Vec3::repeat(f64::INFINITY);
    let mut annulus = false;
    for (i, &f) in assign.iter().enumerate() {
        let (mins, maxs) = match fingers[f].workspace {
            Workspace::Box { min, max } => (min, max),
            Workspace::Annulus { z_min, z_max, .. } => {
                annulus = true;
                (
                    [f64::NEG_INFINITY, f64::NEG_INFINITY, z_min],
                    [f64::INFINITY, f64::INFINITY, z_max],
                )
            }
        };
        for k in 0..3 {
            lo[k] = lo[k].max(q[i][k] - maxs[k]);
            hi[k] = hi[k].min(q[i][k] - mins[k]);
        }
    }
    let mut t = Vec3::zeros();
    for k in 0..3 {
        if lo[k] > hi[k] + 1e-12 {
            return None;
        }
        t[k] = if k < 2 && (annulus || !lo[k].is_finite() || !hi[k].is_finite()) {
            // max/min, not clamp: clamp panics on NaN bounds (an unvalidated description).
            0.0_f64.max(lo[k]).min(hi[k].max(lo[k]))
        } else {
            (lo[k] + hi[k]) / 2.0
        };
    }
    Some(t)
}

/// Checks a caller's palm pose `pose` (`T_obj_palm`) for `contacts` (object frame):
/// some assignment of contacts to fingers (as [`plan_palm`] tries them) puts each
/// contact in its finger's workspace with its pad pushing, the span fits the aperture
/// and the palm clears the object and the keep-outs; with finger `links`, each finger
/// reaches its contact and its links clear ([`pose_fingers`]). Assignments are tried in
/// [`plan_palm`]'s order; a refusal is the last assignment's.
pub fn palm_at(
    desc: &HandDescription,
    links: Option<&FingerLinks>,
    object: &PreparedObject,
    contacts: &[SurfacePoint],
    pose: &Pose,
    world: &Surroundings<'_>,
) -> Result<PalmGrasp, Rejection> {
    let tips = fingertips_for(desc, contacts.len())?;
    let n = contacts.len();
    if !pose.is_finite() {
        return Err(Rejection::Degenerate);
    }
    let span = span_within_aperture(desc, contacts)?;
    let local = in_frame(pose, contacts);
    let fits = |assign: &Vec<usize>| {
        assign.iter().enumerate().all(|(i, &f)| {
            let finger = &tips.fingers[f];
            in_workspace(&finger.workspace, &local[i].0)
                && pad_pushes(finger, &local[i].0, &local[i].1, tips.pad_cone_deg)
        })
    };
    check_boxes(object, &[palm_box(desc, pose)], world.keep_out)?;
    // The assignments in the planner's order: the first whose fingers reach and clear is
    // the one the search took for these contacts.
    let mut refused = Rejection::Workspace;
    for assign in assignments(tips.count, n).into_iter().filter(fits) {
        let targets = targets(&assign, &local);
        match pose_fingers(desc, links, object, pose, &targets, world) {
            Ok(joints) => {
                return Ok(PalmGrasp {
                    pose: *pose,
                    targets,
                    span,
                    patches: Vec::new(),
                    joints,
                });
            }
            Err(r) => refused = r,
        }
    }
    Err(refused)
}

/// Each contact's position and normal in the frame `frame` (`T_obj_frame`).
fn in_frame(frame: &Pose, contacts: &[SurfacePoint]) -> Vec<(Vec3, Vec3)> {
    let to_frame = frame.iso.rotation.inverse();
    contacts
        .iter()
        .map(|c| (frame.to_local(&c.position), to_frame * c.normal))
        .collect()
}

/// The fingertip targets of `assign` (the finger of each contact) for contacts given in
/// the palm frame by [`in_frame`].
fn targets(assign: &[usize], local: &[(Vec3, Vec3)]) -> Vec<FingertipTarget> {
    assign
        .iter()
        .zip(local)
        .enumerate()
        .map(|(i, (&f, &(position, normal)))| FingertipTarget {
            finger: f,
            contact: i,
            position,
            normal,
        })
        .collect()
}
