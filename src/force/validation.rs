//! Input checks of [`evaluate`](fn@super::evaluate): everything that makes a problem
//! ill-posed before any maths runs.

use super::{Contact, Load, MAX_CONTACTS, Options};

/// Reasons for `Status::IllPosed`.
pub mod reason {
    pub const TOO_FEW: &str = "at least 2 contacts are needed";
    pub const TOO_MANY: &str = "more than 16 contacts (MAX_CONTACTS)";
    pub const NON_FINITE: &str = "an input number is not finite (NaN or infinity)";
    pub const MU: &str = "every contact's mu must be positive and finite";
    pub const SAFETY: &str = "the safety factor must be positive and finite";
    pub const NORMAL: &str = "a contact normal has zero (or overflowing) length";
    pub const ZERO_FORCE: &str = "the load force is zero, so the load has no wrench axis \
         (the construction of the paper is undefined)";
    pub const COINCIDENT: &str = "all contacts coincide";
    pub const AT_CENTROID: &str = "a contact lies at the contact centroid, so its postulated \
         normal (from the centroid out through the contact) is undefined";
    pub const OVERFLOW: &str = "the input's magnitudes overflow double precision";
}

/// Checks the parts of a problem that need no geometry. Returns the reason it is
/// ill-posed, if it is.
pub fn check(contacts: &[Contact], load: &Load, options: &Options) -> Result<(), &'static str> {
    if contacts.len() < 2 {
        return Err(reason::TOO_FEW);
    }
    if contacts.len() > MAX_CONTACTS {
        return Err(reason::TOO_MANY);
    }
    let finite = |v: &super::Vec3| v.iter().all(|x| x.is_finite());
    for c in contacts {
        if !finite(&c.position) || c.normal.is_some_and(|n| !finite(&n)) {
            return Err(reason::NON_FINITE);
        }
        if !(c.mu > 0.0 && c.mu.is_finite()) {
            return Err(reason::MU);
        }
        if let Some(n) = c.normal {
            let len2 = n.norm_squared();
            if !(len2 > 0.0 && len2.is_finite()) {
                return Err(reason::NORMAL);
            }
        }
    }
    if !finite(&load.force) || !finite(&load.point) || !finite(&load.couple) {
        return Err(reason::NON_FINITE);
    }
    if !(options.safety > 0.0 && options.safety.is_finite()) {
        return Err(reason::SAFETY);
    }
    Ok(())
}
