//! Collision checks of a simple hand model (finger and palm boxes) against the object's
//! mesh and keep-out half-spaces, and the reasons a pose is refused.
//!
//! The model is deliberately coarse: one box per jaw finger and one for the palm (for a
//! multi-finger hand only the palm; its articulated links are not modelled). A pad may
//! touch the object at and around its contact: the finger box starts `pad_gap`
//! ([`PAD_COMPLIANCE`] by default) outside the contact along the closing axis and extends
//! away from the object, so material the compliant pad conforms to is contact, and only
//! deeper interpenetration is a collision.

use super::description::HandDescription;
use super::pose::Pose;
use crate::force::Vec3;
use crate::object::HalfSpace;
use crate::object::PreparedObject;
use crate::object::overlap::box_hits_mesh;

/// How far the object may stand proud of a contact's pad plane, within the finger's
/// footprint, and still be pad contact rather than collision (m). A fingertip pad
/// (rubber or silicone, a few mm thick) conforms by about this much; a scanned mesh's
/// surface is rough at this scale (YCB scans: about 1 mm), and a pad tilted a few
/// degrees to the surface lifts its rim by as much over a 22 x 30 mm pad. With a
/// 0.1 mm allowance almost every grasp on a scan was refused as a collision of the pad
/// with the surface around its own contact (see `docs/search.md`).
pub const PAD_COMPLIANCE: f64 = 0.002;

/// A part of the hand model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The palm (hand body).
    Palm,
    /// Jaw finger `0` (at -X, closing towards +X) or `1` (at +X).
    Finger(usize),
}

/// Why a grasp pose was refused. [`reason`](Rejection::reason) gives the wire name, for
/// counting rejections by reason.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rejection {
    /// The opening (or, for a multi-finger hand, the largest span between contacts) is
    /// outside `[min_aperture, max_aperture]`.
    Aperture {
        /// The opening the grasp needs (m).
        width: f64,
    },
    /// A hand part interpenetrates the object.
    Collision {
        /// Which part.
        part: Part,
    },
    /// A hand part enters a keep-out half-space.
    KeepOut {
        /// Which part.
        part: Part,
        /// Index of the half-space in the list given.
        plane: usize,
    },
    /// Some contact lies outside every finger's workspace (or its pad would pull).
    Workspace,
    /// More contacts than the hand has fingers (or fewer than two for a jaw).
    Fingers {
        /// Contacts given.
        contacts: usize,
    },
    /// No approach sample lies inside the requested approach cone.
    Approach,
    /// A finger would have to push more than the hand's `max_force`.
    ForceLimit {
        /// The finger (contact index for a jaw, finger index for a multi-finger hand).
        finger: usize,
        /// The force it would need (N).
        force: f64,
    },
    /// Coincident contacts or non-finite input: no pose is defined.
    Degenerate,
    /// A hand part at its pre-grasp opening comes within the scene's clearance of an
    /// obstacle.
    Scene {
        /// Which part.
        part: Part,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
    /// The straight approach brings a hand part within the clearance of an obstacle.
    ApproachBlocked {
        /// Which part.
        part: Part,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
    /// The retreat, with the object held, brings a hand part (or, `None`, the object)
    /// against an obstacle.
    RetreatBlocked {
        /// Which part; `None`: the held object.
        part: Option<Part>,
        /// The obstacle's index in the scene.
        obstacle: usize,
    },
}

impl Rejection {
    /// The wire name: `aperture`, `collision`, `keep_out`, `workspace`, `fingers`,
    /// `approach`, `force_limit`, `degenerate`, `scene_collision`, `approach_blocked`,
    /// `retreat_blocked`.
    pub fn reason(&self) -> &'static str {
        match self {
            Rejection::Aperture { .. } => "aperture",
            Rejection::Collision { .. } => "collision",
            Rejection::KeepOut { .. } => "keep_out",
            Rejection::Workspace => "workspace",
            Rejection::Fingers { .. } => "fingers",
            Rejection::Approach => "approach",
            Rejection::ForceLimit { .. } => "force_limit",
            Rejection::Degenerate => "degenerate",
            Rejection::Scene { .. } => "scene_collision",
            Rejection::ApproachBlocked { .. } => "approach_blocked",
            Rejection::RetreatBlocked { .. } => "retreat_blocked",
        }
    }

    /// The scene obstacle that caused the refusal, if one did.
    pub fn obstacle(&self) -> Option<usize> {
        match self {
            Rejection::Scene { obstacle, .. }
            | Rejection::ApproachBlocked { obstacle, .. }
            | Rejection::RetreatBlocked { obstacle, .. } => Some(*obstacle),
            _ => None,
        }
    }
}

/// An oriented box of the hand model, in the object frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandBox {
    /// Which part it models.
    pub part: Part,
    /// Box centre and orientation in the object frame (its axes are the TCP axes).
    pub pose: Pose,
    /// Half extents along the box's own X, Y, Z (m).
    pub half: Vec3,
}

impl HandBox {
    /// A box spanning `[lo, hi]` in the frame `frame` (e.g. the TCP frame).
    fn spanning(part: Part, frame: &Pose, lo: Vec3, hi: Vec3) -> HandBox {
        let centre = frame.to_parent(&((lo + hi) / 2.0));
        let mut pose = *frame;
        pose.iso.translation.vector = centre;
        HandBox {
            part,
            pose,
            half: (hi - lo) / 2.0,
        }
    }

    /// The 8 corners in the object frame.
    pub fn corners(&self) -> [Vec3; 8] {
        std::array::from_fn(|k| {
            let s = |bit: usize| if k & (1 << bit) == 0 { -1.0 } else { 1.0 };
            let local = Vec3::new(s(0) * self.half.x, s(1) * self.half.y, s(2) * self.half.z);
            self.pose.to_parent(&local)
        })
    }

    /// Whether the object-frame point `p` lies inside the box (closed).
    pub fn contains(&self, p: &Vec3) -> bool {
        let q = self.pose.to_local(p);
        (0..3).all(|k| q[k].abs() <= self.half[k])
    }
}

/// The three boxes of a parallel jaw at TCP pose `tcp` with opening `width`: finger 0
/// at -X, finger 1 at +X, each starting `pad_gap` outside the pad plane, and the palm
/// behind the finger roots. In the TCP frame, with `tip = pad_length / 2` and
/// `root = tip - finger_depth`:
/// - finger 1: `x in [w/2 + gap, w/2 + gap + finger_thickness]`, `|y| <= finger_width/2`,
///   `z in [root, tip]` (finger 0 mirrored in x);
/// - palm: `|x| <= palm.x/2`, `|y| <= palm.y/2`, `z in [root - palm.z, root]`.
pub fn jaw_boxes(desc: &HandDescription, tcp: &Pose, width: f64, pad_gap: f64) -> [HandBox; 3] {
    jaw_boxes_swept(desc, tcp, width, width, pad_gap)
}

/// As [`jaw_boxes`], with each finger box covering its whole closing stroke from the
/// pre-grasp opening `open` (`>= width`) down to the contact: material there would stop
/// the pad before it reaches its contact.
pub fn jaw_boxes_swept(
    desc: &HandDescription,
    tcp: &Pose,
    width: f64,
    open: f64,
    pad_gap: f64,
) -> [HandBox; 3] {
    let inner = width / 2.0 + pad_gap;
    let outer = open.max(width) / 2.0 + pad_gap + desc.finger_thickness;
    let (fy, tip) = (desc.finger_width / 2.0, desc.pad_length / 2.0);
    let root = tip - desc.finger_depth;
    let finger = |i: usize, sign: f64| {
        let (a, b) = (sign * inner, sign * outer);
        HandBox::spanning(
            Part::Finger(i),
            tcp,
            Vec3::new(a.min(b), -fy, root),
            Vec3::new(a.max(b), fy, tip),
        )
    };
    let palm = HandBox::spanning(
        Part::Palm,
        tcp,
        Vec3::new(-desc.palm.x / 2.0, -desc.palm.y / 2.0, root - desc.palm.z),
        Vec3::new(desc.palm.x / 2.0, desc.palm.y / 2.0, root),
    );
    [finger(0, -1.0), finger(1, 1.0), palm]
}

/// For each jaw finger, a box that every one of its closing strokes holds, whatever the
/// approach: the approaches of one pair turn the TCP about its X axis, and a finger box
/// that reaches across that axis holds the square of half-side `r / √2` around it,
/// `r` the box's least reach from the axis. `tcp` is any of the pair's poses. `None`
/// for a finger whose box does not reach across the axis.
///
/// A core that meets the mesh means every approach of the pair collides there, so the
/// pose search refuses the pair after one test instead of one an approach.
pub fn jaw_finger_cores(
    desc: &HandDescription,
    tcp: &Pose,
    width: f64,
    open: f64,
    pad_gap: f64,
) -> [Option<HandBox>; 2] {
    let [f0, f1, _] = jaw_boxes_swept(desc, tcp, width, open, pad_gap);
    let (tip, root) = (
        desc.pad_length / 2.0,
        desc.pad_length / 2.0 - desc.finger_depth,
    );
    let reach = (desc.finger_width / 2.0).min(tip).min(-root);
    let core = |b: HandBox| {
        (reach > 0.0).then(|| HandBox {
            half: Vec3::new(b.half.x, reach / 2f64.sqrt(), reach / 2f64.sqrt()),
            // On the axis: the finger box's centre moved onto X of the TCP.
            pose: {
                let mut pose = b.pose;
                let local = tcp.to_local(&b.pose.position());
                pose.iso.translation.vector = tcp.to_parent(&Vec3::new(local.x, 0.0, 0.0));
                pose
            },
            ..b
        })
    };
    [core(f0), core(f1)]
}

/// Whether `b` overlaps a triangle of the object (the test [`check_boxes`] makes first).
pub fn box_meets_mesh(object: &PreparedObject, b: &HandBox) -> bool {
    box_hits_mesh(object.trimesh(), &b.pose.iso, &b.half)
}

/// Checks boxes against the keep-out half-spaces alone (the first test of
/// [`check_boxes`]).
pub fn check_keep_out(boxes: &[HandBox], keep_out: &[HalfSpace]) -> Result<(), Rejection> {
    for b in boxes {
        for (plane, h) in keep_out.iter().enumerate() {
            if b.corners().iter().any(|c| h.contains(c)) {
                return Err(Rejection::KeepOut {
                    part: b.part,
                    plane,
                });
            }
        }
    }
    Ok(())
}

/// The palm box of a multi-finger hand at palm pose `palm`: the palm face is the plane
/// `z = 0` of the palm frame and the box lies behind it.
pub fn palm_box(desc: &HandDescription, palm: &Pose) -> HandBox {
    HandBox::spanning(
        Part::Palm,
        palm,
        Vec3::new(-desc.palm.x / 2.0, -desc.palm.y / 2.0, -desc.palm.z),
        Vec3::new(desc.palm.x / 2.0, desc.palm.y / 2.0, 0.0),
    )
}

/// The boxes of a multi-finger hand at palm pose `palm`: the palm, and one box a finger
/// from the palm face (`z = 0`) to its fingertip target (`(finger, position)`, palm
/// frame), `width` across.
pub fn finger_boxes(
    palm: &Pose,
    palm_box: HandBox,
    targets: impl ExactSizeIterator<Item = (usize, Vec3)>,
    width: f64,
) -> Vec<HandBox> {
    let mut out = Vec::with_capacity(targets.len() + 1);
    out.push(palm_box);
    for (finger, t) in targets {
        let reach = t.z.max(width / 2.0);
        let centre = palm.to_parent(&Vec3::new(t.x, t.y, reach / 2.0));
        let mut pose = *palm;
        pose.iso.translation.vector = centre;
        out.push(HandBox {
            part: Part::Finger(finger),
            pose,
            half: Vec3::new(width / 2.0, width / 2.0, reach / 2.0),
        });
    }
    out
}

/// Checks boxes against keep-out half-spaces (any corner inside: the box, convex,
/// enters the half-space) and against the object: a box collides when it overlaps a
/// triangle (parry3d's cuboid-triangle separating-axis test on the triangles the BVH
/// finds near the box) or lies wholly inside the mesh (no triangle overlap, one corner
/// inside by [`point_inside`]).
pub fn check_boxes(
    object: &PreparedObject,
    boxes: &[HandBox],
    keep_out: &[HalfSpace],
) -> Result<(), Rejection> {
    check_keep_out(boxes, keep_out)?;
    let (lo, hi) = object.aabb();
    for b in boxes {
        if !b.pose.is_finite() || !b.half.iter().all(|v| v.is_finite() && *v >= 0.0) {
            return Err(Rejection::Degenerate);
        }
        // A box clear of the object's bounding box cannot touch it: skip the BVH walks,
        // the costly part of a check.
        let (c, r) = (b.pose.position(), b.pose.iso.rotation.to_rotation_matrix());
        let reach = r.matrix().abs() * b.half;
        if (0..3).any(|k| c[k] - reach[k] > hi[k] || c[k] + reach[k] < lo[k]) {
            continue;
        }
        let corner = b.corners()[0];
        let corner_in_box = (0..3).all(|k| corner[k] >= lo[k] && corner[k] <= hi[k]);
        if box_meets_mesh(object, b) || (corner_in_box && point_inside(object, &corner)) {
            return Err(Rejection::Collision { part: b.part });
        }
    }
    Ok(())
}

/// Whether `p` lies inside the object ([`PreparedObject::contains`]: the pseudo-normal
/// at the closest surface point, which holes and flipped patches elsewhere on a scan
/// do not fool, as they do the parity of ray crossings).
pub fn point_inside(object: &PreparedObject, p: &Vec3) -> bool {
    object.contains(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::jaw::jaw_poses_closing;

    #[test]
    fn every_approach_of_a_pair_holds_its_finger_cores() {
        for name in ["robotiq-2f-85", "franka-hand"] {
            let desc = crate::hand::builtin::get(name).unwrap();
            let (a, b) = (Vec3::new(0.01, -0.02, 0.03), Vec3::new(0.05, 0.01, 0.02));
            let poses = jaw_poses_closing(&a, &b, &(b - a), &Vec3::z(), 12).unwrap();
            let width = (b - a).norm();
            let cores = jaw_finger_cores(&desc, &poses[0], width, width + 0.02, PAD_COMPLIANCE);
            for (i, core) in cores.iter().enumerate() {
                let core = core.expect("the finger boxes reach across the closing axis");
                for pose in &poses {
                    let finger =
                        jaw_boxes_swept(&desc, pose, width, width + 0.02, PAD_COMPLIANCE)[i];
                    // Grown by a hair for round-off at the shared faces.
                    let grown = HandBox {
                        half: finger.half + Vec3::repeat(1e-12),
                        ..finger
                    };
                    assert!(
                        core.corners().iter().all(|c| grown.contains(c)),
                        "{name}: finger {i}"
                    );
                }
            }
        }
    }
}
