//! Closing a parallel jaw at a caller's pose: where its pads meet the object, for
//! checking grasp poses a planner proposes (`POST /v1/evaluate` with `poses`).
//!
//! Model: the pads start at the largest opening, `x = ±max_aperture / 2` on the TCP's
//! X axis, and close towards the TCP along that axis. Each pad (its whole
//! `finger_width` x `pad_length` face, not only its centre line) stops at the first
//! surface it meets. The pad conforms to the surface within its compliance of that
//! first touch; the contact is the point of it nearest the pad's centre (of a 5 x 5
//! grid of rays across the pad), else the first touch itself: on a rough scan the pad
//! rests on its highest bump.
//! Material at the start (the object is wider than the stroke there) is `aperture`; a
//! side that meets nothing leaves no contact.

use super::collision::{Rejection, check_boxes, jaw_boxes_swept, point_inside};
use super::description::{HandDescription, HandKind};
use super::patch::{Patch, pad_patch};
use super::pose::Pose;
use super::surroundings::Surroundings;
use super::sweep::{FirstTouch, PadFace};
use crate::force::Vec3;
use crate::object::{PreparedObject, SurfacePoint};

/// Where a closed jaw touches the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedJaw {
    /// Finger 0's contact (at -X) and finger 1's (at +X), object frame.
    pub contacts: [SurfacePoint; 2],
    /// Distance between the pads at the grasp (m).
    pub width: f64,
    /// Opening checked for the approach (m): `width` plus the clearance a side.
    pub open_width: f64,
    /// Each pad's contact patch (`None` when the pad closed on a point its grid of
    /// cells missed: the contact is then its first touch).
    pub patches: [Option<Patch>; 2],
}

/// How the pads meet the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PadRules {
    /// How deep a pad conforms to the surface (m): the patch is the pad's part within
    /// this of its first touch ([`PAD_COMPLIANCE`](super::collision::PAD_COMPLIANCE)).
    pub compliance: f64,
    /// The least share of each pad face that must lie over the object (0 to 1); below
    /// it the pad hangs over an edge and the grasp is refused.
    pub min_overlap: f64,
}

impl Default for PadRules {
    /// The pads' compliance and the least overlap the search and the pose check take
    /// unless told otherwise.
    fn default() -> Self {
        PadRules {
            compliance: super::collision::PAD_COMPLIANCE,
            min_overlap: MIN_PAD_OVERLAP,
        }
    }
}

/// The share of a pad that must lie over the object by default: a pad centred on a
/// face's edge has half of itself over the face.
pub const MIN_PAD_OVERLAP: f64 = 0.5;

/// Why closing found no grasp, beyond the [`Rejection`]s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CloseFailure {
    /// A refusal of the pose itself (aperture, collision, keep-out, degenerate).
    Pose(Rejection),
    /// Finger `0` or `1` closes on nothing.
    NoContact(usize),
    /// Finger `0` or `1` meets the object on a crease edge, where no normal is defined.
    OnCrease(usize),
    /// Finger `0` or `1` has less than the rules' share of its pad over the object.
    EdgeContact {
        /// The finger.
        finger: usize,
        /// The share of its pad over the object.
        overlap: f64,
    },
}

/// Closes the jaw of `desc` at `tcp` (`T_obj_tcp`) on `object`, then checks its boxes,
/// swept from `width + 2 * clearance` down to the contacts, against the object and the
/// keep-outs, then against the scene (`world`). Each contact is the centroid of its
/// pad's patch ([`pad_patch`]), and a pad with less than `pads.min_overlap` of itself
/// over the object refuses the grasp.
pub fn close_jaw(
    desc: &HandDescription,
    object: &PreparedObject,
    tcp: &Pose,
    clearance: f64,
    pads: &PadRules,
    world: &Surroundings<'_>,
) -> Result<ClosedJaw, CloseFailure> {
    let pad_gap = pads.compliance;
    if desc.kind != HandKind::ParallelJaw {
        return Err(CloseFailure::Pose(Rejection::Fingers { contacts: 2 }));
    }
    if !tcp.is_finite() {
        return Err(CloseFailure::Pose(Rejection::Degenerate));
    }
    let half = desc.max_aperture / 2.0;
    let x = tcp.closing();
    let centre = tcp.position();
    let mut hits = [None, None];
    let mut patches = [None, None];
    for (finger, sign) in [(0usize, -1.0), (1, 1.0)] {
        let start = centre + x * (sign * half);
        if point_inside(object, &start) {
            return Err(CloseFailure::Pose(Rejection::Aperture {
                width: desc.max_aperture,
            }));
        }
        let inward = x * -sign;
        let face = pad_face(desc, tcp, &start, &inward);
        let (hit, patch) = match face.first_touch(object.trimesh(), half) {
            FirstTouch::AtStart => {
                return Err(CloseFailure::Pose(Rejection::Aperture {
                    width: desc.max_aperture,
                }));
            }
            FirstTouch::At(stop, first) => {
                let patch = pad_patch(&face, object.trimesh(), stop, pad_gap);
                let on_patch = patch.and_then(|p| under(object, &face, &p, stop + pad_gap, half));
                let hit = on_patch
                    .or_else(|| resting(desc, object, tcp, &start, &inward, stop, pad_gap, half))
                    .unwrap_or_else(|| object.project(&first));
                (hit, patch)
            }
            // The sweep found nothing: trust the centre line's ray alone.
            FirstTouch::Nothing => {
                let hit = object
                    .cast_ray(&start, &inward, half)
                    .ok_or(CloseFailure::NoContact(finger))?;
                let stop = (hit.position - start).dot(&inward);
                (hit, pad_patch(&face, object.trimesh(), stop, pad_gap))
            }
        };
        if object.on_crease(&hit) {
            return Err(CloseFailure::OnCrease(finger));
        }
        hits[finger] = Some(hit);
        patches[finger] = patch;
    }
    let [Some(a), Some(b)] = hits else {
        return Err(CloseFailure::NoContact(0));
    };
    let width = (b.position - a.position).dot(&x);
    if width < desc.min_aperture {
        return Err(CloseFailure::Pose(Rejection::Aperture { width }));
    }
    let open_width = (width + 2.0 * clearance.max(0.0)).min(desc.max_aperture);
    // The pads stop where they touch, which need not be symmetric about the caller's
    // TCP: the finger boxes stand on the contacts, the palm where the TCP puts it.
    let shift = ((a.position + b.position) / 2.0 - centre).dot(&x);
    let mut on_contacts = *tcp;
    on_contacts.iso.translation.vector += x * shift;
    let [f0, f1, _] = jaw_boxes_swept(desc, &on_contacts, width, open_width, pad_gap);
    let [_, _, palm] = jaw_boxes_swept(desc, tcp, width, open_width, pad_gap);
    let open = [f0, f1, palm];
    check_boxes(object, &open, world.keep_out).map_err(CloseFailure::Pose)?;
    let [c0, c1, _] = jaw_boxes_swept(desc, &on_contacts, width, width, pad_gap);
    let [_, _, cp] = jaw_boxes_swept(desc, tcp, width, width, pad_gap);
    world
        .clear(object, &open, &[c0, c1, cp])
        .map_err(CloseFailure::Pose)?;
    // A pad over an edge, once the pose is otherwise clear: a hand in the object or a
    // scene is told first.
    for (finger, patch) in patches.iter().enumerate() {
        let overlap = patch.map_or(0.0, |p| p.overlap);
        if overlap < pads.min_overlap {
            return Err(CloseFailure::EdgeContact { finger, overlap });
        }
    }
    Ok(ClosedJaw {
        contacts: [a, b],
        width,
        open_width,
        patches,
    })
}

/// The surface point under the centroid of `patch` (the ray from the pad face there),
/// when it lies within the patch (no deeper than `limit`): the centroid of a ring-shaped
/// patch lies over its hole.
fn under(
    object: &PreparedObject,
    face: &PadFace,
    patch: &Patch,
    limit: f64,
    stroke: f64,
) -> Option<SurfacePoint> {
    let [u, v] = patch.centre;
    let from = face.centre + face.across[0] * u + face.across[1] * v;
    let hit = object.cast_ray(&from, &face.inward, stroke)?;
    ((hit.position - from).dot(&face.inward) <= limit + 1e-9).then_some(hit)
}

/// Rays across a pad face, per side, to find where it rests.
const PAD_GRID: usize = 5;

/// Of a `PAD_GRID` x `PAD_GRID` grid of rays across the pad face (centred on `start`,
/// closing along `inward`), the hit nearest the pad's centre among those within
/// `compliance` of the first touch at `stop` and off every crease; `None` if none is.
#[allow(clippy::too_many_arguments)]
fn resting(
    desc: &HandDescription,
    object: &PreparedObject,
    tcp: &Pose,
    start: &Vec3,
    inward: &Vec3,
    stop: f64,
    compliance: f64,
    stroke: f64,
) -> Option<SurfacePoint> {
    let (y, z) = (tcp.lateral(), tcp.approach());
    let step = |i: usize, size: f64| (i as f64 / (PAD_GRID - 1) as f64 - 0.5) * size;
    let mut best: Option<(f64, SurfacePoint)> = None;
    for i in 0..PAD_GRID {
        for j in 0..PAD_GRID {
            let (u, v) = (step(i, desc.finger_width), step(j, desc.pad_length));
            let Some(hit) = object.cast_ray(&(start + y * u + z * v), inward, stroke) else {
                continue;
            };
            let depth = (hit.position - start).dot(inward);
            let offset = u * u + v * v;
            if depth - stop <= compliance
                && !object.on_crease(&hit)
                && best.as_ref().is_none_or(|(o, _)| offset < *o)
            {
                best = Some((offset, hit));
            }
        }
    }
    best.map(|(_, hit)| hit)
}

/// The pad face of `desc` centred on `start`, facing `inward`, oriented as `tcp`.
fn pad_face(desc: &HandDescription, tcp: &Pose, start: &Vec3, inward: &Vec3) -> PadFace {
    PadFace {
        centre: *start,
        inward: *inward,
        across: [tcp.lateral(), tcp.approach()],
        half: [desc.finger_width / 2.0, desc.pad_length / 2.0],
        thickness: desc.finger_thickness.max(1e-4),
    }
}
