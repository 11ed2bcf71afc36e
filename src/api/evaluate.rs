//! `POST /v1/evaluate`: one contact set, one load, every finger's force.

use super::error::ApiError;
use super::extract::{JsonBody, prefers};
use super::state::AppState;
use crate::service::{self, Form};
use crate::wire::scene::GLB_MEDIA;
use axum::extract::State;
use axum::http::{HeaderMap, HeaderValue, header};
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

/// What `Accept` asks an evaluate or search to answer with: the scene when it ranks
/// `model/gltf-binary` above JSON.
pub(crate) fn answer_form(headers: &HeaderMap) -> Form {
    if prefers(headers, &[GLB_MEDIA]) {
        Form::Glb
    } else {
        Form::Json
    }
}

/// A 200 answer of `form`; it varies with `Accept`, so caches keep the forms apart.
pub(crate) fn answer(form: Form, body: Vec<u8>) -> Response {
    let mut resp = json_bytes(axum::http::StatusCode::OK, body);
    let headers = resp.headers_mut();
    if form == Form::Glb {
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(GLB_MEDIA));
    }
    headers.insert(header::VARY, HeaderValue::from_static("accept"));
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
    headers: HeaderMap,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let form = answer_form(&headers);
    let job = service::evaluate_plan(&state.service, &body)?;
    // Writing a scene copies the object's mesh: worth a CPU slot too.
    let out = if job.is_heavy() || form == Form::Glb {
        state
            .cpu
            .run_until(move |cancel| job.run_until(form, cancel))
            .await?
    } else {
        job.run(form)
    };
    let out = out.inspect_err(|e| state.metrics.count_refusal(e))?;
    Ok(answer(form, out.body(form)))
}
