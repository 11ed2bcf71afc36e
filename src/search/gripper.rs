//! The pose stage: with a hand model, a candidate that holds by friction becomes a
//! hand pose (`T_obj_tcp` for a parallel jaw, a palm pose with fingertip targets for a
//! multi-finger hand), refused when no pose approaches from inside the approach cone,
//! lies in the workspace box, reaches every contact and clears the object and the
//! keep-outs.
//!
//! Poses are planned in the object frame (where the mesh is); the approach cone and
//! the workspace box are given in the planning frame and are checked there through
//! `object_pose`, so the stage gives the same answer whatever frame the caller plans in.

use super::candidates::ContactSet;
use super::constraints::{Refusal, Rejection};
use crate::force::{Real, Vec3};
use crate::hand::close::{CloseFailure, PadRules, close_jaw};
use crate::hand::collision::Rejection as PoseRejection;
use crate::hand::collision::{HandBox, jaw_boxes_swept};
use crate::hand::fingers::open_boxes;
use crate::hand::jaw::ApproachCone;
use crate::hand::jaw::plan_jaw_closing;
use crate::hand::links::FingerLinks;
use crate::hand::patch::Patch;
use crate::hand::surroundings::Surroundings;
use crate::hand::tip::tip_patches;
use crate::hand::{
    HandDescription, HandKind, JawGrasp, JawOptions, PalmGrasp, PalmOptions, Pose, plan_palm,
};
use crate::object::{HalfSpace, PreparedObject, SurfacePoint};
use crate::scene::Placed;
use nalgebra::Isometry3;
use std::sync::Arc;

/// A hand model and how its poses are chosen and filtered.
#[derive(Clone, Debug)]
pub struct Gripper {
    /// The hand (validated).
    pub description: HandDescription,
    /// Parallel-jaw planning (approach samples, clearance, motions); its
    /// `approach_cone` is ignored in favour of [`Gripper::approach_cone`].
    pub jaw: JawOptions,
    /// Multi-finger planning; its `links` are ignored in favour of [`Gripper::links`].
    pub palm: PalmOptions<'static>,
    /// The fingers' links from the hand's URDF (`FingerLinks::of`), when it has them.
    pub links: Option<Arc<FingerLinks>>,
    /// The object's pose in the planning frame (`T_world_obj`).
    pub object_pose: Isometry3<Real>,
    /// Preferred approach direction, unit, in the object frame: the directions nearest
    /// it are tried first.
    pub hint: Vec3,
    /// Only approaches inside this cone (given in the planning frame) are taken.
    pub approach_cone: Option<ApproachCone>,
    /// The pose origin must lie in this axis-aligned box of the planning frame `[min, max]`.
    pub workspace: Option<(Vec3, Vec3)>,
}

/// The pre-grasp clearance a side (m) a jaw opens by before closing, in the search's
/// planning and in the pose check alike.
pub const JAW_CLEARANCE: Real = 0.01;

/// A planned hand pose, in the object frame.
#[derive(Clone, Debug, PartialEq)]
pub enum HandPlan {
    /// A parallel-jaw grasp.
    Jaw(JawGrasp),
    /// A multi-finger grasp.
    Palm(PalmGrasp),
}

impl HandPlan {
    /// `T_obj_tcp` (jaw) or `T_obj_palm` (multi-finger).
    pub fn pose(&self) -> &Pose {
        match self {
            HandPlan::Jaw(j) => &j.pose,
            HandPlan::Palm(p) => &p.pose,
        }
    }
}

impl Gripper {
    /// The cone's axis in the object frame, where poses are planned.
    fn cone_in_object(&self) -> Option<ApproachCone> {
        self.approach_cone.map(|c| ApproachCone {
            axis: self.object_pose.rotation.inverse() * c.axis.normalize(),
            half_angle_deg: c.half_angle_deg,
        })
    }

    /// Plans the hand pose for `set` or says why none fits. `centre` is the object's
    /// reference point for the palm's axis (its centre of mass or box centre).
    pub fn plan(
        &self,
        object: &PreparedObject,
        set: &ContactSet,
        centre: &Vec3,
        world: &Surroundings<'_>,
    ) -> Result<HandPlan, Refusal> {
        let cone = self.cone_in_object();
        let plan = match self.description.kind {
            HandKind::ParallelJaw => {
                let [a, b] = set.as_slice() else {
                    return Err(Rejection::Reach.into());
                };
                // The jaw's origin is the contacts' midpoint whatever the approach:
                // test it before the collision checks.
                if !self.in_workspace(&((a.position + b.position) / 2.0)) {
                    return Err(Rejection::Workspace.into());
                }
                let options = JawOptions {
                    approach_cone: cone,
                    ..self.jaw
                };
                let hint = cone.map_or(self.hint, |c| c.axis);
                plan_jaw_closing(
                    &self.description,
                    object,
                    &a.position,
                    &b.position,
                    &closing_direction(a, b),
                    &hint,
                    world,
                    &options,
                )
                .map(HandPlan::Jaw)
                .map_err(search_reason)
            }
            HandKind::MultiFinger => {
                let hint = cone.map_or(self.hint, |c| c.axis);
                plan_palm(
                    &self.description,
                    object,
                    set,
                    centre,
                    &hint,
                    world,
                    &PalmOptions {
                        links: self.links.as_deref(),
                        ..self.palm
                    },
                )
                .and_then(|p| match cone {
                    Some(c) if !c.contains(&p.pose.approach()) => Err(PoseRejection::Approach),
                    _ => Ok(p),
                })
                .map_err(search_reason)
                .and_then(|mut p| {
                    p.patches = self.tip_patches(object, set.as_slice())?;
                    Ok(HandPlan::Palm(p))
                })
            }
        }?;
        if !self.in_workspace(&plan.pose().position()) {
            return Err(Rejection::Workspace.into());
        }
        Ok(plan)
    }

    /// The fingertip patches of a multi-finger hand at `contacts`, or `edge_contact`
    /// when a tip has less than `min_pad_overlap` of its footprint over the object.
    fn tip_patches(
        &self,
        object: &PreparedObject,
        contacts: &[SurfacePoint],
    ) -> Result<Vec<Option<Patch>>, Refusal> {
        tip_patches(
            &self.description,
            contacts,
            object.trimesh(),
            self.jaw.pad_gap,
            self.jaw.min_pad_overlap,
        )
        .map_err(|_| Rejection::EdgeContact.into())
    }

    /// The world this hand moves in: the keep-outs, the placed scene, and this hand's
    /// approach and retreat distances.
    pub fn surroundings<'a>(
        &self,
        keep_out: &'a [HalfSpace],
        scene: Option<&'a Placed>,
    ) -> Surroundings<'a> {
        Surroundings {
            keep_out,
            scene,
            motions: self.jaw.motions,
        }
    }

    /// The hand's boxes at `plan`'s pre-grasp opening (object frame), for the distance
    /// to the scene an answer reports.
    pub fn open_boxes(&self, plan: &HandPlan) -> Vec<HandBox> {
        let d = &self.description;
        match plan {
            HandPlan::Jaw(j) => {
                jaw_boxes_swept(d, &j.pose, j.width, j.open_width, self.jaw.pad_gap).to_vec()
            }
            HandPlan::Palm(p) => {
                open_boxes(d, self.links.as_deref(), &p.pose, &p.targets, &p.joints)
            }
        }
    }

    /// A parallel jaw's planned pose closed as the caller will read it back from the
    /// answer, by the pose check's own code (`hand::close::close_jaw`), with the TCP
    /// moved to the middle of the contacts the pads find: the pose and those contacts,
    /// which are the grasp's, so a returned pose sent back to the pose check finds the
    /// same contacts (docs/search.md, "Round trips"). `None` for other hands. Costs a
    /// pad sweep per side, so the search settles only the candidates it poses.
    pub fn settle(
        &self,
        object: &PreparedObject,
        plan: &HandPlan,
        world: &Surroundings<'_>,
    ) -> Result<Option<(HandPlan, ContactSet)>, Refusal> {
        let HandPlan::Jaw(jaw) = plan else {
            return Ok(None);
        };
        let mut jaw = jaw.clone();
        let close = |pose: &Pose| {
            close_jaw(
                &self.description,
                object,
                &pose.as_read_back(&self.object_pose),
                self.jaw.open_clearance.unwrap_or(JAW_CLEARANCE),
                &PadRules {
                    compliance: self.jaw.pad_gap,
                    min_overlap: self.jaw.min_pad_overlap,
                },
                world,
            )
            .map_err(|f| match f {
                CloseFailure::Pose(r) => search_reason(r),
                // The pads close past the aimed contacts or onto a crease: no grasp there.
                CloseFailure::NoContact(_) | CloseFailure::OnCrease(_) => {
                    Rejection::Collision.into()
                }
                CloseFailure::EdgeContact { .. } => Rejection::EdgeContact.into(),
            })
        };
        let mut closed = close(&jaw.pose)?;
        // Pads that touch off-centre: the TCP moves to the middle of the contacts along
        // the closing axis, where a parallel jaw's fingers stand, and closes again.
        let x = jaw.pose.closing();
        let shift = ((closed.contacts[0].position + closed.contacts[1].position) / 2.0
            - jaw.pose.position())
        .dot(&x);
        if shift.abs() > 1e-9 {
            jaw.pose.iso.translation.vector += x * shift;
            closed = close(&jaw.pose)?;
        }
        if !self.in_workspace(&jaw.pose.position()) {
            return Err(Rejection::Workspace.into());
        }
        jaw.width = closed.width;
        jaw.open_width = closed.open_width;
        jaw.patches = closed.patches;
        Ok(Some((
            HandPlan::Jaw(jaw),
            closed.contacts.into_iter().collect(),
        )))
    }

    /// Whether object-frame point `p` lies in the workspace box (planning frame).
    fn in_workspace(&self, p: &Vec3) -> bool {
        let Some((lo, hi)) = &self.workspace else {
            return true;
        };
        let q = self.object_pose * nalgebra::Point3::from(*p);
        (0..3).all(|k| q[k] >= lo[k] && q[k] <= hi[k])
    }
}

/// The jaw's closing direction for contacts `a` (finger 0) and `b` (finger 1): the
/// bisector of their inward normals, `n_b - n_a`, so flat pads lie flat on the faces
/// they grip; along the pair when the normals do not oppose across it.
fn closing_direction(a: &SurfacePoint, b: &SurfacePoint) -> Vec3 {
    let pair = b.position - a.position;
    let bisector = b.normal - a.normal;
    if bisector.norm() > 1e-6 && bisector.dot(&pair) > 0.0 {
        bisector
    } else {
        pair
    }
}

/// The search's name for a pose-stage refusal, with the obstacle of a scene's.
fn search_reason(r: PoseRejection) -> Refusal {
    let reason = match r {
        PoseRejection::Aperture { .. } => Rejection::Aperture,
        PoseRejection::Collision { .. } => Rejection::Collision,
        PoseRejection::KeepOut { .. } => Rejection::KeepOut,
        PoseRejection::Workspace | PoseRejection::Fingers { .. } => Rejection::Reach,
        PoseRejection::Approach => Rejection::Approach,
        PoseRejection::ForceLimit { .. } => Rejection::ForceLimit,
        PoseRejection::Degenerate => Rejection::IllPosed,
        PoseRejection::Scene { .. } => Rejection::SceneCollision,
        PoseRejection::ApproachBlocked { .. } => Rejection::ApproachBlocked,
        PoseRejection::RetreatBlocked { .. } => Rejection::RetreatBlocked,
    };
    Refusal {
        reason,
        obstacle: r.obstacle(),
    }
}
