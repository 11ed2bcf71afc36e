//! `POST /v1/evaluate`: one contact set, one load, every finger's force.

use super::cpu::CpuGate;
use crate::service;
use super::error::ApiError;
use super::extract::JsonBody;
use super::state::AppState;
use axum::extract::State;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};

/// A serialised JSON success body.
pub(crate) fn json_bytes(status: axum::http::StatusCode, body: Vec<u8>) -> Response {
    let mut resp = (status, body).into_response();
    resp.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    resp
}

/// The answer to a store upload: 201 with `Location: {location}` for a new entry, 200
/// (and the same `Location`) when the same content was stored already.
pub(crate) fn stored_response(
    created: bool,
    body: &impl serde::Serialize,
    location: &str,
) -> Result<Response, ApiError> {
    let status = if created {
        axum::http::StatusCode::CREATED
    } else {
        axum::http::StatusCode::OK
    };
    let bytes = serde_json::to_vec(body).map_err(|e| ApiError::Internal(e.to_string()))?;
    let mut resp = json_bytes(status, bytes);
    if let Ok(loc) = HeaderValue::from_str(location) {
        resp.headers_mut().insert(header::LOCATION, loc);
    }
    Ok(resp)
}

/// `POST /v1/evaluate`. A plain evaluation (sub-microsecond) runs inline; one with
/// the optimal baselines or a mesh projection goes through the CPU gate.
pub async fn evaluate_run(
    State(state): State<AppState>,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let job = service::evaluate_plan(&state.service, &body)?;
    let out = if job.is_heavy() {
        run_heavy(&state.cpu, job).await?
    } else {
        job.run()?
    };
    Ok(json_bytes(axum::http::StatusCode::OK, out))
}

async fn run_heavy(cpu: &CpuGate, job: service::EvalJob) -> Result<Vec<u8>, ApiError> {
    Ok(cpu.run(move || job.run()).await??)
}
