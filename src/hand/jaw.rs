//! Parallel jaw: an antipodal contact pair becomes a TCP pose `T_obj_tcp`, an opening
//! width and the approach/retreat motions, checked against the object and keep-outs.
//!
//! Geometry: the TCP origin is the pair's midpoint, +X is the closing direction
//! (finger 0 closes on `a` from -X, finger 1 on `b` from +X): along the pair by
//! default, or given by the caller (the search passes the bisector of the contacts'
//! inward normals, so flat pads lie flat on the faces they grip even when the pair is
//! not exactly across them); the opening is the pair's extent along X, and the
//! approach +Z is one of `k` directions perpendicular to X, evenly spaced around X
//! starting from the one nearest a caller's `hint`. Each contact must lie on its pad
//! (within half the finger width across and half the pad length along the approach). Everything is built
//! from the inputs alone, so moving the object, the contacts and the hint by a rigid
//! motion `T` moves every candidate pose by exactly `T`.

use super::close::MIN_PAD_OVERLAP;
use super::collision::{
    PAD_COMPLIANCE, Rejection, box_meets_mesh, check_boxes, check_keep_out, jaw_boxes,
    jaw_boxes_swept, jaw_finger_cores,
};
use super::description::{HandDescription, HandKind};
use super::patch::Patch;
use super::pose::{GripperTranslation, Motions, Pose, perpendicular};
use super::surroundings::Surroundings;
use crate::force::Vec3;
use crate::object::PreparedObject;
use nalgebra::{Unit, UnitQuaternion};

/// Options of [`plan_jaw`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JawOptions {
    /// How many approach directions around the closing axis to try (`>= 1`).
    pub approach_samples: usize,
    /// How far outside the contacts the finger boxes start (m): pads touch and conform
    /// to the object, so only interpenetration deeper than this counts (default
    /// [`PAD_COMPLIANCE`]).
    pub pad_gap: f64,
    /// Approach and retreat distances.
    pub motions: Motions,
    /// Pre-grasp clearance per side (m): the jaw opens to `width + 2 * clearance`
    /// (at most `max_aperture`) before closing, and the finger boxes cover that stroke.
    /// `None`: only the fingers at the grasp are checked.
    pub open_clearance: Option<f64>,
    /// Only approaches inside this cone are taken (object frame).
    pub approach_cone: Option<ApproachCone>,
    /// The least share of each pad over the object when the jaw closes
    /// ([`MIN_PAD_OVERLAP`] by default).
    pub min_pad_overlap: f64,
}

/// A cone of allowed approach directions (the TCP's +Z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachCone {
    /// Unit axis (object frame).
    pub axis: Vec3,
    /// Half-angle (degrees).
    pub half_angle_deg: f64,
}

impl ApproachCone {
    /// Whether unit `approach` lies inside the cone (its boundary included).
    pub fn contains(&self, approach: &Vec3) -> bool {
        let axis = self.axis.normalize();
        approach.dot(&axis) >= self.half_angle_deg.to_radians().cos() - 1e-12
    }
}

impl Default for JawOptions {
    fn default() -> Self {
        JawOptions {
            // 30 degree steps: coarse enough to be cheap, fine enough to find a gap
            // between a mug's handle and its body.
            approach_samples: 12,
            pad_gap: PAD_COMPLIANCE,
            motions: Motions::default(),
            // 10 mm a side: room for pad compliance and pose error, as grippers open a
            // little wider than the object before closing.
            open_clearance: Some(0.01),
            approach_cone: None,
            min_pad_overlap: MIN_PAD_OVERLAP,
        }
    }
}

/// A planned parallel-jaw grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JawGrasp {
    /// `T_obj_tcp`.
    pub pose: Pose,
    /// Opening between the pads at the grasp (m): the contact distance.
    pub width: f64,
    /// Opening at the pre-grasp (m): `width` plus the clearance, at most `max_aperture`.
    pub open_width: f64,
    /// Which of the approach samples was taken (0: nearest the hint).
    pub approach_index: usize,
    /// The pre-grasp approach (along +Z of the TCP).
    pub pre_grasp_approach: GripperTranslation,
    /// The post-grasp retreat (along -Z of the TCP).
    pub post_grasp_retreat: GripperTranslation,
    /// Each pad's contact patch, once the jaw has been closed at the pose (the search
    /// settles its candidates so); `None` before.
    pub patches: [Option<Patch>; 2],
}

/// The candidate TCP poses for contacts `a`, `b`, in order of preference: sample `j`
/// is the approach turned by `2 pi j' / k` about X from the direction nearest `hint`,
/// with `j'` = 0, +1, -1, +2, -2, ... (nearest the hint first). `None` if the contacts
/// coincide or are not finite.
pub fn jaw_poses(a: &Vec3, b: &Vec3, hint: &Vec3, k: usize) -> Option<Vec<Pose>> {
    jaw_poses_closing(a, b, &(b - a), hint, k)
}

/// As [`jaw_poses`], with +X along `closing` (which must point from `a`'s side to
/// `b`'s: `(b - a) . closing > 0`).
pub fn jaw_poses_closing(
    a: &Vec3,
    b: &Vec3,
    closing: &Vec3,
    hint: &Vec3,
    k: usize,
) -> Option<Vec<Pose>> {
    let len = closing.norm();
    let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
    if !(finite(a) && finite(b) && finite(hint) && len.is_finite() && len > 1e-12) {
        return None;
    }
    let x = closing / len;
    if (b - a).dot(&x) <= 1e-12 {
        return None;
    }
    let centre = (a + b) / 2.0;
    let z0 = perpendicular(&x, hint);
    let k = k.max(1);
    let axis = Unit::new_unchecked(x);
    Some(
        (0..k)
            .map(|j| {
                // 0, +1, -1, +2, -2, ...: alternate sides so the nearest ones come first.
                let step = j.div_ceil(2) as f64 * if j % 2 == 1 { 1.0 } else { -1.0 };
                let angle = std::f64::consts::TAU * step / k as f64;
                let z = UnitQuaternion::from_axis_angle(&axis, angle) * z0;
                // Right-handed: X x Y = Z, so Y = Z x X.
                Pose::from_xz(centre, x, z)
            })
            .collect(),
    )
}

/// Plans a parallel-jaw grasp on contacts `a`, `b` (object frame): refused with
/// `aperture` if their distance is outside the hand's aperture, else the first
/// candidate of [`jaw_poses`] inside the approach cone whose hand boxes (swept over the
/// closing stroke) are collision-free; when none is, `approach` if no candidate lay in
/// the cone, else `collision` if any candidate hit the object, else `keep_out`.
/// Pass the cone's axis as `hint` to try the directions nearest it first.
pub fn plan_jaw(
    desc: &HandDescription,
    object: &PreparedObject,
    a: &Vec3,
    b: &Vec3,
    hint: &Vec3,
    world: &Surroundings<'_>,
    options: &JawOptions,
) -> Result<JawGrasp, Rejection> {
    plan_jaw_closing(desc, object, a, b, &(b - a), hint, world, options)
}

/// As [`plan_jaw`], closing along `closing` instead of along the pair (see the module
/// documentation); approaches that leave a contact off its pad are skipped, and when
/// every one does the refusal is `workspace`.
#[allow(clippy::too_many_arguments)]
pub fn plan_jaw_closing(
    desc: &HandDescription,
    object: &PreparedObject,
    a: &Vec3,
    b: &Vec3,
    closing: &Vec3,
    hint: &Vec3,
    world: &Surroundings<'_>,
    options: &JawOptions,
) -> Result<JawGrasp, Rejection> {
    if desc.kind != HandKind::ParallelJaw {
        return Err(Rejection::Fingers { contacts: 2 });
    }
    let along = closing.norm();
    if !(along.is_finite() && along > 0.0) {
        return Err(Rejection::Degenerate);
    }
    let width = (b - a).dot(closing) / along;
    if !width.is_finite() {
        return Err(Rejection::Degenerate);
    }
    if width > desc.max_aperture || width < desc.min_aperture {
        return Err(Rejection::Aperture { width });
    }
    let poses = jaw_poses_closing(a, b, closing, hint, options.approach_samples)
        .ok_or(Rejection::Degenerate)?;
    // Contacts within the pad rectangle (a hair of slack for round-off).
    let (half_w, half_l) = (desc.finger_width / 2.0 + 1e-9, desc.pad_length / 2.0 + 1e-9);
    let on_pads = |pose: &Pose| {
        [a, b].iter().all(|p| {
            let q = pose.to_local(p);
            q.y.abs() <= half_w && q.z.abs() <= half_l
        })
    };
    let mut off_pad = false;
    let open = match options.open_clearance {
        Some(c) if c.is_finite() && c > 0.0 => (width + 2.0 * c).min(desc.max_aperture),
        _ => width,
    };
    // A finger whose every stroke meets the object refuses every approach: found with
    // one test, not one an approach (most of the pairs a search poses on a scan end so).
    let always_hits = (poses.len() > 1)
        .then(|| {
            jaw_finger_cores(desc, &poses[0], width, open, options.pad_gap)
                .into_iter()
                .flatten()
                .find(|core| box_meets_mesh(object, core))
                .map(|core| core.part)
        })
        .flatten();
    let mut worst: Option<Rejection> = None;
    for (approach_index, pose) in poses.into_iter().enumerate() {
        if let Some(cone) = &options.approach_cone
            && !cone.contains(&pose.approach())
        {
            continue;
        }
        if !on_pads(&pose) {
            off_pad = true;
            continue;
        }
        let boxes = jaw_boxes_swept(desc, &pose, width, open, options.pad_gap);
        let closed = jaw_boxes(desc, &pose, width, options.pad_gap);
        let checked = match always_hits {
            Some(part) => {
                check_keep_out(&boxes, world.keep_out).and(Err(Rejection::Collision { part }))
            }
            None => check_boxes(object, &boxes, world.keep_out)
                .and_then(|()| world.clear(object, &boxes, &closed)),
        };
        match checked {
            Ok(()) => {
                return Ok(JawGrasp {
                    pose,
                    width,
                    open_width: open,
                    approach_index,
                    pre_grasp_approach: options.motions.pre_grasp_approach(),
                    post_grasp_retreat: options.motions.post_grasp_retreat(),
                    patches: [None, None],
                });
            }
            Err(r) => {
                // The approach that got furthest tells most: a scene's refusal (that
                // pose missed the object), then a collision with the object, then a
                // keep-out.
                let rank = |r: &Option<Rejection>| match r {
                    Some(r) if r.obstacle().is_some() => 2,
                    Some(Rejection::Collision { .. }) => 1,
                    _ => 0,
                };
                if rank(&Some(r)) > rank(&worst) || worst.is_none() {
                    worst = Some(r);
                }
            }
        }
    }
    Err(worst.unwrap_or(if off_pad {
        Rejection::Workspace
    } else {
        Rejection::Approach
    }))
}
