//! A multi-finger grasp's fingers, posed and checked.
//!
//! With finger links ([`FingerLinks`], from the hand's URDF) each finger is solved by
//! inverse kinematics ([`super::ik`]) so its fingertip link's origin lies `tip_radius`
//! out from its contact along the object's normal (the centre of a rounded tip resting
//! there; the contact itself without a `tip_radius`). A target no joint values reach
//! within [`super::ik::IK_TOLERANCE`] is refused as out of the finger's workspace. The
//! pre-grasp opening backs each fingertip off by [`OPEN_BACKOFF`] along the normal, as
//! far as the joints allow. Then:
//! - the links before each finger's distal segment, at the grasp, must clear the object
//!   (the distal segment presses on it at the contact);
//! - every link must stay out of the keep-out half-spaces;
//! - a scene checks the palm and every link: open for the pre-grasp and the approach,
//!   closed for the retreat ([`Surroundings::clear`]).
//!
//! Without finger links a finger is one box from the palm face to its fingertip
//! target ([`finger_boxes`]), checked against the scene only.

use super::collision::{HandBox, Rejection, check_boxes, check_keep_out, finger_boxes, palm_box};
use super::description::HandDescription;
use super::ik::reach;
use super::links::FingerLinks;
use super::pose::Pose;
use super::surroundings::Surroundings;
use crate::force::Vec3;
use crate::object::PreparedObject;
use serde::Serialize;

/// How far each fingertip backs off its contact along the normal at the pre-grasp
/// opening (m): the jaw's pre-grasp clearance a side.
pub const OPEN_BACKOFF: f64 = 0.01;

/// Where one finger must go.
#[derive(Clone, Debug, PartialEq)]
pub struct FingertipTarget {
    /// Index of the finger in the description.
    pub finger: usize,
    /// Index of the contact in the input set.
    pub contact: usize,
    /// The contact point in the palm frame (m).
    pub position: Vec3,
    /// The object's outward normal there, in the palm frame.
    pub normal: Vec3,
}

/// One finger's URDF joint values at a grasp (rad, or m for a prismatic joint).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Joints {
    /// The URDF joints the values are of, the finger's independent joints from the palm
    /// out ([`super::links::FingerChain::names`]).
    pub names: Vec<String>,
    /// The values at the grasp, in `names` order.
    pub grasp: Vec<f64>,
    /// The values at the pre-grasp opening (the fingertip backed off its contact by
    /// [`OPEN_BACKOFF`] along the normal, as far as the joints allow).
    pub open: Vec<f64>,
}

/// The joint values of one finger of a grasp.
#[derive(Clone, Debug, PartialEq)]
pub struct FingerJoints {
    /// Index of the finger in the description.
    pub finger: usize,
    /// Its joint values.
    pub joints: Joints,
}

/// Poses the fingers of the palm pose `pose` (`T_obj_palm`) on `targets` and runs the
/// checks of the module documentation. Returns each target's joint values (empty
/// without finger links).
pub fn pose_fingers(
    desc: &HandDescription,
    links: Option<&FingerLinks>,
    object: &PreparedObject,
    pose: &Pose,
    targets: &[FingertipTarget],
    world: &Surroundings<'_>,
) -> Result<Vec<FingerJoints>, Rejection> {
    let Some(links) = links else {
        if world.scene.is_some() {
            let boxes = boxes_to_tips(desc, pose, targets);
            world.clear(object, &boxes, &boxes)?;
        }
        return Ok(Vec::new());
    };
    let radius = desc
        .fingertips
        .as_ref()
        .and_then(|t| t.tip_radius)
        .unwrap_or(0.0);
    let mut joints = Vec::with_capacity(targets.len());
    for t in targets {
        let chain = links.fingers.get(t.finger).ok_or(Rejection::Workspace)?;
        let grasp = reach(chain, &(t.position + t.normal * radius), None);
        if !grasp.reached() {
            return Err(Rejection::Workspace);
        }
        check_boxes(object, &chain.boxes(pose, t.finger, &grasp.q, true), &[])?;
        joints.push(FingerJoints {
            finger: t.finger,
            joints: Joints {
                names: chain.names.clone(),
                grasp: grasp.q,
                open: Vec::new(),
            },
        });
    }
    // Only a pose every finger reaches gets its pre-grasp opening.
    for (j, t) in joints.iter_mut().zip(targets) {
        let chain = &links.fingers[t.finger];
        let aim = t.position + t.normal * (radius + OPEN_BACKOFF);
        j.joints.open = reach(chain, &aim, Some(&j.joints.grasp)).q;
    }
    let closed = linked_boxes(desc, links, pose, &joints, |j| &j.joints.grasp);
    check_keep_out(&closed, world.keep_out)?;
    if world.scene.is_some() || !world.keep_out.is_empty() {
        let open = linked_boxes(desc, links, pose, &joints, |j| &j.joints.open);
        check_keep_out(&open, world.keep_out)?;
        world.clear(object, &open, &closed)?;
    }
    Ok(joints)
}

/// The hand's boxes at its pre-grasp opening (object frame): the palm, then each
/// finger's links at their open joint values, or the box model's finger boxes when
/// the grasp has no joint values.
pub fn open_boxes(
    desc: &HandDescription,
    links: Option<&FingerLinks>,
    pose: &Pose,
    targets: &[FingertipTarget],
    joints: &[FingerJoints],
) -> Vec<HandBox> {
    match links {
        Some(links) if !joints.is_empty() => {
            linked_boxes(desc, links, pose, joints, |j| &j.joints.open)
        }
        _ => boxes_to_tips(desc, pose, targets),
    }
}

/// The palm box and every link of every finger at the values `q` picks.
fn linked_boxes(
    desc: &HandDescription,
    links: &FingerLinks,
    pose: &Pose,
    joints: &[FingerJoints],
    q: impl Fn(&FingerJoints) -> &Vec<f64>,
) -> Vec<HandBox> {
    let mut out = vec![palm_box(desc, pose)];
    for j in joints {
        if let Some(chain) = links.fingers.get(j.finger) {
            out.extend(chain.boxes(pose, j.finger, q(j), false));
        }
    }
    out
}

/// The box model: the palm and a box from the palm face to each fingertip target.
fn boxes_to_tips(desc: &HandDescription, pose: &Pose, targets: &[FingertipTarget]) -> Vec<HandBox> {
    let tips = targets.iter().map(|t| (t.finger, t.position));
    finger_boxes(pose, palm_box(desc, pose), tips, desc.finger_width)
}
