//! The hand pose of a returned grasp on the wire, in the request's planning frame:
//! `T_frame_tcp` (the object's pose times `T_obj_tcp`), its axes, the opening, the
//! approach and retreat, each finger's effort from the force core and a
//! `moveit_msgs/Grasp`-shaped message.

use super::gripper::Frame;
use crate::force::{Evaluation, Real, Vec3};
use crate::hand::effort::{contact_efforts, finger_efforts};
use crate::hand::fingers::Joints;
use crate::hand::moveit::{self, GraspMsgInput};
use crate::hand::pose::TranslationFrame;
use crate::hand::{GripperTranslation, HandDescription, Pose};
use crate::search::HandPlan;
use crate::wire::check::array;
use serde::Serialize;

/// A pose: the frame it is in, position, unit quaternion `[x, y, z, w]` and the 4x4
/// homogeneous matrix (row-major, last row `[0, 0, 0, 1]`). The pose check takes it
/// back as it is.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseOut {
    /// The planning frame (`pose_frame.frame_id`).
    pub frame_id: String,
    pub position: [Real; 3],
    pub quaternion: [Real; 4],
    pub matrix: [[Real; 4]; 4],
}

impl PoseOut {
    /// `p`, a pose in frame `frame_id`.
    pub fn in_frame(p: &Pose, frame_id: &str) -> Self {
        PoseOut {
            frame_id: frame_id.to_owned(),
            position: array(&p.position()),
            quaternion: p.quaternion_xyzw(),
            matrix: p.matrix(),
        }
    }
}

/// The pose of the hand URDF's base link.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct BasePoseOut {
    /// The URDF link it is the pose of.
    pub link: String,
    #[serde(flatten)]
    pub pose: PoseOut,
}

/// A straight-line motion of the hand, its direction in the planning frame.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TranslationOut {
    /// Unit direction of motion, planning frame.
    pub direction: [Real; 3],
    pub min_distance: Real,
    pub desired_distance: Real,
}

/// One fingertip target of a multi-finger hand.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct FingertipOut {
    /// Index of the finger in the hand description.
    pub finger: usize,
    pub name: String,
    /// Index of the contact it takes (in `contacts`).
    pub contact: usize,
    /// The target in the planning frame.
    pub position: [Real; 3],
    /// The target in the palm frame (where the finger's workspace is given).
    pub position_in_palm: [Real; 3],
    /// The force the finger pushes (N).
    pub effort: Real,
    /// With the hand URDF's finger links: the finger's joint values that put its
    /// fingertip there, and those of the pre-grasp opening.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints: Option<Joints>,
}

/// The hand pose of a grasp.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HandPoseOut {
    /// `T_frame_tcp` (parallel jaw) or `T_frame_palm` (multi-finger).
    pub pose: PoseOut,
    /// With a hand URDF: the pose of its `base_link` (the flange), `pose · T_base_tcp⁻¹`,
    /// which is what an arm planner moves.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base_pose: Option<BasePoseOut>,
    /// +Z of the pose: the direction the hand moves in to grasp.
    pub approach: [Real; 3],
    /// +X of the pose: for a jaw, from finger 0 (on contact 0) to finger 1.
    pub closing: [Real; 3],
    /// Opening at the grasp (m): the contacts' distance for a jaw, their largest
    /// distance for a multi-finger hand.
    pub width: Real,
    /// Opening before closing (m).
    pub open_width: Real,
    pub pre_grasp_approach: TranslationOut,
    pub post_grasp_retreat: TranslationOut,
    /// Force each finger pushes (N), in the hand's finger order (jaw: finger 0 on
    /// contact 0): the force core's finger forces.
    pub efforts: Vec<Real>,
    /// Multi-finger hands: where each finger goes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fingertips: Option<Vec<FingertipOut>>,
    /// The same grasp as a `moveit_msgs/Grasp`.
    pub moveit: moveit::Grasp,
}

/// What the pose of one grasp is built from.
pub struct PoseInput<'a> {
    pub plan: &'a HandPlan,
    pub hand: &'a HandDescription,
    pub frame: &'a Frame,
    pub evaluation: &'a Evaluation,
    pub rank: usize,
    pub score: Real,
    pub object_id: &'a str,
}

/// Clearance a multi-finger hand opens by before closing (m), as the jaw's default.
const PALM_OPEN_CLEARANCE: Real = 0.01;

/// The wire form of a planned grasp, moved into the planning frame.
pub fn pose_out(input: PoseInput<'_>) -> HandPoseOut {
    let PoseInput {
        plan, hand, frame, ..
    } = input;
    let pose = plan.pose().transformed(&frame.object_pose);
    let per_contact = contact_efforts(input.evaluation);
    let (width, open_width, approach, retreat, efforts, fingertips) = match plan {
        HandPlan::Jaw(j) => (
            j.width,
            j.open_width,
            j.pre_grasp_approach,
            j.post_grasp_retreat,
            per_contact,
            None,
        ),
        HandPlan::Palm(p) => {
            let count = hand.finger_count();
            let efforts = finger_efforts(p, &per_contact, count);
            let names = hand.fingertips.as_ref().map(|t| &t.fingers);
            let tips = p
                .targets
                .iter()
                .map(|t| FingertipOut {
                    finger: t.finger,
                    name: names
                        .and_then(|f| f.get(t.finger))
                        .map_or_else(String::new, |f| f.name.clone()),
                    contact: t.contact,
                    position: array(&pose.to_parent(&t.position)),
                    position_in_palm: array(&t.position),
                    effort: efforts.get(t.finger).copied().unwrap_or(0.0),
                    joints: p
                        .joints
                        .iter()
                        .find(|j| j.finger == t.finger)
                        .map(|j| j.joints.clone()),
                })
                .collect();
            let motions = crate::hand::Motions::default();
            (
                p.span,
                (p.span + 2.0 * PALM_OPEN_CLEARANCE).min(hand.max_aperture),
                motions.pre_grasp_approach(),
                motions.post_grasp_retreat(),
                efforts,
                Some(tips),
            )
        }
    };
    let tcp_frame = format!("{}/tcp", hand.name);
    let moveit = moveit::Grasp::build(
        &pose,
        &approach,
        &retreat,
        GraspMsgInput {
            id: format!("grasp-{}", input.rank),
            frame_id: &frame.frame_id,
            tcp_frame_id: &tcp_frame,
            hand: &hand.name,
            open_width,
            width,
            efforts: efforts.clone(),
            quality: input.score,
            object_id: Some(input.object_id.to_owned()),
        },
    );
    let base_pose = hand
        .tcp_in_base()
        .zip(hand.urdf.as_ref())
        .map(|(t, u)| BasePoseOut {
            link: u.base_link.clone(),
            pose: PoseOut::in_frame(
                &Pose {
                    iso: pose.iso * t.iso.inverse(),
                },
                &frame.frame_id,
            ),
        });
    HandPoseOut {
        pose: PoseOut::in_frame(&pose, &frame.frame_id),
        base_pose,
        approach: array(&pose.approach()),
        closing: array(&pose.closing()),
        width,
        open_width,
        pre_grasp_approach: translation_out(&approach, &pose, frame),
        post_grasp_retreat: translation_out(&retreat, &pose, frame),
        efforts,
        fingertips,
        moveit,
    }
}

/// `t` with its direction in the planning frame (`pose` is already there).
fn translation_out(t: &GripperTranslation, pose: &Pose, frame: &Frame) -> TranslationOut {
    let direction: Vec3 = match t.frame {
        TranslationFrame::Tcp => pose.iso.rotation * t.direction,
        TranslationFrame::Parent => frame.object_pose.rotation * t.direction,
    };
    TranslationOut {
        direction: array(&direction),
        min_distance: t.min_distance,
        desired_distance: t.desired_distance,
    }
}
