//! The `evaluate` response: models and their construction from an evaluation. Never
//! holds NaN or infinity (the force core guarantees it; options are re-checked here).

use crate::force::optimal::{ConeNormals, OptimalStatus};
use crate::force::{
    Contact, ContactModel, Evaluation, Interaction, Method, Optimal, Options, Real, Status,
    WrenchAxis, friction,
};
use crate::wire::check::array;
use crate::wire::contact::ContactKind;
use crate::wire::quality::{ConventionsOut, QualityOut};
use serde::{Deserialize, Serialize};

/// The wrench axis in a response: `force::WrenchAxis` with its vectors as arrays (the
/// force core's nalgebra vectors are not serialised; that would need nalgebra's serde
/// feature in every build for three arrays).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WrenchAxisResponse {
    pub direction: [Real; 3],
    pub point: [Real; 3],
    pub force: Real,
    pub moment: Real,
    pub pitch: Real,
}

impl From<&WrenchAxis> for WrenchAxisResponse {
    fn from(a: &WrenchAxis) -> Self {
        WrenchAxisResponse {
            direction: array(&a.direction),
            point: array(&a.point),
            force: a.force,
            moment: a.moment,
            pitch: a.pitch,
        }
    }
}

/// One finger in a response (world frame, SI units): `force::Finger` with its
/// infinite values as `null` and its vectors as arrays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FingerResponse {
    pub force: [Real; 3],
    pub equilibrating_force: [Real; 3],
    pub interaction_force: [Real; 3],
    pub interaction_magnitude: Real,
    pub lower_bound: Real,
    /// `null` when infinite (see `friction_note`).
    pub tan_phi_predicted: Option<Real>,
    /// `null` without a true normal, or when infinite (see `friction_note`).
    pub tan_phi_actual: Option<Real>,
    pub normal_force: Real,
    /// `null` without a true normal.
    pub slips: Option<bool>,
    /// The real mu of the contact.
    pub mu: Real,
    /// `mu / safety`, the friction the forces were built for.
    pub design_mu: Real,
    /// Why a tan φ is `null`, when one is.
    pub friction_note: Option<String>,
    /// `"point"` or `"soft"`.
    pub model: ContactKind,
    /// A soft contact's torsional friction length (m); `null` for a point contact.
    pub gamma: Option<Real>,
    /// The torsional moment about the true normal (the postulated one without it),
    /// N·m; 0 for a point contact.
    pub torsion: Real,
    /// The left-hand side over the right of the finger's friction limit on the true
    /// normal at the real mu (and gamma): 1 at the limit; `tan_phi_actual / mu` for a
    /// point contact. `null` without a true normal, or when infinite.
    pub friction_use: Option<Real>,
    /// Friction to spare, `mu (1 − friction_use)`: `mu − tan_phi_actual` for a point
    /// contact. `null` where `friction_use` is.
    pub margin: Option<Real>,
}

/// Residual of the full equilibrium, newtons and newton-metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResidualResponse {
    pub force: Real,
    pub moment: Real,
}

/// Where an evaluation's true normals came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalsSource {
    /// Every contact of the request gave one.
    Request,
    /// None did: the force core's postulated normals.
    Postulated,
    /// Some did.
    Mixed,
    /// The contacts were projected onto `object` and took its surface normals.
    Mesh,
}

/// The optimal baselines in a response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimalResponse {
    pub lp_max_interaction: Option<Real>,
    pub socp_max_finger_force: Option<Real>,
    pub socp_sum_normal: Option<Real>,
    pub socp_status: OptimalStatus,
    pub lp_status: OptimalStatus,
    /// Sub-optimal `max_finger_force` / `socp_max_finger_force`.
    pub finger_force_ratio: Option<Real>,
    /// Sub-optimal `max_interaction` / `lp_max_interaction`.
    pub interaction_ratio: Option<Real>,
    /// Which normals the SOCP cones used: `"true" | "postulated" | "mixed"`.
    pub normals_source: ConeNormals,
    /// The min-max SOCP's finger forces.
    pub socp_forces: Option<Vec<[Real; 3]>>,
    /// The min-max SOCP's torsions about the normals (N·m; 0 for point contacts).
    pub socp_torsions: Option<Vec<Real>>,
}

/// The response: `{"status", "reason", "wrench_axis", "fingers", "max_finger_force",
/// "max_interaction", "residual", "optimal" (when asked), ...}`. Never holds NaN or
/// infinity.
///
/// A wire type of its own, not `force::Evaluation` serialised: the evaluation is a
/// fixed-capacity, allocation-free record with infinities in it; the answer turns those
/// into `null` with a note, adds the request's echo (model, method, normals source),
/// the projections and the baselines, and reads back with `Deserialize`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluateResponse {
    /// `"ok" | "infeasible" | "ill_posed" | "interaction_failed"`.
    pub status: Status,
    pub reason: Option<String>,
    pub wrench_axis: Option<WrenchAxisResponse>,
    pub fingers: Vec<FingerResponse>,
    pub max_finger_force: Real,
    pub max_interaction: Real,
    pub residual: ResidualResponse,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal: Option<OptimalResponse>,
    /// `"I" | "II"`.
    pub method: Method,
    /// `"combinatorial" | "paper" | "radial"`.
    pub interaction: Interaction,
    /// The safety factor used (`null` only when a library caller passed a
    /// non-finite one; requests are validated).
    pub safety: Option<Real>,
    /// `k = rank E` of eq (16); `n − k` interaction degrees of freedom.
    pub interaction_rank: u8,
    /// Where the true normals came from.
    pub normals_source: NormalsSource,
    /// The object the contacts were projected onto (requests with `object`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object: Option<String>,
    /// Where each given contact landed on the object's surface (requests with `object`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub projections: Option<Vec<ProjectionOut>>,
    /// The quality measures and their conventions (requests with `quality`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quality: Option<EvaluateQualityOut>,
    /// Contacts that were moved far onto the object (`crate::wire::plausible`), each
    /// with its field and the likely fix; left out when there is none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<crate::wire::plausible::Warning>,
}

/// Where one given contact landed on the object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProjectionOut {
    pub position: Option<[Real; 3]>,
    pub normal: Option<[Real; 3]>,
    /// How far the contact moved (m).
    pub distance: Option<Real>,
}

/// The quality of the contact set with the conventions behind the numbers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluateQualityOut {
    #[serde(flatten)]
    pub measures: QualityOut,
    pub conventions: ConventionsOut,
}

fn fin(x: Option<Real>) -> Option<Real> {
    x.filter(|v| v.is_finite())
}

/// Builds the response for `evaluation` of `contacts` under `options`, with the
/// baselines when `optimal` is given.
pub fn respond(
    contacts: &[Contact],
    options: &Options,
    evaluation: &Evaluation,
    optimal: Option<&Optimal>,
) -> EvaluateResponse {
    let fingers = evaluation
        .fingers()
        .iter()
        .zip(contacts)
        .map(|(f, c)| {
            let note = if f.tan_phi_predicted.is_none() || (c.normal.is_some() && f.tan_phi_actual.is_none()) {
                Some("infinite tan phi: no compressive normal force, the finger would slip at any friction".to_string())
            } else if c.normal.is_none() {
                Some("no true normal given: actual friction unknown".to_string())
            } else {
                None
            };
            let grip = match c.normal {
                Some(_) => friction::grip(f.tan_phi_actual, f.normal_force, f.torsion, c.mu, c.model.gamma()),
                None => friction::Grip { usage: None, margin: None },
            };
            FingerResponse {
                force: array(&f.force),
                equilibrating_force: array(&f.equilibrating_force),
                interaction_force: array(&f.interaction_force),
                interaction_magnitude: f.interaction_magnitude,
                lower_bound: f.lower_bound,
                tan_phi_predicted: f.tan_phi_predicted,
                tan_phi_actual: f.tan_phi_actual,
                normal_force: f.normal_force,
                slips: f.slips,
                mu: c.mu,
                design_mu: c.mu / options.safety,
                friction_note: note,
                model: ContactKind::of(&c.model),
                gamma: match c.model {
                    ContactModel::Point => None,
                    ContactModel::Soft { gamma } => Some(gamma),
                },
                torsion: f.torsion,
                friction_use: grip.usage,
                margin: grip.margin,
            }
        })
        .collect();
    let known = contacts.iter().filter(|c| c.normal.is_some()).count();
    let normals_source = match known {
        0 => NormalsSource::Postulated,
        k if k == contacts.len() => NormalsSource::Request,
        _ => NormalsSource::Mixed,
    };
    EvaluateResponse {
        status: evaluation.status,
        reason: evaluation.reason.map(str::to_string),
        wrench_axis: evaluation.axis.as_ref().map(WrenchAxisResponse::from),
        fingers,
        max_finger_force: evaluation.max_finger_force,
        max_interaction: evaluation.max_interaction,
        residual: ResidualResponse {
            force: evaluation.residual_force,
            moment: evaluation.residual_moment,
        },
        optimal: optimal.map(|o| OptimalResponse {
            lp_max_interaction: fin(o.lp_max_interaction),
            socp_max_finger_force: fin(o.socp_max_finger_force),
            socp_sum_normal: fin(o.socp_sum_normal),
            socp_status: o.socp_status,
            lp_status: o.lp_status,
            finger_force_ratio: fin(o.finger_force_ratio),
            interaction_ratio: fin(o.interaction_ratio),
            normals_source: o.normals_source,
            socp_forces: o.socp_forces.as_ref().and_then(|fs| {
                let ok = fs.iter().all(|v| v.iter().all(|x| x.is_finite()));
                ok.then(|| fs.iter().map(array).collect())
            }),
            socp_torsions: o
                .socp_torsions
                .clone()
                .filter(|t| t.iter().all(|x| x.is_finite())),
        }),
        method: options.method,
        interaction: options.interaction,
        safety: fin(Some(options.safety)),
        interaction_rank: evaluation.interaction_rank,
        normals_source,
        object: None,
        projections: None,
        quality: None,
        warnings: Vec::new(),
    }
}
