//! The RFC 9457 problem document of a failed call: what HTTP answers (`crate::api`) and
//! what a batch job writes for a failed item (`super::jobs`), the same document.

use super::error::Error;
use crate::object::LoadErrorKind;
use crate::wire::WireErrorKind;
use serde::Serialize;

/// What a client is told of our own failure; its cause is logged, never sent.
pub const INTERNAL_DETAIL: &str =
    "something went wrong on our side; it is logged under this request's x-request-id";

/// The RFC 9457 problem document (plus `pointer`, the RFC 6901 JSON pointer of the
/// offending field, `""` for the whole request).
#[derive(Clone, Debug, Serialize)]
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

impl Problem {
    /// A problem of `status` and type `urn:graspd:problem:<slug>`, with no pointer.
    pub fn new(status: u16, slug: &str, title: &'static str, detail: String) -> Problem {
        Problem {
            type_: format!("urn:graspd:problem:{slug}"),
            title,
            status,
            detail,
            pointer: String::new(),
            parameter: None,
            code: None,
            file: None,
            location: None,
            hint: None,
        }
    }
}

/// The problem document of `e`.
pub fn of(e: &Error) -> Problem {
    let (status, slug, title) = classify(e);
    let mut problem = Problem::new(status, slug, title, e.to_string());
    match e {
        Error::Request(w) => {
            problem.detail = w.message.clone();
            problem.pointer = w.pointer.clone();
        }
        Error::Load(l) => {
            problem.code = Some(l.kind.code());
            problem.file = l.path.clone();
            problem.location = l.location.clone();
            problem.hint = Some(l.hint());
        }
        Error::TooCostly { pointer, detail } => {
            problem.pointer = pointer.clone();
            problem.detail = detail.clone();
        }
        Error::Internal(_) => problem.detail = INTERNAL_DETAIL.to_owned(),
        _ => {}
    }
    problem
}

/// Status, slug and title of an object load failure: over a limit is 413, every
/// other unusable upload is 422 (it arrived intact; its content makes no sense).
fn load_status(kind: LoadErrorKind) -> (u16, &'static str, &'static str) {
    use LoadErrorKind::*;
    match kind {
        TooLarge | TooManyTriangles => (413, "too-large", "Object over a limit"),
        Empty | UnsupportedFormat | WrongFormat | Truncated | Syntax | NonFinite | BadIndex
        | AllDegenerate | TooSmall | TooBig | BadUnits | UnitsConflict | Xml | NoLinks
        | NoGeometry | MissingFile | PathEscape | BadMass | BadInertia | BadCom
        | BadCreaseAngle | MovingJoint | Disconnected | TooFewPoints | NoVolume | BadDepth
        | BadCamera => (422, "unusable-object", "Object cannot be used"),
    }
}

/// HTTP status, problem slug and title of `e`.
pub fn classify(e: &Error) -> (u16, &'static str, &'static str) {
    use Error as E;
    match e {
        E::Request(e) => match e.kind {
            WireErrorKind::Malformed => (400, "malformed", "Malformed request"),
            WireErrorKind::Invalid => (422, "invalid", "Request values make no sense"),
            WireErrorKind::NotFound => (404, "not-found", "Unknown reference"),
            WireErrorKind::TooLarge => (413, "too-large", "Over a limit"),
        },
        E::Load(e) => load_status(e.kind),
        E::Corrupted { .. } => (500, "corrupted", "Stored record is corrupted"),
        E::ObjectNotFound { .. } => (404, "not-found", "Unknown object"),
        E::HandNotFound { .. } => (404, "not-found", "Unknown hand"),
        E::SceneNotFound { .. } => (404, "not-found", "Unknown scene"),
        E::ReadOnly { .. } => (403, "read-only", "Built in, read-only"),
        E::JobNotFound { .. } => (404, "not-found", "Unknown job"),
        E::JobQueueFull { .. } => (429, "busy", "Job queue full"),
        E::Unavailable { .. } => (503, "unavailable", "Storage unavailable"),
        E::InsufficientStorage { .. } => (507, "insufficient-storage", "Insufficient storage"),
        E::TooCostly { .. } => (422, "too-costly", "Request would cost too much"),
        E::Cancelled => (503, "cancelled", "Request cancelled"),
        E::Internal(_) => (500, "internal", "Internal error"),
    }
}
