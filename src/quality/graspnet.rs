//! The GraspNet-1Billion friction score (docs/quality.md, "GraspNet score").

use super::{QualityParams, force_closure, wrench};
use crate::force::{Contact, ContactModel, Real};

/// The friction coefficients GraspNet-1Billion tries, ascending.
pub const GRASPNET_MUS: [Real; 6] = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2];

/// The contact with friction `mu`; a soft contact's torsional friction length scales with
/// it (`gamma · mu / contact.mu`, as a pressed disc's `(2/3) mu a` does), and is kept as is
/// when the contact's own `mu` is 0.
pub fn with_mu(c: &Contact, mu: Real) -> Contact {
    let model = match c.model {
        ContactModel::Point => ContactModel::Point,
        ContactModel::Soft { gamma } => ContactModel::Soft {
            gamma: if c.mu > 0.0 { gamma * mu / c.mu } else { gamma },
        },
    };
    Contact { mu, model, ..*c }
}

/// The smallest of [`GRASPNET_MUS`] at which the grasp, every contact's `mu` replaced by it,
/// is force closure; `None` when none is (GraspNet's -1). Force closure only grows with `mu`
/// (every pyramid and torsion bound grows), so this is the threshold GraspNet's descending
/// scan finds. `None` too for contacts or parameters that [`evaluate`](super::evaluate)
/// would reject.
pub fn graspnet_score(contacts: &[Contact], params: &QualityParams) -> Option<Real> {
    // The contacts as given must be valid: replacing a bad mu must not hide it.
    if params.validate().is_err() || contacts.iter().any(|c| wrench::check_contact(c).is_err()) {
        return None;
    }
    let mut scaled = contacts.to_vec();
    GRASPNET_MUS.into_iter().find(|&mu| {
        for (s, c) in scaled.iter_mut().zip(contacts) {
            *s = with_mu(c, mu);
        }
        force_closure(&scaled, params)
    })
}
