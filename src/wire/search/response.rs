//! The search answer on the wire. Every number is finite: values that can be undefined
//! are `null` with the reason beside them.

use super::Prepared;
use super::pose_out::{HandPoseOut, PoseInput, PoseOut, pose_out};
use crate::force::optimal::OptimalStatus;
use crate::force::{ContactModel, Real, Status, Vec3, friction};
use crate::hand::ContactKind;
use crate::object::PreparedObject;
use crate::search::gripper::HandPlan;
use crate::search::params::Objective;
use crate::search::verify::PatchOut;
use crate::search::{Grasp, Outcome, Stats};
use crate::search::{Hand, Strategy};
use crate::wire::check::array;
use crate::wire::evaluate::WrenchAxisResponse;
use crate::wire::quality::{ConventionsOut, QualityOut, measures_out};
use serde::Serialize;

/// The answer of `POST /v1/search` and `graspd search`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct SearchResponse {
    pub object: ObjectOut,
    /// Frame of every position, normal and force: the object's.
    pub frame: &'static str,
    pub units: &'static str,
    pub wrench: WrenchOut,
    pub hand: HandOut,
    /// With a hand model: the frame of every hand pose, its axis convention and units.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_frame: Option<PoseFrameOut>,
    /// What ranked the grasps: `load`, `closure` or `both`.
    pub objective: Objective,
    /// The conventions of every grasp's `quality`, so another program can recompute it.
    pub quality: ConventionsOut,
    pub grasps: Vec<GraspOut>,
    /// The search's counts, serialised from the search's own (`crate::search::Stats`).
    pub stats: Stats,
    /// What to relax when no grasp survived; `null` otherwise.
    pub hint: Option<String>,
    /// Values that look like a mistake of units (a hand in millimetres, a mass in
    /// grams), each with its field and the likely fix; left out when there is none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<crate::wire::plausible::Warning>,
}

/// The frame hand poses are given in, and what their axes mean.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PoseFrameOut {
    /// `header.frame_id` of every pose: the request's `object_pose.frame_id`, or
    /// `"object"` (the object frame) without one.
    pub frame_id: String,
    /// The object's pose in that frame: each hand pose is `object_pose * T_obj_tcp`.
    pub object_pose: PoseOut,
    /// The TCP axes: approach `+z`, closing `+x`, `+y = z × x`.
    pub axes: AxesOut,
    pub quaternion_order: &'static str,
    pub units: &'static str,
}

/// The answer's echo of `frame`: its id, the object's pose in it, the TCP axis
/// convention and the units.
pub fn pose_frame_out(frame: &super::gripper::Frame) -> PoseFrameOut {
    PoseFrameOut {
        frame_id: frame.frame_id.clone(),
        object_pose: PoseOut::in_frame(
            &crate::hand::Pose {
                iso: frame.object_pose,
            },
            &frame.frame_id,
        ),
        axes: AxesOut {
            approach: "+z",
            closing: "+x",
            lateral: "+y = z × x",
        },
        quaternion_order: "x, y, z, w",
        units: "m, N",
    }
}

/// The TCP axis convention.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct AxesOut {
    pub approach: &'static str,
    pub closing: &'static str,
    pub lateral: &'static str,
}

/// The hand model a search used: a summary of its description (the whole one is at
/// `GET /v1/hands/{id}`).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GripperOut {
    pub name: String,
    #[serde(rename = "type")]
    pub kind: crate::hand::HandKind,
    pub fingers: usize,
    pub min_aperture: Real,
    pub max_aperture: Real,
    pub max_force: Real,
    pub mu: Real,
}

/// The object searched.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ObjectOut {
    pub id: String,
    pub name: String,
    /// The mass the load used, kg (0 when gravity was zero).
    pub mass: Real,
    /// The centre of mass the load used.
    pub com: [Real; 3],
    pub bounding_box: [[Real; 3]; 2],
}

/// The wrench the fingers together supply.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct WrenchOut {
    pub force: [Real; 3],
    /// About the object's origin.
    pub moment: [Real; 3],
    pub axis: WrenchAxisResponse,
}

/// The hand as the search used it: `search::Hand` with what a reader needs beside it
/// (the design mu, the contact model's name and torsion length, the hand model).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct HandOut {
    pub fingers_min: usize,
    pub fingers_max: usize,
    pub mu: Real,
    pub safety: Real,
    /// The friction coefficient the forces are built for, `mu / safety`.
    pub design_mu: Real,
    /// The force limit used: the request's, the hand model's `max_force`, or the
    /// default for a bare finger count.
    pub max_finger_force: Option<Real>,
    /// The closest two contacts may be (m): the request's, or the default for the
    /// hand's fingertip size.
    pub min_spacing: Real,
    pub max_span: Option<Real>,
    /// The contact model of every finger: `point` or `soft`.
    pub contact_model: ContactKind,
    /// A soft pad's torsional friction length (m); `null` for point contacts.
    pub torsion_gamma: Option<Real>,
    /// The hand model, when the request named one.
    pub gripper: Option<GripperOut>,
}

/// One ranked grasp.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct GraspOut {
    pub rank: usize,
    /// Combined ranking score in [0, 1].
    pub score: Real,
    /// The share of perturbed hand poses (`search.pose_noise`) that still hold, a term
    /// of `score`; `null` without a parallel jaw or with `search.robustness: false`.
    pub robustness: Option<Real>,
    pub scores: ScoresOut,
    /// Status of the force solution (`ok` for every returned grasp).
    pub status: Status,
    pub fingers: usize,
    /// The generator that proposed it.
    pub strategy: Strategy,
    /// Whether local refinement moved its contacts.
    pub refined: bool,
    pub centroid: [Real; 3],
    pub contacts: Vec<ContactOut>,
    pub max_finger_force: Real,
    pub residual: ResidualOut,
    /// Force closure, Ferrari-Canny ε, the hull volume, the GraspNet score (and the
    /// robust ε when asked for), with the conventions in the answer's `quality`.
    pub quality: QualityOut,
    /// With a hand model: the hand pose and its motions, in `pose_frame`.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub hand_pose: Option<HandPoseOut>,
    /// With a scene: how far the hand at its pre-grasp opening stays from it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scene: Option<crate::search::SceneClearance>,
}

/// The separate scores of a grasp.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ScoresOut {
    pub friction_margin: Real,
    pub axis_offset: Real,
    pub axis_distance: Real,
    pub force_ratio: Real,
    pub normal_misalignment_deg: Real,
    /// Two-contact grasps under gravity: the centre of mass's height above the line
    /// between the contacts, along −gravity (m; negative: it hangs below).
    pub com_above_contact_line: Option<Real>,
    /// SOCP optimum of the largest finger force on the true cones (null when not solved).
    pub socp_max_finger_force: Option<Real>,
    pub socp_sum_normal: Option<Real>,
    /// Sub-optimal largest finger force / SOCP optimum (>= 1).
    pub suboptimal_to_optimal: Option<Real>,
    /// `"not_requested"`, or the solver's status.
    pub socp_status: OptimalStatus,
}

/// One contact of a grasp.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ContactOut {
    pub position: [Real; 3],
    /// True outward normal of the mesh there.
    pub normal: [Real; 3],
    /// The force the finger exerts on the object (sub-optimal method), N.
    pub force: [Real; 3],
    /// The force of the SOCP optimum, when solved.
    pub optimal_force: Option<[Real; 3]>,
    pub tan_phi_actual: Real,
    pub tan_phi_predicted: Option<Real>,
    /// Real mu minus tan_phi_actual.
    pub margin: Real,
    /// Compressive force along the true normal, N.
    pub normal_force: Real,
    /// The torsion about the true normal, N·m (0 for a point contact).
    pub torsion: Real,
    /// The torsion length the force core took for this contact (m; 0 for a point): a
    /// closed jaw's soft pad has `(2/3)·mu·patch.radius` unless the request gave
    /// `hand.torsion_gamma`.
    pub gamma: Real,
    /// The share of the friction limit the finger uses (1 at the limit): `tan_phi_actual / mu`
    /// for a point contact.
    pub friction_use: Real,
    /// A jaw pad's contact patch (area, radius, overlap), once the jaw has closed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub patch: Option<PatchOut>,
    /// On an object seen by a camera: whether the contact lies on what the points saw
    /// (`false`: on the surface the reconstruction inferred). Absent for a mesh.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub observed: Option<bool>,
}

/// Equilibrium residual of a grasp's forces.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ResidualOut {
    pub force: Real,
    pub moment: Real,
}

/// Builds the wire answer.
pub fn respond(object: &PreparedObject, prepared: &Prepared, outcome: &Outcome) -> SearchResponse {
    let load = prepared.task.supplied();
    let (lo, hi) = object.aabb();
    let hand = &prepared.hand;
    SearchResponse {
        object: ObjectOut {
            id: object.id.clone(),
            name: object.name.clone(),
            mass: prepared.task.mass,
            com: array(&prepared.task.com),
            bounding_box: [array(&lo), array(&hi)],
        },
        frame: "object",
        units: "m, kg, N, N·m",
        wrench: WrenchOut {
            force: array(&load.force),
            moment: array(&load.couple),
            axis: WrenchAxisResponse::from(&outcome.axis),
        },
        hand: HandOut {
            fingers_min: hand.fingers_min,
            fingers_max: hand.fingers_max,
            mu: hand.mu,
            safety: hand.safety,
            design_mu: hand.mu / hand.safety,
            max_finger_force: hand.max_finger_force,
            min_spacing: hand.min_spacing,
            max_span: hand.max_span,
            contact_model: ContactKind::of(&hand.contact),
            torsion_gamma: match hand.contact {
                ContactModel::Point => None,
                ContactModel::Soft { gamma } => Some(gamma),
            },
            gripper: prepared.gripper.as_ref().map(|g| {
                let d = &g.description;
                GripperOut {
                    name: d.name.clone(),
                    kind: d.kind,
                    fingers: d.finger_count(),
                    min_aperture: d.min_aperture,
                    max_aperture: d.max_aperture,
                    max_force: d.max_force,
                    mu: d.mu,
                }
            }),
        },
        pose_frame: prepared
            .gripper
            .as_ref()
            .map(|_| pose_frame_out(&prepared.frame)),
        objective: prepared.settings.objective,
        quality: prepared.quality.conventions(),
        grasps: outcome
            .grasps
            .iter()
            .map(|g| grasp_out(g, hand, prepared, object))
            .collect(),
        stats: outcome.stats.clone(),
        hint: outcome.hint.clone(),
        warnings: prepared.warnings.clone(),
    }
}

fn grasp_out(g: &Grasp, hand: &Hand, prepared: &Prepared, object: &PreparedObject) -> GraspOut {
    let object_id = object.id.as_str();
    let hand_pose = g
        .plan
        .as_ref()
        .zip(prepared.gripper.as_ref())
        .map(|(plan, gripper)| {
            pose_out(PoseInput {
                plan,
                hand: &gripper.description,
                frame: &prepared.frame,
                evaluation: &g.assessed.evaluation,
                rank: g.rank,
                score: g.assessed.score,
                object_id,
            })
        });
    let e = &g.assessed.evaluation;
    let s = &g.assessed.scores;
    let n = g.contacts.len();
    let centroid = g
        .contacts
        .iter()
        .fold(Vec3::zeros(), |acc, c| acc + c.position)
        / n as Real;
    let optimal = g.optimal.as_ref();
    let socp_max = optimal.and_then(|o| o.socp_max_finger_force);
    let ratio = socp_max
        .filter(|&m| m > 0.0)
        .map(|m| e.max_finger_force / m);
    let optimal_forces = optimal.and_then(|o| o.socp_forces.as_ref());
    let contacts = g
        .contacts
        .iter()
        .zip(e.fingers())
        .enumerate()
        .map(|(i, (c, f))| {
            let tan = f.tan_phi_actual.unwrap_or(0.0);
            let grip = friction::grip(
                f.tan_phi_actual,
                f.normal_force,
                f.torsion,
                hand.mu,
                g.gammas.get(i).copied().unwrap_or(hand.contact.gamma()),
            );
            ContactOut {
                position: array(&c.position),
                normal: array(&c.normal),
                force: array(&f.force),
                optimal_force: optimal_forces.and_then(|v| v.get(i)).map(array),
                tan_phi_actual: tan,
                tan_phi_predicted: f.tan_phi_predicted,
                // A returned grasp holds at every finger, so both are finite.
                margin: grip.margin.unwrap_or(0.0),
                normal_force: f.normal_force,
                torsion: f.torsion,
                gamma: g.gammas.get(i).copied().unwrap_or(hand.contact.gamma()),
                friction_use: grip.usage.unwrap_or(0.0),
                patch: match &g.plan {
                    Some(HandPlan::Jaw(j)) => j.patches.get(i).copied().flatten(),
                    Some(HandPlan::Palm(p)) => p.patches.get(i).copied().flatten(),
                    None => None,
                }
                .as_ref()
                .map(PatchOut::from),
                observed: object.face_observed(c.face),
            }
        })
        .collect();
    GraspOut {
        rank: g.rank,
        score: g.assessed.score,
        robustness: s.robustness,
        scores: ScoresOut {
            friction_margin: s.friction_margin,
            axis_offset: s.axis_offset,
            axis_distance: s.axis_distance,
            force_ratio: s.force_ratio,
            normal_misalignment_deg: s.normal_misalignment_deg,
            com_above_contact_line: s.com_above_contact_line,
            socp_max_finger_force: socp_max,
            socp_sum_normal: optimal.and_then(|o| o.socp_sum_normal),
            suboptimal_to_optimal: ratio,
            socp_status: optimal.map_or(OptimalStatus::NotRequested, |o| o.socp_status),
        },
        status: Status::Ok,
        fingers: n,
        strategy: g.strategy,
        refined: g.refined,
        centroid: array(&centroid),
        contacts,
        max_finger_force: e.max_finger_force,
        residual: ResidualOut {
            force: e.residual_force,
            moment: e.residual_moment,
        },
        quality: match &g.measures {
            Some(m) => measures_out(m, prepared.quality.robust.as_ref()),
            None => QualityOut {
                force_closure: false,
                epsilon: 0.0,
                volume: 0.0,
                graspnet_score: None,
                reason: Some("not computed".to_owned()),
                robust: None,
            },
        },
        hand_pose,
        scene: g.scene.clone(),
    }
}
