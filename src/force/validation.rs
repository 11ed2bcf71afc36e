//! Input checks of [`evaluate`](fn@super::evaluate): everything that makes a problem
//! ill-posed before any maths runs (docs/method.md, "The degenerate-input table").

use super::{Contact, Load, MAX_CONTACTS, Options, Real, Vec3};

/// Reasons for `Status::IllPosed`.
pub mod reason {
    pub const TOO_FEW: &str = "at least 2 contacts are needed";
    pub const TOO_MANY: &str = "more than 16 contacts (MAX_CONTACTS)";
    pub const NON_FINITE: &str = "an input number is not finite (NaN or infinity)";
    pub const MU: &str = "every contact's mu must be positive and finite";
    pub const SAFETY: &str = "the safety factor must be positive and finite";
    pub const NORMAL: &str = "a contact normal has zero (or overflowing) length";
    pub const GAMMA: &str = "every soft contact's gamma (torsional friction length) must be \
         finite and not negative";
    pub const ZERO_FORCE: &str = "the load force is zero, so the load has no wrench axis \
         (the construction of the paper is undefined)";
    pub const COINCIDENT: &str = "all contacts coincide";
    pub const AT_CENTROID: &str = "a contact lies at the contact centroid, so its postulated \
         normal (from the centroid out through the contact) is undefined";
    pub const OVERFLOW: &str = "the input's magnitudes overflow double precision";
}

/// Checks the parts of a problem that need no geometry. Returns the reason it is
/// ill-posed, if it is.
#[inline]
pub fn check(contacts: &[Contact], load: &Load, options: &Options) -> Result<(), &'static str> {
    if (2..=MAX_CONTACTS).contains(&contacts.len()) && all_valid(contacts, load, options) {
        return Ok(());
    }
    first_failure(contacts, load, options)
}

/// One branch-free pass that is true exactly when [`first_failure`] finds nothing: the
/// common case costs a few instructions per number instead of a test and branch each.
/// `x - x` is `0` for a finite `x` and NaN otherwise, so a sum of them is `0` only when
/// every term is finite (a sum of zeros cannot overflow).
#[allow(clippy::eq_op)] // `x - x` on purpose: 0 for finite x, NaN otherwise.
#[inline(always)]
pub(crate) fn all_valid(contacts: &[Contact], load: &Load, options: &Options) -> bool {
    // Per coordinate: each sum is a chain of its own (no reordering of floating-point
    // additions is needed to pack the coordinates into SIMD lanes).
    let zero = |v: &Vec3| v - v;
    let mut nan_v = zero(&load.force) + zero(&load.point) + zero(&load.couple);
    let mut nan = options.safety - options.safety;
    let mut positive = options.safety > 0.0;
    for c in contacts {
        nan_v += zero(&c.position);
        nan += c.mu - c.mu;
        positive &= c.mu > 0.0;
        if let super::ContactModel::Soft { gamma } = c.model {
            nan += gamma - gamma;
            positive &= gamma >= 0.0;
        }
        if let Some(n) = c.normal {
            let len2 = n.norm_squared();
            // A finite, non-zero squared length implies finite components.
            nan += len2 - len2;
            positive &= len2 > 0.0;
        }
    }
    positive && (nan_v.x + nan_v.y + nan_v.z + nan) == 0.0
}

/// The part of [`all_valid`] that the hot path of `evaluate` cannot read off its own
/// numbers: every mu positive and finite, every normal's squared length positive and
/// finite (written to `normal_len2`, zero without a normal), the safety factor
/// positive and finite. Branch-free like [`all_valid`].
#[allow(clippy::eq_op)] // `x - x` on purpose: 0 for finite x, NaN otherwise.
#[inline(always)]
pub(crate) fn mu_and_normals_valid(
    contacts: &[Contact],
    safety: Real,
    normal_len2: &mut [Real],
) -> bool {
    // A sum is finite only if every term is (NaN and infinities propagate); a finite
    // sum may overflow, which makes this say false for a valid input (the caller then
    // asks `check`). The minima need not see NaN (the sum does).
    let (mut sum, mut min_mu, mut min_len2) = (safety, Real::INFINITY, Real::INFINITY);
    for (c, l) in contacts.iter().zip(normal_len2) {
        sum += c.mu;
        min_mu = super::fmin(c.mu, min_mu);
        if let Some(n) = c.normal {
            let len2 = n.norm_squared();
            *l = len2;
            sum += len2;
            min_len2 = super::fmin(len2, min_len2);
        }
    }
    sum - sum == 0.0 && min_mu > 0.0 && min_len2 > 0.0 && safety > 0.0
}

/// The exact reason, in a fixed order: the first contact with a problem wins.
#[cold]
fn first_failure(contacts: &[Contact], load: &Load, options: &Options) -> Result<(), &'static str> {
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
        if let super::ContactModel::Soft { gamma } = c.model
            && !(gamma >= 0.0 && gamma.is_finite())
        {
            return Err(reason::GAMMA);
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
