//! The contact model on the wire: `"point"` or `"soft"` with its torsional friction
//! length `gamma` (docs/contact-models.md).

use crate::force::{ContactModel, Real};
pub use crate::hand::ContactKind;
use crate::wire::WireError;

/// Builds a contact model from a requested `model` and `gamma`, each optional, with
/// `default` when neither is given. A `gamma` alone means a soft contact; `"soft"`
/// without a `gamma` takes `default_gamma` if there is one (a hand's pad), and is an
/// error naming `pointer`/gamma otherwise. Errors name the field at `pointer` (the
/// object holding `model` and `gamma`) and say what would be valid.
pub fn resolve_model(
    pointer: &str,
    model: Option<ContactKind>,
    gamma: Option<Real>,
    default: ContactModel,
    default_gamma: Option<Real>,
    gamma_field: &str,
) -> Result<ContactModel, WireError> {
    if let Some(g) = gamma
        && !(g >= 0.0 && g.is_finite())
    {
        return Err(WireError::invalid(
            format!("{pointer}/{gamma_field}"),
            format!("{gamma_field} must be a finite length >= 0 in metres, got {g}"),
        ));
    }
    match (model, gamma) {
        (None, None) => Ok(default),
        (Some(ContactKind::Point), Some(_)) => Err(WireError::invalid(
            format!("{pointer}/{gamma_field}"),
            format!(
                "{gamma_field} is the torsional friction length of a soft contact; a point contact has none (drop it, or set the model to \"soft\")"
            ),
        )),
        (Some(ContactKind::Point), None) => Ok(ContactModel::Point),
        (_, Some(gamma)) => Ok(ContactModel::Soft { gamma }),
        (Some(ContactKind::Soft), None) => match default_gamma.or(match default {
            ContactModel::Soft { gamma } => Some(gamma),
            ContactModel::Point => None,
        }) {
            Some(gamma) => Ok(ContactModel::Soft { gamma }),
            None => Err(WireError::invalid(
                format!("{pointer}/{gamma_field}"),
                format!(
                    "a soft contact needs {gamma_field}, its torsional friction length in metres: (2/3)·mu·a for a pad pressed over a disc of radius a (docs/contact-models.md)"
                ),
            )),
        },
    }
}

/// A `min_pad_overlap` at `pointer`, checked: a share from 0 to 1; absent, the default
/// ([`MIN_PAD_OVERLAP`](crate::hand::close::MIN_PAD_OVERLAP)).
pub fn min_pad_overlap(pointer: &str, value: Option<Real>) -> Result<Real, WireError> {
    match value {
        None => Ok(crate::hand::close::MIN_PAD_OVERLAP),
        Some(v) if (0.0..=1.0).contains(&v) => Ok(v),
        Some(v) => Err(WireError::invalid(
            pointer,
            format!("must be a share of the pad face from 0 to 1, got {v}"),
        )),
    }
}
