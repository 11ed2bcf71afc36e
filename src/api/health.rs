//! The operational routes: `/healthz` (alive), `/readyz` (ready), `/metrics` and the
//! contract, `/openapi.yaml`.

use super::error::ApiError;
use super::metrics::Gauges;
use super::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

/// The OpenAPI document, compiled in so the served contract is the tested one.
pub const OPENAPI_YAML: &str = include_str!("../../openapi.yaml");

/// `GET /healthz`: the process answers. Touches nothing shared, so it stays fast
/// while searches run.
pub async fn health_show() -> Json<Health> {
    Json(Health {
        status: "ok",
        version: env!("CARGO_PKG_VERSION"),
    })
}

/// `GET /readyz`: 200 once started and until shutdown begins, while the shared store
/// and queue (if any) answered their last check; 503 saying which is not, otherwise.
pub async fn ready_show(State(state): State<AppState>) -> Result<Json<Health>, ApiError> {
    match state.not_ready() {
        None => Ok(Json(Health {
            status: "ready",
            version: env!("CARGO_PKG_VERSION"),
        })),
        Some(why) => Err(ApiError::NotReady { why }),
    }
}

/// `GET /openapi.yaml`.
pub async fn openapi_show() -> Response {
    let mut resp = OPENAPI_YAML.into_response();
    resp.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/yaml"),
    );
    resp
}

/// `GET /healthz` and `GET /readyz` answer.
#[derive(Clone, Debug, Serialize)]
pub struct Health {
    pub status: &'static str,
    pub version: &'static str,
}

/// `GET /metrics`.
pub async fn metrics_show(State(state): State<AppState>) -> Response {
    let (objects_stored, store_bytes) = state.service.objects.store_size();
    let gauges = Gauges {
        objects_stored,
        store_bytes,
        hands_stored: state.service.hands.stored(),
        cpu_running: state.cpu.running(),
        cpu_waiting: state.cpu.waiting(),
        jobs: state.jobs.metrics(),
    };
    let body = state
        .metrics
        .render(&gauges, state.service.backend.as_deref());
    let mut resp = body.into_response();
    resp.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("text/plain; version=0.0.4; charset=utf-8"),
    );
    resp
}
