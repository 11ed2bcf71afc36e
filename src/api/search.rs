//! `POST /v1/search`: where should the fingers go on this object under this load.

use super::error::ApiError;
use super::evaluate::{answer, answer_form};
use super::extract::JsonBody;
use super::state::AppState;
use crate::service;
use axum::extract::State;
use axum::http::HeaderMap;
use axum::response::Response;

/// `POST /v1/search`. Parsing, validation against the object and the search itself
/// run through the CPU gate (resolving a stored object may rebuild it from disk). With
/// `Accept: model/gltf-binary` the answer is the scene of the result.
pub async fn search_run(
    State(state): State<AppState>,
    headers: HeaderMap,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let service = state.service.clone();
    let form = answer_form(&headers);
    let out = state
        .cpu
        .run_until(move |cancel| service::search_run_until(&service, &body, form, cancel))
        .await?
        .inspect_err(|e| state.metrics.count_refusal(e))?;
    state.metrics.add_candidates(out.evaluated);
    Ok(answer(form, out.answer.body(form)))
}
