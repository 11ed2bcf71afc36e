//! Why a URDF cannot describe a hand, and which field of the `urdf` block says so.

/// The field of the `urdf` block an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UrdfField {
    /// `xml`: it does not parse, or its tree is broken.
    Xml,
    /// `base_link`.
    BaseLink,
    /// `tcp_link`.
    TcpLink,
    /// `fingertip_links[i]`.
    FingertipLink(usize),
}

/// Why a URDF cannot describe the hand, and which field says so.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct UrdfError {
    /// The field at fault.
    pub field: UrdfField,
    /// Lowercase; says what is wrong and what would do.
    pub message: String,
}

/// The error of `field`, saying `message`.
pub(super) fn err(field: UrdfField, message: impl Into<String>) -> UrdfError {
    UrdfError {
        field,
        message: message.into(),
    }
}
