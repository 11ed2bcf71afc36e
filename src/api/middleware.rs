//! Middleware, outermost first: `observe` (request id, tracing span, request
//! timeout, metrics, logging of 5xx with their cause), then `auth` (bearer token),
//! then panic catching around the handlers.

use super::error::{ApiError, InternalCause};
use super::state::AppState;
use axum::extract::{Request, State};
use axum::http::{HeaderValue, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;
use tracing::Instrument;

/// The header carrying the request id, both ways.
pub const REQUEST_ID: &str = "x-request-id";

/// The id of the request being served, in its extensions.
#[derive(Clone, Debug)]
pub struct RequestId(pub Arc<str>);

static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// A process-unique id: a per-process prefix (start time) and a counter.
fn new_request_id() -> Arc<str> {
    static PREFIX: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    let prefix = PREFIX.get_or_init(|| {
        let t = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        (t.as_nanos() as u32) ^ std::process::id().rotate_left(16)
    });
    format!(
        "{prefix:08x}-{:06}",
        NEXT_ID.fetch_add(1, Ordering::Relaxed)
    )
    .into()
}

/// Accepts a client's id when it is short printable ASCII, so ids can be traced
/// across services; otherwise makes one.
fn request_id_of(req: &Request) -> Arc<str> {
    req.headers()
        .get(REQUEST_ID)
        .and_then(|v| v.to_str().ok())
        .filter(|s| !s.is_empty() && s.len() <= 64 && s.bytes().all(|b| b.is_ascii_graphic()))
        .map(Arc::from)
        .unwrap_or_else(new_request_id)
}

/// Request id, span, timeout, metrics and logs for every request.
pub async fn observe(State(state): State<AppState>, mut req: Request, next: Next) -> Response {
    let start = Instant::now();
    let id = request_id_of(&req);
    req.extensions_mut().insert(RequestId(id.clone()));
    let method = req.method().clone();
    let route = super::routes::route_template(req.uri().path());
    let span = tracing::info_span!("request", id = %id, method = %method, path = %req.uri().path());
    let limit = state.config.limits.request_timeout;
    let mut resp = match tokio::time::timeout(limit, next.run(req).instrument(span.clone())).await {
        Ok(resp) => resp,
        Err(_) => {
            state.metrics.timed_out();
            ApiError::Timeout { limit }.into_response()
        }
    };
    let status = resp.status();
    let latency = start.elapsed();
    state
        .metrics
        .record(route, method.as_str(), status.as_u16(), latency);
    let _enter = span.enter();
    let ms = latency.as_secs_f64() * 1e3;
    if status.is_server_error() {
        let cause = resp
            .extensions()
            .get::<InternalCause>()
            .map_or("", |c| c.0.as_str());
        tracing::error!(
            status = status.as_u16(),
            latency_ms = ms,
            cause,
            "request failed"
        );
    } else if status.is_client_error() {
        tracing::info!(status = status.as_u16(), latency_ms = ms, "request refused");
    } else {
        // A line per successful request is the largest single cost of a fast request
        // (about 40% of `/v1/evaluate` throughput); `/metrics` counts them anyway.
        tracing::debug!(status = status.as_u16(), latency_ms = ms, "request");
    }
    if let Ok(v) = HeaderValue::from_str(&id) {
        resp.headers_mut().insert(REQUEST_ID, v);
    }
    resp
}

/// Paths that never need the token: liveness and readiness probes, and the viewer's
/// static page and assets (its API calls carry the token).
pub fn is_public(path: &str) -> bool {
    path == "/healthz" || path == "/readyz" || path == "/viewer" || path.starts_with("/viewer/")
}

/// Checks `Authorization: Bearer <token>` (constant time) when a token is set.
pub async fn auth(State(state): State<AppState>, req: Request, next: Next) -> Response {
    if !state.needs_token() || is_public(req.uri().path()) {
        return next.run(req).await;
    }
    let presented = req
        .headers()
        .get(header::AUTHORIZATION)
        .map(|v| v.as_bytes())
        .filter(|v| v.len() > 7 && v[..7].eq_ignore_ascii_case(b"bearer "))
        .map(|v| &v[7..]);
    match presented {
        Some(token) if state.token_matches(token) => next.run(req).await,
        _ => ApiError::Unauthorized.into_response(),
    }
}

/// Answers a panic in a handler as a logged 500 problem.
pub fn panic_response(err: Box<dyn std::any::Any + Send + 'static>) -> Response {
    let msg = err
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| err.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "non-string panic".to_owned());
    ApiError::Internal(format!("panic in handler: {msg}")).into_response()
}
