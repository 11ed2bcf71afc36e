//! The `evaluate` request: models, validation naming each field by JSON pointer, and
//! the conversion to the force core's inputs.

// `!(x > 0.0)` is deliberate throughout: it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::force::{
    Contact, ContactModel, Interaction, Load, MAX_CONTACTS, Method, Options, Real, Vec3,
};
use crate::wire::WireError;
use crate::wire::check::finite_vec3;
use crate::wire::contact::{ContactKind, resolve_model};
pub use crate::wire::quality::QualityRequest;
use serde::{Deserialize, Serialize};

/// One contact of a request.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ContactRequest {
    pub position: [Real; 3],
    /// True outward surface normal (normalised here; zero length is invalid).
    #[serde(default)]
    pub normal: Option<[Real; 3]>,
    pub mu: Real,
    /// `"point"` (default) or `"soft"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ContactKind>,
    /// A soft contact's torsional friction length, metres (implies `"soft"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<Real>,
}

impl ContactRequest {
    /// The contact model this contact asks for (validated by
    /// [`EvaluateRequest::validate`]; point if not).
    pub fn contact_model(&self, index: usize) -> Result<ContactModel, WireError> {
        resolve_model(
            &format!("/contacts/{index}"),
            self.model,
            self.gamma,
            ContactModel::Point,
            None,
            "gamma",
        )
    }
}

/// The load of a request: `force` applied at `point` (default origin) plus a free
/// `couple` (default zero).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadRequest {
    pub force: [Real; 3],
    #[serde(default)]
    pub point: [Real; 3],
    #[serde(default)]
    pub couple: [Real; 3],
}

/// `{"contacts": [...], "load": {...}, "method", "interaction", "safety", "optimal",
/// "object", "quality"}`. Unknown fields are refused (a typo such as `"safty"` would
/// otherwise go unnoticed), as on every JSON route.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluateRequest {
    pub contacts: Vec<ContactRequest>,
    pub load: LoadRequest,
    /// `"I" | "II"`, default `"I"`.
    #[serde(default)]
    pub method: Option<Method>,
    /// `"combinatorial" | "paper" | "radial"`, default `"combinatorial"`.
    #[serde(default)]
    pub interaction: Option<Interaction>,
    /// Default 1: the design mu is each contact's mu / safety.
    #[serde(default)]
    pub safety: Option<Real>,
    /// Default false; true also solves the LP and the SOCP baselines.
    #[serde(default)]
    pub optimal: bool,
    /// `"builtin:NAME"` or a stored object's id: the contacts are projected onto that
    /// mesh and take its true normals.
    #[serde(default)]
    pub object: Option<String>,
    /// `true`, or a [`QualitySpec`]: also answer force closure, ε, the hull volume, the
    /// GraspNet score and (on request) the robust ε.
    #[serde(default)]
    pub quality: Option<QualityRequest>,
}

/// What a request's `object` field names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectRef<'a> {
    /// `"builtin:NAME"`.
    Builtin(&'a str),
    /// A stored object's id.
    Id(&'a str),
}

impl EvaluateRequest {
    /// Checks the values of a request that parsed (each error names its field).
    pub fn validate(&self) -> Result<(), WireError> {
        let n = self.contacts.len();
        if n < 2 {
            return Err(WireError::invalid(
                "/contacts",
                format!("at least 2 contacts are needed, got {n}"),
            ));
        }
        if n > MAX_CONTACTS {
            return Err(WireError::too_large(
                "/contacts",
                format!("at most {MAX_CONTACTS} contacts are accepted, got {n}"),
            ));
        }
        for (i, c) in self.contacts.iter().enumerate() {
            finite_vec3(&format!("/contacts/{i}/position"), &c.position)?;
            if let Some(nrm) = &c.normal {
                let ptr = format!("/contacts/{i}/normal");
                finite_vec3(&ptr, nrm)?;
                if !(Vec3::from(*nrm).norm() > 0.0) {
                    return Err(WireError::invalid(ptr, "the normal must not be zero"));
                }
            }
            if !(c.mu > 0.0 && c.mu.is_finite()) {
                return Err(WireError::invalid(
                    format!("/contacts/{i}/mu"),
                    format!("mu must be a positive finite number, got {}", c.mu),
                ));
            }
            c.contact_model(i)?;
        }
        finite_vec3("/load/force", &self.load.force)?;
        finite_vec3("/load/point", &self.load.point)?;
        finite_vec3("/load/couple", &self.load.couple)?;
        if let Some(s) = self.safety
            && !(s > 0.0 && s.is_finite())
        {
            return Err(WireError::invalid(
                "/safety",
                format!("safety must be a positive finite number, got {s}"),
            ));
        }
        if let Some(o) = &self.object {
            let empty = o.is_empty() || o.strip_prefix("builtin:").is_some_and(str::is_empty);
            if empty {
                return Err(WireError::invalid(
                    "/object",
                    "object must be \"builtin:NAME\" or an object id",
                ));
            }
        }
        Ok(())
    }

    /// What `object` names, if anything.
    pub fn object_ref(&self) -> Option<ObjectRef<'_>> {
        self.object
            .as_deref()
            .map(|o| match o.strip_prefix("builtin:") {
                Some(name) => ObjectRef::Builtin(name),
                None => ObjectRef::Id(o),
            })
    }

    /// Turns a validated request into the force core's inputs and whether the
    /// optimal baselines were asked for.
    pub fn to_problem(&self) -> (Vec<Contact>, Load, Options, bool) {
        let contacts = self
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| Contact {
                position: Vec3::from(c.position),
                normal: c.normal.map(|n| Vec3::from(n).normalize()),
                mu: c.mu,
                model: c.contact_model(i).unwrap_or_default(),
            })
            .collect();
        let load = Load {
            force: Vec3::from(self.load.force),
            point: Vec3::from(self.load.point),
            couple: Vec3::from(self.load.couple),
        };
        let options = Options {
            method: self.method.unwrap_or_default(),
            interaction: self.interaction.unwrap_or_default(),
            safety: self.safety.unwrap_or(1.0),
        };
        (contacts, load, options, self.optimal)
    }
}

/// Parses and validates one request. Errors name the field by JSON pointer:
/// malformed (invalid JSON, wrong type or length, missing field) or invalid
/// (nonsensical values).
pub fn parse_request(bytes: &[u8]) -> Result<EvaluateRequest, WireError> {
    let req: EvaluateRequest = crate::wire::error::parse_object(bytes, "an evaluate request")?;
    req.validate()?;
    Ok(req)
}
