//! [`ApiError`]: every way a request can fail, answered as an RFC 9457
//! `application/problem+json` document.
//!
//! The status of each error is chosen in one exhaustive `match` (no `_` arm), so a
//! new domain error variant cannot compile until someone picks its status. Client
//! mistakes carry their message; internal errors answer a generic text and put the
//! real cause in the response extensions, where the `observe` middleware logs it
//! with the request id (the conversion itself has no side effects).

use crate::object::LoadErrorKind;
use crate::service;
use crate::wire::error::{WireError, WireErrorKind};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use std::time::Duration;

/// The media type of every error body.
pub const PROBLEM_JSON: &str = "application/problem+json";

/// A request that could not be answered with a success.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// A service call failed (the request, an upload, a store); see
    /// [`service::Error`].
    #[error("{0}")]
    Service(#[from] service::Error),
    /// A query parameter is missing or has a value outside the accepted set.
    #[error("query parameter {parameter}: {message}")]
    BadQuery { parameter: String, message: String },
    /// The body's `Content-Type` is not one the route accepts.
    #[error("unsupported media type {got:?}; expected {expected}")]
    UnsupportedMediaType {
        expected: &'static str,
        got: Option<String>,
    },
    /// The body is over the route's size limit.
    #[error("request body larger than the limit of {limit} bytes")]
    BodyTooLarge { limit: usize },
    /// The body could not be read (client went away, broken multipart framing).
    #[error("could not read the request body: {0}")]
    BodyUnreadable(String),
    /// No or a wrong bearer token.
    #[error("missing or wrong bearer token")]
    Unauthorized,
    /// No route at this path.
    #[error("no route {path}")]
    RouteNotFound { path: String },
    /// The route exists but not with this method.
    #[error("method {method} not allowed on {path}")]
    MethodNotAllowed { method: String, path: String },
    /// Every CPU slot is busy and the wait queue is full.
    #[error("too many CPU-heavy requests at once; retry after {retry_after} s")]
    Busy { retry_after: u64 },
    /// A CPU slot did not free up within the queue wait.
    #[error("no CPU slot freed within {waited:?}; retry after {retry_after} s")]
    Overloaded { waited: Duration, retry_after: u64 },
    /// The request ran past the configured request timeout.
    #[error("request took longer than the limit of {limit:?}")]
    Timeout { limit: Duration },
    /// The service is starting or shutting down.
    #[error("service is not ready")]
    NotReady,
    /// A bug or an I/O failure on our side. The string is logged, never sent.
    #[error("internal error: {0}")]
    Internal(String),
}

/// The RFC 9457 problem document (plus `pointer`, the RFC 6901 JSON pointer of the
/// offending field, `""` for the whole request).
#[derive(Debug, Serialize)]
pub struct Problem {
    #[serde(rename = "type")]
    pub type_: String,
    pub title: &'static str,
    pub status: u16,
    pub detail: String,
    pub pointer: String,
    /// The query parameter at fault, for query errors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameter: Option<String>,
    /// For object load errors: the stable failure code (`truncated`, `path_escape`...).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub code: Option<&'static str>,
    /// For object load errors: the file inside the upload or bundle.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// For object load errors: where in the file (a line, a triangle, a link).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub location: Option<String>,
    /// How to fix it, when known.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hint: Option<&'static str>,
}

/// Status, slug and title of an object load failure: over a limit is 413, every
/// other unusable upload is 422 (it arrived intact; its content makes no sense).
fn load_status(kind: LoadErrorKind) -> (StatusCode, &'static str, &'static str) {
    use LoadErrorKind::*;
    use StatusCode as S;
    match kind {
        TooLarge | TooManyTriangles => (S::PAYLOAD_TOO_LARGE, "too-large", "Object over a limit"),
        Empty | UnsupportedFormat | Truncated | Syntax | NonFinite | BadIndex | AllDegenerate
        | TooSmall | TooBig | BadUnits | Xml | NoLinks | NoGeometry | MissingFile | PathEscape
        | BadMass | BadInertia | BadCom | BadCreaseAngle | MovingJoint | Disconnected => (
            S::UNPROCESSABLE_ENTITY,
            "unusable-object",
            "Object cannot be used",
        ),
    }
}

impl From<WireError> for ApiError {
    fn from(e: WireError) -> Self {
        ApiError::Service(service::Error::Request(e))
    }
}

/// Status, slug and title of a service error.
fn service_status(e: &service::Error) -> (StatusCode, &'static str, &'static str) {
    use StatusCode as S;
    use service::Error as E;
    match e {
        E::Request(e) => match e.kind {
            WireErrorKind::Malformed => (S::BAD_REQUEST, "malformed", "Malformed request"),
            WireErrorKind::Invalid => (
                S::UNPROCESSABLE_ENTITY,
                "invalid",
                "Request values make no sense",
            ),
            WireErrorKind::NotFound => (S::NOT_FOUND, "not-found", "Unknown reference"),
            WireErrorKind::TooLarge => (S::PAYLOAD_TOO_LARGE, "too-large", "Over a limit"),
        },
        E::Load(e) => load_status(e.kind),
        E::Corrupted { .. } => (
            S::INTERNAL_SERVER_ERROR,
            "corrupted",
            "Stored record is corrupted",
        ),
        E::ObjectNotFound { .. } => (S::NOT_FOUND, "not-found", "Unknown object"),
        E::HandNotFound { .. } => (S::NOT_FOUND, "not-found", "Unknown hand"),
        E::ReadOnly { .. } => (S::FORBIDDEN, "read-only", "Built in, read-only"),
        E::Internal(_) => (S::INTERNAL_SERVER_ERROR, "internal", "Internal error"),
    }
}

/// Internal cause of a 5xx, left in the response extensions for the logger.
#[derive(Clone, Debug)]
pub struct InternalCause(pub String);

impl ApiError {
    /// HTTP status, short problem slug and title of this error.
    pub fn classify(&self) -> (StatusCode, &'static str, &'static str) {
        use StatusCode as S;
        match self {
            ApiError::Service(e) => service_status(e),
            ApiError::BadQuery { .. } => (S::BAD_REQUEST, "bad-query", "Bad query parameter"),
            ApiError::UnsupportedMediaType { .. } => (
                S::UNSUPPORTED_MEDIA_TYPE,
                "media-type",
                "Unsupported media type",
            ),
            ApiError::BodyTooLarge { .. } => (
                S::PAYLOAD_TOO_LARGE,
                "body-too-large",
                "Request body too large",
            ),
            ApiError::BodyUnreadable(_) => (S::BAD_REQUEST, "body-unreadable", "Unreadable body"),
            ApiError::Unauthorized => (S::UNAUTHORIZED, "unauthorized", "Unauthorized"),
            ApiError::RouteNotFound { .. } => (S::NOT_FOUND, "no-route", "No such route"),
            ApiError::MethodNotAllowed { .. } => {
                (S::METHOD_NOT_ALLOWED, "method", "Method not allowed")
            }
            ApiError::Busy { .. } => (S::TOO_MANY_REQUESTS, "busy", "Too many requests"),
            ApiError::Overloaded { .. } => (S::SERVICE_UNAVAILABLE, "overloaded", "Overloaded"),
            ApiError::Timeout { .. } => (S::SERVICE_UNAVAILABLE, "timeout", "Request timed out"),
            ApiError::NotReady => (S::SERVICE_UNAVAILABLE, "not-ready", "Not ready"),
            ApiError::Internal(_) => (S::INTERNAL_SERVER_ERROR, "internal", "Internal error"),
        }
    }

    /// The problem document this error answers with.
    pub fn problem(&self) -> Problem {
        let (status, slug, title) = self.classify();
        let mut extra = (None, None, None, None);
        let (detail, pointer, parameter) = match self {
            ApiError::Service(service::Error::Request(e)) => {
                (e.message.clone(), e.pointer.clone(), None)
            }
            ApiError::Service(service::Error::Load(e)) => {
                extra = (
                    Some(e.kind.code()),
                    e.path.clone(),
                    e.location.clone(),
                    Some(e.hint()),
                );
                (e.to_string(), String::new(), None)
            }
            ApiError::BadQuery { parameter, message } => {
                (message.clone(), String::new(), Some(parameter.clone()))
            }
            // Never leak internals to the client; the cause is logged instead.
            ApiError::Internal(_) | ApiError::Service(service::Error::Internal(_)) => (
                "something went wrong on our side; it is logged under this request's \
                 x-request-id"
                    .to_owned(),
                String::new(),
                None,
            ),
            other => (other.to_string(), String::new(), None),
        };
        Problem {
            type_: format!("urn:graspd:problem:{slug}"),
            title,
            status: status.as_u16(),
            detail,
            pointer,
            parameter,
            code: extra.0,
            file: extra.1,
            location: extra.2,
            hint: extra.3,
        }
    }

    /// Seconds a client should wait before retrying, for the saturated answers.
    fn retry_after(&self) -> Option<u64> {
        match self {
            ApiError::Busy { retry_after } | ApiError::Overloaded { retry_after, .. } => {
                Some(*retry_after)
            }
            ApiError::Timeout { .. } | ApiError::NotReady => Some(1),
            _ => None,
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let problem = self.problem();
        let status =
            StatusCode::from_u16(problem.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        // A Problem holds only strings and integers: serialising it cannot fail.
        let body = serde_json::to_vec(&problem).unwrap_or_default();
        let mut resp = (status, body).into_response();
        let headers = resp.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        if let Some(secs) = self.retry_after() {
            headers.insert(header::RETRY_AFTER, HeaderValue::from(secs));
        }
        if matches!(self, ApiError::Unauthorized) {
            headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        }
        match self {
            ApiError::Internal(cause)
            | ApiError::Service(
                service::Error::Internal(cause) | service::Error::Corrupted { cause, .. },
            ) => {
                resp.extensions_mut().insert(InternalCause(cause));
            }
            _ => {}
        }
        resp
    }
}
