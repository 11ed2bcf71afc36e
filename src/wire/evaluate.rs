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
//! response models; this file ties them to the force core.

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
use super::quality::{TorqueScaleSource, contact_radius, object_centre, object_radius, projector};
use crate::force::{self, Vec3};
use crate::object::PreparedObject;

/// Parses `bytes`, evaluates, solves the baselines when asked, and builds the
/// response: all of `graspd evaluate` and `POST /v1/evaluate` without an `object`
/// (which needs a store to look it up: see [`run_request`]).
pub fn run(bytes: &[u8]) -> Result<EvaluateResponse, WireError> {
    let req = parse_request(bytes)?;
    run_request(&req, None)
}

/// Evaluates a parsed and validated request. With `object` (the one `req.object`
/// names), each contact is first projected onto its surface and takes the true normal
/// there. Errors only for a quality request that needs an object it does not have.
pub fn run_request(
    req: &EvaluateRequest,
    object: Option<&PreparedObject>,
) -> Result<EvaluateResponse, WireError> {
    let mut req = req.clone();
    let projections = object.map(|obj| project(&mut req, obj));
    let (contacts, load, options, want_optimal) = req.to_problem();
    let quality = match req.quality.as_ref().and_then(QualityRequest::spec) {
        None => None,
        Some(spec) => {
            // Moments about the centre of mass: the object's, else the load's point.
            let reference = object.map_or(load.point, object_centre);
            let default_scale = match object {
                Some(o) => (
                    object_radius(o, &reference),
                    TorqueScaleSource::ObjectRadius,
                ),
                None => (
                    contact_radius(&contacts, &reference),
                    TorqueScaleSource::ContactRadius,
                ),
            };
            let plan = spec.plan("/quality", reference, default_scale)?;
            let measures = match object {
                Some(o) => plan.measure(&contacts, &projector(o)),
                None => {
                    if plan.robust.is_some_and(|r| r.position_sigma > 0.0) {
                        return Err(WireError::invalid(
                            "/quality/robust/position_sigma",
                            "position noise is projected back onto a surface: give an object, \
                             or set position_sigma to 0",
                        ));
                    }
                    plan.measure(&contacts, &|_: &Vec3| None)
                }
            };
            Some(EvaluateQualityOut {
                measures,
                conventions: plan.conventions(),
            })
        }
    };
    let evaluation = force::evaluate(&contacts, &load, &options);
    let optimal =
        want_optimal.then(|| force::optimal::solve(&contacts, &load, &options, &evaluation));
    let mut response = respond(&contacts, &options, &evaluation, optimal.as_ref());
    if let (Some(obj), Some(p)) = (object, projections) {
        response.normals_source = NormalsSource::Mesh;
        response.object = Some(obj.id.clone());
        response.projections = Some(p);
    }
    response.quality = quality;
    Ok(response)
}

/// Moves each contact of `req` onto `object`'s surface with the true normal there, and
/// says where each landed.
fn project(req: &mut EvaluateRequest, object: &PreparedObject) -> Vec<ProjectionOut> {
    let finite3 = |v: &Vec3| v.iter().all(|x| x.is_finite()).then_some([v.x, v.y, v.z]);
    req.contacts
        .iter_mut()
        .map(|c| {
            let given = Vec3::from(c.position);
            let sp = object.project(&given);
            c.position = [sp.position.x, sp.position.y, sp.position.z];
            c.normal = Some([sp.normal.x, sp.normal.y, sp.normal.z]);
            ProjectionOut {
                position: finite3(&sp.position),
                normal: finite3(&sp.normal),
                distance: Some((sp.position - given).norm()).filter(|d| d.is_finite()),
            }
        })
        .collect()
}
