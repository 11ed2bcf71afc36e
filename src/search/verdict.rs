//! What the pose check answers for one pose: its status ([`PoseStatus`], MoveIt's
//! grasp-filter vocabulary), and the verdict ([`Verdict`]) with each contact's forces,
//! friction, patch and finger joints, in the planning frame.

use crate::force::{Contact, Real};
use crate::hand::fingers::Joints;
use crate::hand::patch::Patch;
use crate::search::outcome::SceneClearance;
use serde::Serialize;

/// What became of one pose, as MoveIt's grasp filter would say it. Declared in
/// alphabetical order, the order of the answer's `counts`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PoseStatus {
    /// The opening the grasp needs is outside the hand's range.
    Aperture,
    /// The straight pre-grasp approach passes within the scene's clearance of an obstacle.
    ApproachBlocked,
    /// The hand meets the object or enters a keep-out.
    Collision,
    /// A pad has less than `min_pad_overlap` of itself over the object: it sits on an
    /// edge.
    EdgeContact,
    /// A finger needs more than the hand's `max_force`.
    ForceLimit,
    /// The pose defines no grasp, or its contacts cannot supply the load.
    Infeasible,
    /// The grasp holds.
    Ok,
    /// No free fingertip reaches some contact.
    Reach,
    /// The retreat with the object held runs into an obstacle.
    RetreatBlocked,
    /// The hand at its pre-grasp opening comes within the scene's clearance of an obstacle.
    SceneCollision,
    /// A finger needs more friction on the true normal than it has.
    Slips,
    /// Two point contacts with the centre of mass above their line: it only balances.
    Unstable,
}

/// The verdict on one pose, in the planning frame: what the answer's `results[i]` says
/// (the wire adds the pose's index and its quality measures).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// What became of the pose.
    pub status: PoseStatus,
    /// What failed, where; `None` for [`PoseStatus::Ok`].
    pub reason: Option<String>,
    /// Opening at the grasp (m), once the contacts are known.
    pub width: Option<Real>,
    /// The contacts, when found.
    pub contacts: Vec<PoseContact>,
    /// Force each finger pushes (N), hand finger order; empty before the force core ran.
    pub efforts: Vec<Real>,
    /// Largest finger force (N), when the force core ran.
    pub max_finger_force: Option<Real>,
    /// Two contacts under gravity: the centre of mass's height above the line through
    /// them, along −gravity (m), when the contacts are known.
    pub com_above_contact_line: Option<Real>,
    /// How far the hand at its pre-grasp opening stays from the scene, when the check
    /// has a scene and the pose clears it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scene: Option<SceneClearance>,
    /// The contacts as the force core took them (object frame), when found: what the
    /// quality measures are taken on.
    #[serde(skip)]
    pub input: Option<Vec<Contact>>,
}

/// One contact of a checked pose (planning frame).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PoseContact {
    /// Which finger makes it.
    pub finger: usize,
    pub position: [Real; 3],
    /// The mesh's outward normal there.
    pub normal: [Real; 3],
    /// The force the finger exerts (N), when the force core ran.
    pub force: Option<[Real; 3]>,
    /// `tan φ` on the true normal, when the force core ran.
    pub tan_phi_actual: Option<Real>,
    /// The torsion about the normal (N·m; 0 for a point contact), when the force core ran.
    pub torsion: Option<Real>,
    /// The share of the friction limit used (1 at the limit), when the force core ran.
    pub friction_use: Option<Real>,
    /// A jaw pad's contact patch, when it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patch: Option<PatchOut>,
    /// With the hand URDF's finger links: the joint values of the finger that makes it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joints: Option<Joints>,
}

/// A pad's contact patch as an answer gives it (docs/contact-models.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PatchOut {
    /// Area in contact (m²).
    pub area: Real,
    /// The largest disc about the contact inside the patch (m): the torsion length is
    /// `(2/3)·mu·radius`.
    pub radius: Real,
    /// The share of the pad face over the object.
    pub overlap: Real,
}

impl From<&Patch> for PatchOut {
    fn from(p: &Patch) -> PatchOut {
        PatchOut {
            area: p.area,
            radius: p.radius,
            overlap: p.overlap,
        }
    }
}
