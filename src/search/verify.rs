//! The verdict on one hand pose a planner proposes (the pose check): close a jaw at the
//! pose, or reach the given fingertip contacts from it; refuse what a real hand could
//! not do; run the force core on the contacts with the mesh's true normals and say
//! whether the grasp holds, and if not, why.
//!
//! The check runs in the object frame; the verdict is given in the planning frame.

use crate::force::friction;
use crate::force::{
    self, Contact, ContactModel, Evaluation, Load, Options, Real, Status, Vec3, array,
};
use crate::hand::close::{CloseFailure, PadRules, close_jaw};
use crate::hand::collision::{HandBox, PAD_COMPLIANCE, jaw_boxes_swept};
use crate::hand::effort::contact_efforts;
use crate::hand::fingers::{Joints, open_boxes};
use crate::hand::links::FingerLinks;
use crate::hand::palm::palm_at;
use crate::hand::patch::Patch;
use crate::hand::surroundings::Surroundings;
use crate::hand::tip::tip_patches;
use crate::hand::{HandDescription, HandKind, Motions, Pose};
use crate::object::{HalfSpace, PreparedObject, SurfacePoint};
use crate::scene::Placed;
use crate::search::constraints::balances_only;
use crate::search::load::Stability;
use crate::search::outcome::SceneClearance;
use crate::search::refusal::refusal;
use crate::search::score::com_above_line;
pub use crate::search::verdict::{PatchOut, PoseContact, PoseStatus, Verdict};
use nalgebra::Isometry3;

/// Default pre-grasp clearance a side (m), as the search's jaw planning uses.
pub const DEFAULT_CLEARANCE: Real = crate::search::gripper::JAW_CLEARANCE;

/// What every pose of one check shares.
pub struct PoseCheck<'a> {
    /// The object, in its own frame.
    pub object: &'a PreparedObject,
    /// The hand.
    pub hand: &'a HandDescription,
    /// Its fingers' links, when its URDF gives them (`FingerLinks::of`).
    pub links: Option<&'a FingerLinks>,
    /// The wrench the fingers must supply.
    pub load: Load,
    /// Friction coefficient of every contact.
    pub mu: Real,
    /// Point or soft contacts.
    pub contact: ContactModel,
    /// Whether a soft pad's torsion comes from the patch it touches (`(2/3)·mu·radius`)
    /// rather than from `contact` (a torsion length the caller gave).
    pub patch_torsion: bool,
    /// The least share of a pad over the object.
    pub min_pad_overlap: Real,
    /// Gravity's direction and the centre of mass, when the load has a mass.
    pub stability: Option<Stability>,
    /// The force core's options.
    pub options: Options,
    /// Half-spaces the hand must stay out of.
    pub keep_out: &'a [HalfSpace],
    /// Pre-grasp clearance a side (m) of a jaw.
    pub clearance: Real,
    /// The scene around the object, placed in its frame.
    pub scene: Option<&'a Placed>,
    /// The approach and retreat the scene checks sweep over.
    pub motions: Motions,
    /// The object's pose in the planning frame, which the verdict is given in.
    pub frame: Isometry3<Real>,
}

/// What a pose's hand found: its contacts, the opening, each contact's finger, the
/// hand's boxes at the pre-grasp opening and each contact's pad patch.
struct Reached {
    contacts: Vec<SurfacePoint>,
    width: Real,
    fingers: Vec<usize>,
    open: Vec<HandBox>,
    patches: Vec<Option<Patch>>,
    /// Each contact's finger's joint values (multi-finger hands with finger links).
    joints: Vec<Option<Joints>>,
}

/// What the hand found, or a status and reason.
type Found = Result<Reached, (PoseStatus, String)>;

impl PoseCheck<'_> {
    /// A parallel jaw closed at `pose`: its pads meet the object where they meet it.
    pub fn jaw(&self, pose: &Pose) -> Verdict {
        self.verdict(self.close(pose))
    }

    /// What becomes of a parallel jaw closed at `pose`, without the verdict's
    /// distance to the scene (the robustness re-check asks only this).
    pub fn jaw_status(&self, pose: &Pose) -> PoseStatus {
        match self.close(pose) {
            Ok(r) => {
                self.forces(&r.contacts, r.width, &r.fingers, &r.patches)
                    .status
            }
            Err((status, _)) => status,
        }
    }

    /// A multi-finger hand at `pose` reaching `points` (object frame), each projected
    /// onto the mesh first.
    pub fn fingertips(&self, pose: &Pose, points: &[Vec3]) -> Verdict {
        self.verdict(self.reach(pose, points))
    }

    fn verdict(&self, found: Found) -> Verdict {
        match found {
            Ok(r) => {
                let mut v = self.forces(&r.contacts, r.width, &r.fingers, &r.patches);
                v.scene = self.nearest(&r.open);
                for (c, j) in v.contacts.iter_mut().zip(r.joints) {
                    c.joints = j;
                }
                v
            }
            Err((status, reason)) => Verdict {
                status,
                reason: Some(reason),
                width: None,
                contacts: Vec::new(),
                efforts: Vec::new(),
                max_finger_force: None,
                com_above_contact_line: None,
                scene: None,
                input: None,
            },
        }
    }

    /// The world the hand moves in.
    fn world(&self) -> Surroundings<'_> {
        Surroundings {
            keep_out: self.keep_out,
            scene: self.scene,
            motions: self.motions,
        }
    }

    /// The nearest obstacle to the hand's boxes `open`, when there is a scene.
    fn nearest(&self, open: &[HandBox]) -> Option<SceneClearance> {
        let placed = self.scene?;
        let (d, i) = self.world().nearest(open)?;
        Some(SceneClearance {
            min_distance: d,
            nearest: placed.label(i).to_owned(),
        })
    }

    /// The jaw's contacts at `pose`, or the refusal.
    fn close(&self, pose: &Pose) -> Found {
        match close_jaw(
            self.hand,
            self.object,
            pose,
            self.clearance,
            &PadRules {
                compliance: PAD_COMPLIANCE,
                min_overlap: self.min_pad_overlap,
            },
            &self.world(),
        ) {
            Ok(c) => {
                let open = jaw_boxes_swept(self.hand, pose, c.width, c.open_width, PAD_COMPLIANCE);
                Ok(Reached {
                    contacts: c.contacts.to_vec(),
                    width: c.width,
                    fingers: vec![0, 1],
                    open: open.to_vec(),
                    patches: c.patches.to_vec(),
                    joints: Vec::new(),
                })
            }
            Err(CloseFailure::EdgeContact { finger, overlap }) => Err((
                PoseStatus::EdgeContact,
                format!(
                    "finger {finger} has {:.0}% of its pad over the object, less than min_pad_overlap {:.0}%: it sits on an edge",
                    overlap * 100.0,
                    self.min_pad_overlap * 100.0
                ),
            )),
            Err(CloseFailure::NoContact(f)) => Err((
                PoseStatus::Infeasible,
                format!("finger {f} closes on nothing: the object is not between the pads"),
            )),
            Err(CloseFailure::OnCrease(f)) => Err((
                PoseStatus::Infeasible,
                format!("finger {f} meets the object on a crease edge, where no normal is defined"),
            )),
            Err(CloseFailure::Pose(r)) => Err(refusal(&r, self.hand, self.scene, &self.motions)),
        }
    }

    /// The multi-finger contacts nearest `points`, with their fingers, or the refusal.
    fn reach(&self, pose: &Pose, points: &[Vec3]) -> Found {
        let contacts: Vec<SurfacePoint> = points.iter().map(|q| self.object.project(q)).collect();
        if let Some(k) = contacts.iter().position(|c| self.object.on_crease(c)) {
            return Err((
                PoseStatus::Infeasible,
                format!(
                    "contact {k} lies on a crease edge of the object, where no normal is defined"
                ),
            ));
        }
        match palm_at(
            self.hand,
            self.links,
            self.object,
            &contacts,
            pose,
            &self.world(),
        ) {
            Ok(g) => {
                let mut fingers = vec![0; contacts.len()];
                for t in &g.targets {
                    fingers[t.contact] = t.finger;
                }
                let open = open_boxes(self.hand, self.links, &g.pose, &g.targets, &g.joints);
                let patches = tip_patches(
                    self.hand,
                    &contacts,
                    self.object.trimesh(),
                    PAD_COMPLIANCE,
                    self.min_pad_overlap,
                )
                .map_err(|(k, overlap)| {
                    (
                        PoseStatus::EdgeContact,
                        format!(
                            "finger {}'s tip has {:.0}% of its footprint over the object at contact {k}, less than min_pad_overlap {:.0}%: it sits on an edge",
                            fingers[k],
                            overlap * 100.0,
                            self.min_pad_overlap * 100.0
                        ),
                    )
                })?;
                let joints = fingers
                    .iter()
                    .map(|f| {
                        g.joints
                            .iter()
                            .find(|j| j.finger == *f)
                            .map(|j| j.joints.clone())
                    })
                    .collect();
                Ok(Reached {
                    contacts,
                    width: g.span,
                    fingers,
                    open,
                    patches,
                    joints,
                })
            }
            Err(r) => Err(refusal(&r, self.hand, self.scene, &self.motions)),
        }
    }

    /// Status and reason of a pose refusal.
    /// The contact model of a pad touching `patch`: a soft pad's torsion from the patch
    /// when [`PoseCheck::patch_torsion`], else the check's own model.
    fn model_on(&self, patch: Option<&Patch>) -> ContactModel {
        match patch {
            Some(p) if self.patch_torsion => p.contact_model(self.contact, self.mu),
            _ => self.contact,
        }
    }

    /// Runs the force core on the contacts and gives the verdict.
    fn forces(
        &self,
        contacts: &[SurfacePoint],
        width: Real,
        fingers: &[usize],
        patches: &[Option<Patch>],
    ) -> Verdict {
        let input: Vec<Contact> = contacts
            .iter()
            .zip(patches)
            .map(|(c, p)| c.contact(self.mu, self.model_on(p.as_ref())))
            .collect();
        let com_above = match (contacts, &self.stability) {
            ([a, b], Some(s)) => com_above_line(&a.position, &b.position, s),
            _ => None,
        };
        let e = force::evaluate(&input, &self.load, &self.options);
        let per_contact = contact_efforts(&e);
        let efforts = match self.hand.kind {
            HandKind::ParallelJaw => per_contact.clone(),
            HandKind::MultiFinger => {
                let mut out = vec![0.0; self.hand.finger_count()];
                for (c, &f) in fingers.iter().enumerate() {
                    if let (Some(slot), Some(v)) = (out.get_mut(f), per_contact.get(c)) {
                        *slot = *v;
                    }
                }
                out
            }
        };
        let to_frame = &self.frame;
        let rotation = to_frame.rotation;
        let verdicts = contacts
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let finger = e.fingers().get(k);
                PoseContact {
                    finger: fingers[k],
                    position: array(&(to_frame * nalgebra::Point3::from(c.position)).coords),
                    normal: array(&(rotation * c.normal)),
                    force: finger.map(|f| array(&(rotation * f.force))),
                    tan_phi_actual: finger.and_then(|f| f.tan_phi_actual),
                    torsion: finger.map(|f| f.torsion),
                    friction_use: finger.and_then(|f| {
                        friction::grip(
                            f.tan_phi_actual,
                            f.normal_force,
                            f.torsion,
                            self.mu,
                            input[k].model.gamma(),
                        )
                        .usage
                    }),
                    patch: patches
                        .get(k)
                        .copied()
                        .flatten()
                        .as_ref()
                        .map(PatchOut::from),
                    joints: None,
                }
            })
            .collect();
        let (status, reason) = self.status(&e, fingers, com_above);
        Verdict {
            status,
            reason,
            width: Some(width).filter(|w| w.is_finite()),
            contacts: verdicts,
            efforts,
            max_finger_force: Some(e.max_finger_force).filter(|v| v.is_finite()),
            com_above_contact_line: com_above,
            scene: None,
            input: Some(input),
        }
    }

    /// Whether the force core's answer holds: solvable, no slip, within the force
    /// limit, and not merely balanced.
    fn status(
        &self,
        e: &Evaluation,
        fingers: &[usize],
        com_above: Option<Real>,
    ) -> (PoseStatus, Option<String>) {
        let (status, reason) = if e.status != Status::Ok {
            (
                PoseStatus::Infeasible,
                e.reason
                    .unwrap_or("the force problem has no solution")
                    .to_owned(),
            )
        } else if let Some((k, f)) = e
            .fingers()
            .iter()
            .enumerate()
            .find(|(_, f)| f.slips != Some(false))
        {
            let t = f.tan_phi_actual.unwrap_or(Real::INFINITY);
            (
                PoseStatus::Slips,
                match (t.is_finite(), f.torsion == 0.0) {
                    (true, true) => format!(
                        "finger {} needs mu {t:.4} on the true normal, has {:.4}",
                        fingers[k], self.mu
                    ),
                    (true, false) => format!(
                        "finger {} needs more than its friction limit on the true normal \
                         (tan phi {t:.4} at mu {:.4} with a torsion of {:.6} N·m)",
                        fingers[k], self.mu, f.torsion
                    ),
                    (false, _) => format!("finger {} would pull on the surface", fingers[k]),
                },
            )
        } else if e.max_finger_force > self.hand.max_force {
            (
                PoseStatus::ForceLimit,
                format!(
                    "a finger needs {:.3} N against max_force {:.3} N",
                    e.max_finger_force, self.hand.max_force
                ),
            )
        } else if balances_only(&self.contact, com_above) {
            (
                PoseStatus::Unstable,
                format!(
                    "the centre of mass sits {:.6} m above the line between the two point \
                     contacts: the grasp only balances (use soft pads: contact_model \"soft\")",
                    com_above.unwrap_or(0.0)
                ),
            )
        } else {
            return (PoseStatus::Ok, None);
        };
        (status, Some(reason))
    }
}
