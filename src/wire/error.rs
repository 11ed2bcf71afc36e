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
    /// The message is put in plain words ([`super::plain`]): serde's are Rust.
    pub fn malformed(pointer: impl Into<String>, message: impl Into<String>) -> Self {
        WireError {
            kind: WireErrorKind::Malformed,
            pointer: pointer.into(),
            message: super::plain::plain(&message.into()),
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

    /// The same error inside a larger document: `prefix` (the pointer of the part that
    /// was read on its own) is put in front of the pointer.
    pub fn nested_in(mut self, prefix: &str) -> Self {
        self.pointer = format!("{prefix}{}", self.pointer);
        self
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

/// Parses `bytes` as JSON into `T`; a failure names the field where it happened as
/// a JSON pointer (`/contacts/2/mu`): a syntax error or a wrong type is malformed.
pub fn parse_json<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, WireError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let pointer = pointer_of(e.path());
        WireError::malformed(pointer, e.into_inner().to_string())
    })?;
    de.end().map_err(|e| {
        WireError::malformed("", format!("trailing characters after the JSON value: {e}"))
    })?;
    Ok(value)
}

/// [`parse_json`] for a request body that must be a JSON object (`what` names it in
/// the message): serde reads a struct from an array of its fields as well, which the
/// contract does not allow.
pub fn parse_object<T: serde::de::DeserializeOwned>(
    bytes: &[u8],
    what: &str,
) -> Result<T, WireError> {
    let first = bytes.iter().find(|b| !b.is_ascii_whitespace());
    let kind = match first {
        Some(b'[') => Some("an array"),
        Some(b'"') => Some("a string"),
        Some(b't' | b'f') => Some("a boolean"),
        Some(b'n') => Some("null"),
        Some(b'-' | b'0'..=b'9') => Some("a number"),
        _ => None,
    };
    match kind {
        Some(kind) => Err(WireError::malformed(
            "",
            format!("{what} is a JSON object, got {kind}"),
        )),
        None => parse_json(bytes),
    }
}

/// The JSON pointer (RFC 6901) of a serde_path_to_error path.
pub fn pointer_of(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => out.push_str(&format!("/{index}")),
            Segment::Map { key } | Segment::Enum { variant: key } => {
                out.push('/');
                out.push_str(&key.replace('~', "~0").replace('/', "~1"));
            }
            Segment::Unknown => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct Inner {
        mu: f64,
    }
    #[derive(serde::Deserialize, Debug)]
    #[allow(dead_code)]
    struct Outer {
        contacts: Vec<Inner>,
    }

    #[test]
    fn pointer_names_the_field() {
        let e = parse_json::<Outer>(br#"{"contacts": [{"mu": 1}, {"mu": "x"}]}"#).unwrap_err();
        assert_eq!(e.pointer, "/contacts/1/mu");
        assert_eq!(e.kind, WireErrorKind::Malformed);
    }

    #[test]
    fn syntax_error_is_malformed() {
        let e = parse_json::<Outer>(b"{").unwrap_err();
        assert_eq!(e.kind, WireErrorKind::Malformed);
        assert!(parse_json::<Outer>(br#"{"contacts": []} x"#).is_err());
    }
}
