//! `POST /v1/search`: where should the fingers go on this object under this load.

use crate::service;
use super::error::ApiError;
use super::evaluate::json_bytes;
use super::extract::JsonBody;
use super::state::AppState;
use axum::extract::State;
use axum::response::Response;

/// `POST /v1/search`. Parsing, validation against the object and the search itself
/// run through the CPU gate (resolving a stored object may rebuild it from disk).
pub async fn search_run(
    State(state): State<AppState>,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let service = state.service.clone();
    let out = state
        .cpu
        .run(move || service::search_run(&service, &body))
        .await??;
    state.metrics.add_candidates(out.evaluated);
    Ok(json_bytes(axum::http::StatusCode::OK, out.body))
}
