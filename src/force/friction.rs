//! Friction at a contact: `tan φ = |F_t| / F_n` on a given outward normal
//! (docs/method.md, "Friction: predicted and actual").

use super::{Real, Vec3};

/// A force resolved on an outward unit normal `n`: `F_n = −F · n` (compressive),
/// `F_t = F + F_n n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// `|F_t| / F_n`; `None` when infinite (`F_n ≤ 0` with a non-zero force: the
    /// finger would slip at any friction, or pulls).
    pub tan_phi: Option<Real>,
    /// `F_n`, positive when the finger pushes.
    pub normal_force: Real,
    /// `|F_t|`.
    pub tangential_force: Real,
}

/// Resolves `force` on the outward unit normal `normal`.
///
/// # Arguments
/// - `zero_tol`: a force with both parts below this (newtons) is no force at all,
///   `tan φ = 0` (not 0/0).
#[inline]
pub fn resolve(force: &Vec3, normal: &Vec3, zero_tol: Real) -> Friction {
    let fn_ = -force.dot(normal);
    let ft = (force + normal * fn_).norm();
    from_parts(fn_, ft, zero_tol)
}

/// Builds the friction of a force with compressive normal part `fn_` and tangential
/// magnitude `ft` (see [`resolve`], which resolves a force first).
#[inline]
pub fn from_parts(fn_: Real, ft: Real, zero_tol: Real) -> Friction {
    let tan_phi = if ft <= zero_tol && fn_.abs() <= zero_tol {
        Some(0.0)
    } else {
        tan_phi(fn_, ft)
    };
    Friction {
        tan_phi,
        normal_force: fn_,
        tangential_force: ft,
    }
}

/// `tan φ = F_t / F_n` of a force that is not zero (see [`from_parts`]): `None` when
/// infinite (`F_n ≤ 0`, or the quotient overflows).
#[inline]
pub fn tan_phi(fn_: Real, ft: Real) -> Option<Real> {
    if fn_ > 0.0 {
        Some(ft / fn_).filter(|t| t.is_finite())
    } else {
        None
    }
}

/// [`tan_phi`] given `inv_fn = 1 / F_n` as well: `F_t · (1 / F_n)`, the quotient
/// itself where that product is not finite (`1 / F_n` overflows for a subnormal `F_n`).
/// Equal to [`tan_phi`] up to round-off.
#[inline]
pub fn tan_phi_inv(fn_: Real, inv_fn: Real, ft: Real) -> Option<Real> {
    if fn_ > 0.0 {
        let t = ft * inv_fn;
        if t.is_finite() {
            Some(t)
        } else {
            Some(ft / fn_).filter(|t| t.is_finite())
        }
    } else {
        None
    }
}

/// The round-off a finger may use past its friction limit and still hold, relative:
/// a finger built exactly at its limit must not be called slipping.
pub const SLIP_TOLERANCE: Real = 1e-9;

/// Whether a point contact with `tan_phi` slips at friction `mu` (the rule of
/// [`Grip::slips`] without the division by `mu`).
#[inline]
pub fn slips(tan_phi: Option<Real>, mu: Real) -> bool {
    tan_phi.is_none_or(|t| t > mu * (1.0 + SLIP_TOLERANCE))
}

/// How much of its friction a finger uses, and how much it has to spare
/// (docs/contact-models.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grip {
    /// The left-hand side over the right of the finger's limit, 1 at the limit. A
    /// point contact's limit is `|F_t| ≤ mu F_n`, so this is `tan φ / mu`; a soft
    /// contact's is `(|F_t| / mu)² + (|tau| / gamma)² ≤ F_n²`, so this is
    /// `sqrt((tan φ / mu)² + (tau / (gamma F_n))²)`. `None` when infinite (no
    /// compressive normal force, or a torsion with `gamma = 0`).
    pub usage: Option<Real>,
    /// The friction to spare in the units of `mu`, `mu (1 − usage)`: exactly
    /// `mu − tan φ` without torsion. Negative when the finger slips.
    pub margin: Option<Real>,
}

impl Grip {
    /// Whether the finger slips: usage above 1 by more than [`SLIP_TOLERANCE`], or
    /// infinite.
    #[inline]
    pub fn slips(&self) -> bool {
        self.usage.is_none_or(|u| u > 1.0 + SLIP_TOLERANCE)
    }
}

/// The [`Grip`] of a finger with friction `tan_phi` and compressive `normal_force` on
/// its true normal and a moment `torsion` about it (0 for a point contact).
#[inline]
pub fn grip(
    tan_phi: Option<Real>,
    normal_force: Real,
    torsion: Real,
    mu: Real,
    gamma: Real,
) -> Grip {
    let Some(tan_phi) = tan_phi else {
        return Grip {
            usage: None,
            margin: None,
        };
    };
    if torsion == 0.0 {
        return Grip {
            usage: Some(tan_phi / mu).filter(|u| u.is_finite()),
            margin: Some(mu - tan_phi),
        };
    }
    if !(normal_force > 0.0 && gamma > 0.0) {
        return Grip {
            usage: None,
            margin: None,
        };
    }
    let usage = (tan_phi / mu).hypot(torsion.abs() / (gamma * normal_force));
    if !usage.is_finite() {
        return Grip {
            usage: None,
            margin: None,
        };
    }
    Grip {
        usage: Some(usage),
        margin: Some(mu * (1.0 - usage)),
    }
}
