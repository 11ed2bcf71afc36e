//! [`ApiError`]: every way a request can fail, answered as an RFC 9457
//! `application/problem+json` document.
//!
//! The status of each error is chosen in one exhaustive `match` (no `_` arm), so a
//! new domain error variant cannot compile until someone picks its status. Client
//! mistakes carry their message; internal errors answer a generic text and put the
//! real cause in the response extensions, where the `observe` middleware logs it
//! with the request id (the conversion itself has no side effects).

use crate::service;
pub use crate::service::problem::Problem;
use crate::wire::error::WireError;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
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
    #[error("unsupported media type {}; expected {expected}", .got.as_deref().map_or("(none given)".to_owned(), |m| format!("{m:?}")))]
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
    /// The service is starting or shutting down, or its store or queue is down.
    #[error("service is not ready: {why}")]
    NotReady {
        /// Which.
        why: &'static str,
    },
    /// A bug or an I/O failure on our side. The string is logged, never sent.
    #[error("internal error: {0}")]
    Internal(String),
}

impl From<WireError> for ApiError {
    fn from(e: WireError) -> Self {
        ApiError::Service(service::Error::Request(e))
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
            ApiError::Service(e) => {
                let (status, slug, title) = service::problem::classify(e);
                (
                    StatusCode::from_u16(status).unwrap_or(S::INTERNAL_SERVER_ERROR),
                    slug,
                    title,
                )
            }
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
            ApiError::NotReady { .. } => (S::SERVICE_UNAVAILABLE, "not-ready", "Not ready"),
            ApiError::Internal(_) => (S::INTERNAL_SERVER_ERROR, "internal", "Internal error"),
        }
    }

    /// The problem document this error answers with.
    pub fn problem(&self) -> Problem {
        if let ApiError::Service(e) = self {
            return service::problem::of(e);
        }
        let (status, slug, title) = self.classify();
        let (detail, parameter) = match self {
            ApiError::BadQuery { parameter, message } => (message.clone(), Some(parameter.clone())),
            // Never leak internals to the client; the cause is logged instead.
            ApiError::Internal(_) => (service::problem::INTERNAL_DETAIL.to_owned(), None),
            other => (other.to_string(), None),
        };
        Problem {
            parameter,
            ..Problem::new(status.as_u16(), slug, title, detail)
        }
    }

    /// Seconds a client should wait before retrying, for the saturated answers.
    fn retry_after(&self) -> Option<u64> {
        match self {
            ApiError::Busy { retry_after } | ApiError::Overloaded { retry_after, .. } => {
                Some(*retry_after)
            }
            ApiError::Timeout { .. } | ApiError::NotReady { .. } => Some(1),
            // A job takes a while: look again in a few seconds.
            ApiError::Service(service::Error::JobQueueFull { .. }) => Some(5),
            // The store's or the queue's client has already retried for a few seconds.
            ApiError::Service(service::Error::Unavailable { .. }) => Some(2),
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
                service::Error::Internal(cause)
                | service::Error::Corrupted { cause, .. }
                | service::Error::Unavailable { cause, .. }
                | service::Error::InsufficientStorage { cause, .. },
            ) => {
                resp.extensions_mut().insert(InternalCause(cause));
            }
            _ => {}
        }
        resp
    }
}
