//! Body and query readers that answer every failure as a problem document: the
//! media type is checked first (415), then the size (413, from `Content-Length`
//! when given, else while streaming), so no handler sees an unchecked body.

use super::error::ApiError;
use super::state::AppState;
use axum::body::{Body, Bytes};
use axum::extract::{FromRequest, Request};
use axum::http::{HeaderMap, Uri, header};
use http_body_util::{BodyExt, LengthLimitError, Limited};
use std::collections::HashMap;
use std::time::Duration;

/// The body of a JSON route, read whole within the JSON size limit.
pub struct JsonBody(pub Bytes);

impl FromRequest<AppState> for JsonBody {
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, ApiError> {
        let (parts, body) = req.into_parts();
        require_json(&parts.headers)?;
        let bytes = read_body(&parts.headers, body, state.config.limits.json_body_bytes).await?;
        Ok(JsonBody(bytes))
    }
}

/// The `Content-Type` header's media type, lowercase, without parameters.
pub fn media_type(headers: &HeaderMap) -> Option<String> {
    let v = headers.get(header::CONTENT_TYPE)?.to_str().ok()?;
    Some(
        v.split(';')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase(),
    )
}

/// Accepts `application/json` and any `application/*+json`.
pub fn require_json(headers: &HeaderMap) -> Result<(), ApiError> {
    match media_type(headers) {
        Some(m)
            if m == "application/json"
                || (m.starts_with("application/") && m.ends_with("+json")) =>
        {
            Ok(())
        }
        got => Err(ApiError::UnsupportedMediaType {
            expected: "application/json",
            got,
        }),
    }
}

/// Most bytes of a refused body read and thrown away before answering 413.
const DRAIN_BYTES: usize = 8 << 20;
/// Longest time spent throwing a refused body away.
const DRAIN_TIME: Duration = Duration::from_secs(2);

/// The body length a request declares in `Content-Length`, if any.
pub fn declared_length(headers: &HeaderMap) -> Option<u64> {
    headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok())
}

/// Reads and throws away a body refused from its declared length, so that the client
/// reads the 413: a server that closes the connection with unread data in it makes the
/// kernel answer with a reset, and a client still sending its body then often sees the
/// reset instead of the answer. Bounded by [`DRAIN_BYTES`] and [`DRAIN_TIME`]; a client
/// that sent `Expect: 100-continue` is waiting for the answer and sends nothing, so its
/// body is not asked for.
pub async fn drain_refused(headers: &HeaderMap, body: Body) {
    let expects_continue = headers
        .get(header::EXPECT)
        .is_some_and(|v| v.as_bytes().eq_ignore_ascii_case(b"100-continue"));
    let small_enough = declared_length(headers).is_some_and(|n| n <= DRAIN_BYTES as u64);
    if !expects_continue && small_enough {
        let _ = tokio::time::timeout(DRAIN_TIME, Limited::new(body, DRAIN_BYTES).collect()).await;
    }
}

/// Reads `body` whole, answering [`ApiError::BodyTooLarge`] past `limit` bytes.
pub async fn read_body(headers: &HeaderMap, body: Body, limit: usize) -> Result<Bytes, ApiError> {
    if declared_length(headers).is_some_and(|n| n > limit as u64) {
        drain_refused(headers, body).await;
        return Err(ApiError::BodyTooLarge { limit });
    }
    match Limited::new(body, limit).collect().await {
        Ok(collected) => Ok(collected.to_bytes()),
        Err(e) if e.downcast_ref::<LengthLimitError>().is_some() => {
            Err(ApiError::BodyTooLarge { limit })
        }
        Err(e) => Err(ApiError::BodyUnreadable(e.to_string())),
    }
}

/// The query string as a map; a malformed encoding is a 400 naming the query.
pub fn query_map(uri: &Uri) -> Result<HashMap<String, String>, ApiError> {
    axum::extract::Query::<HashMap<String, String>>::try_from_uri(uri)
        .map(|q| q.0)
        .map_err(|e| ApiError::BadQuery {
            parameter: String::new(),
            message: e.body_text(),
        })
}

/// Whether `Accept` ranks one of `media` above JSON (JSON wins ties and is the answer
/// when `Accept` is missing or names neither).
pub fn prefers(headers: &HeaderMap, media: &[&str]) -> bool {
    let Some(accept) = headers.get(header::ACCEPT).and_then(|v| v.to_str().ok()) else {
        return false;
    };
    let (mut wanted, mut json) = (0.0f64, 0.0f64);
    for range in accept.split(',') {
        let mut fields = range.split(';');
        let name = fields.next().unwrap_or("").trim().to_ascii_lowercase();
        let q = fields
            .filter_map(|p| p.trim().strip_prefix("q="))
            .find_map(|q| q.trim().parse::<f64>().ok())
            .filter(|q| q.is_finite())
            .unwrap_or(1.0);
        if media.contains(&name.as_str()) {
            wanted = wanted.max(q);
        } else if matches!(name.as_str(), "application/json" | "application/*" | "*/*") {
            json = json.max(q);
        }
    }
    wanted > 0.0 && wanted > json
}
