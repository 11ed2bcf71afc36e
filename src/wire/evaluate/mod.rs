//! The `evaluate` contract (issue 2): the JSON request and response of
//! `graspd evaluate FILE` and `POST /v1/evaluate`.
//!
//! Malformed requests (not JSON, wrong types, wrong-length vectors, missing fields)
//! and invalid ones (mu <= 0, 1 contact, safety <= 0, an unknown method) are
//! [`WireError`]s naming the offending field by JSON pointer, e.g. `/contacts/2/mu`.
//! A request that parses but has no solution (zero load force, collinear contacts)
//! is not an error: the response says so in `status` and `reason`.
//!
//! [`request`] holds the request models and their validation, [`response`] the
//! response models; `crate::service::evaluate` runs them through the force core.

pub mod request;
pub mod response;

pub use request::{
    ContactRequest, EvaluateRequest, LoadRequest, ObjectRef, QualityRequest, parse_request,
};
pub use response::{
    EvaluateQualityOut, EvaluateResponse, FingerResponse, NormalsSource, OptimalResponse,
    ProjectionOut, ResidualResponse, WrenchAxisResponse, respond,
};

use super::WireError;
use super::quality::{
    QualityPlan, TorqueScaleSource, contact_radius, object_centre, object_radius,
};
use crate::force::{Contact, Load};
use crate::object::PreparedObject;

/// The validated `quality` block of `req`, if it asks for quality: moments about the
/// centre of mass (the object's, else the load's point), torques scaled by the
/// object's radius, else the contacts'. Position noise needs an object to project
/// back onto.
pub fn quality_plan(
    req: &EvaluateRequest,
    contacts: &[Contact],
    load: &Load,
    object: Option<&PreparedObject>,
) -> Result<Option<QualityPlan>, WireError> {
    let Some(spec) = req.quality.as_ref().and_then(QualityRequest::spec) else {
        return Ok(None);
    };
    let reference = object.map_or(load.point, object_centre);
    let default_scale = match object {
        Some(o) => (
            object_radius(o, &reference),
            TorqueScaleSource::ObjectRadius,
        ),
        None => (
            contact_radius(contacts, &reference),
            TorqueScaleSource::ContactRadius,
        ),
    };
    let plan = spec.plan("/quality", reference, default_scale)?;
    if object.is_none() && plan.robust.is_some_and(|r| r.position_sigma > 0.0) {
        return Err(WireError::invalid(
            "/quality/robust/position_sigma",
            "position noise is projected back onto a surface: give an object, \
             or set position_sigma to 0",
        ));
    }
    Ok(Some(plan))
}
