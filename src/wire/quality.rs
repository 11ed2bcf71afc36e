//! Grasp quality on the wire (docs/quality.md): the `quality` request block shared by
//! `/v1/evaluate`, `/v1/search` and the pose check, its validation, and the answer's
//! `quality` values with the conventions another program needs to recompute them.

use crate::force::{Contact, Real, Vec3};
use crate::object::PreparedObject;
use crate::quality::{self, QualityParams, RobustParams};
use crate::search::TaskLoad;
use crate::wire::WireError;
use crate::wire::check::{finite, positive};
use serde::{Deserialize, Serialize};

/// The most samples one robust evaluation may take.
pub const MAX_ROBUST_SAMPLES: i64 = 10_000;

/// `quality`: how the measures are computed. Every field is optional.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct QualitySpec {
    /// Edges of each friction pyramid, at least 3; default 8 (GraspIt!, Dex-Net).
    #[serde(default, deserialize_with = "crate::wire::whole::opt")]
    pub cone_edges: Option<i64>,
    /// λ (m): torques are divided by it. Default: the object's largest distance from its
    /// centre of mass to a vertex (GraspIt!'s choice); without an object, the largest
    /// distance of a contact from the reference point.
    pub torque_scale: Option<Real>,
    /// Dex-Net's robust ε: force closure and ε under noise on the contacts.
    pub robust: Option<RobustSpec>,
}

/// `"quality": true | false | {...}`. Read by hand rather than as an untagged enum, so
/// that a mistake inside the object (an unknown field, a wrong type) is reported where it
/// is, not as "no variant matched".
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum QualityRequest {
    /// `true`: the defaults; `false`: no quality.
    On(bool),
    /// The measures with these settings.
    With(QualitySpec),
}

impl<'de> Deserialize<'de> for QualityRequest {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = QualityRequest;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("true, false or an object of quality settings")
            }
            fn visit_bool<E: serde::de::Error>(self, on: bool) -> Result<QualityRequest, E> {
                Ok(QualityRequest::On(on))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<QualityRequest, A::Error> {
                QualitySpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(QualityRequest::With)
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl QualityRequest {
    /// The settings asked for, if quality was asked for at all.
    pub fn spec(&self) -> Option<QualitySpec> {
        match self {
            QualityRequest::On(true) => Some(QualitySpec::default()),
            QualityRequest::On(false) => None,
            QualityRequest::With(s) => Some(s.clone()),
        }
    }
}

/// `quality` where the measures are part of every answer (a search, a pose check):
/// `true` (the defaults) or an object of settings. `false` is refused with the reason,
/// rather than ignored.
pub fn always_taken<'de, D: serde::Deserializer<'de>>(d: D) -> Result<QualitySpec, D::Error> {
    match QualityRequest::deserialize(d)? {
        QualityRequest::On(false) => Err(serde::de::Error::custom(
            "the quality measures are part of every grasp this route answers; send true or an object of settings (or leave quality out)",
        )),
        other => Ok(other.spec().unwrap_or_default()),
    }
}

/// `quality.robust`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobustSpec {
    /// Perturbed grasps to evaluate; default 100, at most [`MAX_ROBUST_SAMPLES`].
    #[serde(
        default = "default_samples",
        deserialize_with = "crate::wire::whole::int"
    )]
    pub samples: i64,
    /// Standard deviation of each position's noise (m), then projected back onto the mesh;
    /// default 0.002.
    #[serde(default = "default_position_sigma")]
    pub position_sigma: Real,
    /// Standard deviation of each normal's tilt (degrees); default 5.
    #[serde(default = "default_normal_sigma")]
    pub normal_sigma_deg: Real,
    /// Standard deviation of each contact's mu; default 0.05.
    #[serde(default = "default_mu_sigma")]
    pub mu_sigma: Real,
    /// Default 1: the same seed gives the same answer.
    #[serde(default = "default_seed", deserialize_with = "crate::wire::whole::int")]
    pub seed: u64,
}

fn default_samples() -> i64 {
    100
}
fn default_position_sigma() -> Real {
    0.002
}
fn default_normal_sigma() -> Real {
    5.0
}
fn default_mu_sigma() -> Real {
    0.05
}
fn default_seed() -> u64 {
    1
}

/// Where the torque scale came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TorqueScaleSource {
    /// The request's `quality.torque_scale`.
    Request,
    /// The object's largest centre-of-mass-to-vertex distance.
    ObjectRadius,
    /// The largest distance of a contact from the reference point (no object).
    ContactRadius,
}

/// A validated `quality` block: the measures' parameters and the robust sampling.
#[derive(Clone, Debug, PartialEq)]
pub struct QualityPlan {
    pub params: QualityParams,
    pub torque_scale_source: TorqueScaleSource,
    pub robust: Option<RobustParams>,
}

impl QualitySpec {
    /// Validates the block at `at` (its JSON pointer). `reference` is the point moments
    /// are taken about (the centre of mass); `default_scale` the torque scale and its
    /// source when the request gives none.
    pub fn plan(
        &self,
        at: &str,
        reference: Vec3,
        default_scale: (Real, TorqueScaleSource),
    ) -> Result<QualityPlan, WireError> {
        let cone_edges = match self.cone_edges {
            None => quality::DEFAULT_CONE_EDGES,
            Some(m) if (3..=64).contains(&m) => m as usize,
            Some(m) => {
                return Err(WireError::invalid(
                    format!("{at}/cone_edges"),
                    format!("the friction pyramid needs 3..=64 edges, got {m}"),
                ));
            }
        };
        let (torque_scale, torque_scale_source) = match self.torque_scale {
            Some(s) => (
                positive(&format!("{at}/torque_scale"), s)?,
                TorqueScaleSource::Request,
            ),
            None => default_scale,
        };
        let robust = self
            .robust
            .as_ref()
            .map(|r| r.params(&format!("{at}/robust")))
            .transpose()?;
        Ok(QualityPlan {
            params: QualityParams {
                cone_edges,
                torque_scale,
                reference,
            },
            torque_scale_source,
            robust,
        })
    }
}

impl QualitySpec {
    /// The plan of `/quality` for a request on `object` under `task`: moments about the
    /// centre of mass the load uses (else the object's own, see [`object_centre`]), and
    /// GraspIt!'s torque scale by default.
    pub fn plan_on(
        &self,
        object: &PreparedObject,
        task: &TaskLoad,
    ) -> Result<QualityPlan, WireError> {
        let reference = if task.mass > 0.0 {
            task.com
        } else {
            object_centre(object)
        };
        let scale = object_radius(object, &reference);
        self.plan(
            "/quality",
            reference,
            (scale, TorqueScaleSource::ObjectRadius),
        )
    }
}

/// The object's centre of mass, or its bounding box's centre when it has none.
pub fn object_centre(object: &PreparedObject) -> Vec3 {
    object.com.unwrap_or_else(|| {
        let (lo, hi) = object.aabb();
        (lo + hi) / 2.0
    })
}

impl RobustSpec {
    fn params(&self, at: &str) -> Result<RobustParams, WireError> {
        if !(1..=MAX_ROBUST_SAMPLES).contains(&self.samples) {
            return Err(WireError::invalid(
                format!("{at}/samples"),
                format!(
                    "must be within 1..={MAX_ROBUST_SAMPLES}, got {}",
                    self.samples
                ),
            ));
        }
        for (name, v) in [
            ("position_sigma", self.position_sigma),
            ("normal_sigma_deg", self.normal_sigma_deg),
            ("mu_sigma", self.mu_sigma),
        ] {
            if finite(&format!("{at}/{name}"), v)? < 0.0 {
                return Err(WireError::invalid(
                    format!("{at}/{name}"),
                    "a standard deviation must be 0 or more",
                ));
            }
        }
        Ok(RobustParams {
            samples: self.samples as usize,
            position_sigma: self.position_sigma,
            normal_sigma_deg: self.normal_sigma_deg,
            mu_sigma: self.mu_sigma,
            seed: self.seed,
        })
    }
}

/// The object's largest distance from `reference` to a vertex: GraspIt!'s torque scale.
pub fn object_radius(object: &PreparedObject, reference: &Vec3) -> Real {
    object
        .mesh()
        .0
        .iter()
        .fold(0.0, |m: Real, v| m.max((v - reference).norm()))
}

/// The largest distance of a contact from `reference` (a torque scale without an object).
pub fn contact_radius(contacts: &[Contact], reference: &Vec3) -> Real {
    contacts
        .iter()
        .fold(0.0, |m: Real, c| m.max((c.position - reference).norm()))
}

/// The quality of one contact set: `quality::Measures` with non-finite values as 0,
/// the reason as text and the robust noise beside the robust values, so the answer
/// says what it was measured under.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct QualityOut {
    /// Whether the contacts resist every wrench (ε > 0), each with its own model and mu.
    pub force_closure: bool,
    /// Ferrari-Canny L1 ε; 0 when not force closure.
    pub epsilon: Real,
    /// The 6-D volume of the hull of the contact wrenches (GraspIt!'s second measure).
    pub volume: Real,
    /// GraspNet-1Billion's score: the smallest mu of {0.2, 0.4, …, 1.2} at which the grasp
    /// is force closure; `null` when it is at none (GraspNet writes −1).
    pub graspnet_score: Option<Real>,
    /// Why ε is 0, when it is.
    pub reason: Option<String>,
    /// Dex-Net's robust ε, when asked for.
    pub robust: Option<RobustOut>,
}

/// The robust measures and the noise they were taken under.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RobustOut {
    pub samples: usize,
    /// Share of the perturbed grasps that are force closure.
    pub force_closure_probability: Real,
    pub epsilon_mean: Real,
    /// The 5th percentile of ε over the samples.
    pub epsilon_p05: Real,
    pub position_sigma: Real,
    pub normal_sigma_deg: Real,
    pub mu_sigma: Real,
    pub seed: u64,
}

/// What another program needs to recompute ε and the volume.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ConventionsOut {
    pub cone_edges: usize,
    /// λ (m): torques are divided by it.
    pub torque_scale: Real,
    pub torque_scale_source: TorqueScaleSource,
    /// Moments are taken about this point (object frame): the centre of mass.
    pub reference: [Real; 3],
    /// How the first tangent of each contact is chosen and the edges built.
    pub tangent_convention: String,
    /// How soft contacts add their torsion wrenches.
    pub soft_contacts: String,
}

impl QualityPlan {
    /// The conventions of this plan.
    pub fn conventions(&self) -> ConventionsOut {
        let r = self.params.reference;
        ConventionsOut {
            cone_edges: self.params.cone_edges,
            torque_scale: self.params.torque_scale,
            torque_scale_source: self.torque_scale_source,
            reference: [r.x, r.y, r.z],
            tangent_convention: quality::TANGENT_CONVENTION.to_owned(),
            soft_contacts: quality::SOFT_CONVENTION.to_owned(),
        }
    }
}

/// The wire form of `m`, taken with the robust noise `noise`.
pub fn measures_out(m: &quality::Measures, noise: Option<&RobustParams>) -> QualityOut {
    let q = &m.quality;
    let robust = m.robust.as_ref().zip(noise).map(|(out, r)| RobustOut {
        samples: out.samples,
        force_closure_probability: out.force_closure_probability,
        epsilon_mean: out.epsilon_mean,
        epsilon_p05: out.epsilon_p05,
        position_sigma: r.position_sigma,
        normal_sigma_deg: r.normal_sigma_deg,
        mu_sigma: r.mu_sigma,
        seed: r.seed,
    });
    let finite = |x: Real| if x.is_finite() { x } else { 0.0 };
    QualityOut {
        force_closure: q.force_closure,
        epsilon: finite(q.epsilon),
        volume: finite(q.volume),
        graspnet_score: m.graspnet_score,
        reason: q.reason.map(str::to_owned),
        robust,
    }
}
