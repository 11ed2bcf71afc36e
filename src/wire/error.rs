//! The one error type of the wire layer: what was wrong with a request and where.

use std::fmt;

/// What kind of client mistake a [`WireError`] is; the HTTP layer maps each to a status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WireErrorKind {
    /// Not JSON at all, or JSON of the wrong shape (wrong type, missing field): HTTP 400.
    Malformed,
    /// Well-formed JSON whose values make no sense (mu <= 0, 1 contact): HTTP 422.
    Invalid,
    /// A referenced object, hand or id does not exist: HTTP 404.
    NotFound,
    /// Over a configured limit (contacts, candidates, triangles): HTTP 413 or 422 by context.
    TooLarge,
}

/// A client mistake in a request, with the JSON pointer (RFC 6901) of the offending
/// field (`""` for the whole document).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WireError {
    pub kind: WireErrorKind,
    /// JSON pointer of the offending field, e.g. `/contacts/2/mu`.
    pub pointer: String,
    /// Lowercase, says what was wrong and what is accepted.
    pub message: String,
}

impl WireError {
    /// A malformed-request error at `pointer`.
    pub fn malformed(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        WireError {
            kind: WireErrorKind::Malformed,
            pointer: pointer.into(),
            message: message.into(),
        }
    }
    /// An invalid-value error at `pointer`.
    pub fn invalid(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        WireError {
            kind: WireErrorKind::Invalid,
            pointer: pointer.into(),
            message: message.into(),
        }
    }
    /// A not-found error at `pointer`.
    pub fn not_found(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        WireError {
            kind: WireErrorKind::NotFound,
            pointer: pointer.into(),
            message: message.into(),
        }
    }
    /// An over-the-limit error at `pointer`.
    pub fn too_large(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        WireError {
            kind: WireErrorKind::TooLarge,
            pointer: pointer.into(),
            message: message.into(),
        }
    }
}

impl fmt::Display for WireError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.pointer.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.pointer, self.message)
        }
    }
}

impl std::error::Error for WireError {}

/// Converts a serde_json error into a malformed-request error, pointing at the
/// field where deserialisation stopped when serde_path_to_error-style paths are not
/// available (line and column are kept in the message).
pub fn from_json_error(err: &serde_json::Error) -> WireError {
    WireError::malformed("", format!("invalid JSON: {err}"))
}
