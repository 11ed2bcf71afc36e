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

pub use request::{ContactRequest, EvaluateRequest, LoadRequest, ObjectRef, parse_request};
pub use response::{
    EvaluateResponse, FingerResponse, OptimalResponse, ResidualResponse, WrenchAxisResponse,
    respond,
};

use super::WireError;
use crate::force;

/// Parses `bytes`, evaluates, solves the baselines when asked, and builds the
/// response: all of `graspd evaluate` and `POST /v1/evaluate` but the I/O.
pub fn run(bytes: &[u8]) -> Result<EvaluateResponse, WireError> {
    let req = parse_request(bytes)?;
    Ok(run_request(&req))
}

/// Evaluates an already parsed and validated request (the HTTP layer may have
/// replaced its contacts by their projections onto a mesh).
pub fn run_request(req: &EvaluateRequest) -> EvaluateResponse {
    let (contacts, load, options, want_optimal) = req.to_problem();
    let evaluation = force::evaluate(&contacts, &load, &options);
    let optimal =
        want_optimal.then(|| force::optimal::solve(&contacts, &load, &options, &evaluation));
    respond(&contacts, &options, &evaluation, optimal.as_ref())
}
