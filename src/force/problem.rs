//! The inputs of a force-distribution problem: contacts, the load and the options.

use super::{Real, Vec3};

/// One finger contact: where it touches, the true outward surface normal when the
/// object's geometry is known, and the real friction coefficient there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point `p_i`, world frame, metres.
    pub position: Vec3,
    /// True outward unit surface normal `n_i` (need not be normalised; zero is ill-posed).
    pub normal: Option<Vec3>,
    /// Real friction coefficient `mu_i > 0`; the forces are built for `mu_i / safety`.
    pub mu: Real,
    /// How the finger touches: a hard point, or a soft pad that also resists a twist
    /// about the normal (docs/contact-models.md).
    pub model: ContactModel,
}

impl Contact {
    /// A hard point contact (the paper's model) at `position`.
    pub fn point(position: Vec3, normal: Option<Vec3>, mu: Real) -> Self {
        Contact {
            position,
            normal,
            mu,
            model: ContactModel::Point,
        }
    }
}

/// The contact model of one finger (docs/contact-models.md).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum ContactModel {
    /// A hard finger with Coulomb friction: `|F_t| ≤ mu F_n`, no moment.
    #[default]
    Point,
    /// A soft finger: also a torsional moment `tau` about the normal, with the limit
    /// `(|F_t| / mu)² + (|tau| / gamma)² ≤ F_n²`. `gamma ≥ 0` is the torsional
    /// friction length in metres (`(2/3)·mu·a` for a uniformly pressed disc of radius `a`).
    Soft {
        /// The torsional friction length, metres.
        gamma: Real,
    },
}

impl ContactModel {
    /// The torsional friction length: 0 for a point contact.
    #[inline]
    pub fn gamma(&self) -> Real {
        match self {
            ContactModel::Point => 0.0,
            ContactModel::Soft { gamma } => *gamma,
        }
    }
}

/// The load the fingers together must supply (docs/method.md, "Conventions the paper
/// leaves open": the fingers supply the load, they do not resist it):
/// `force` applied at `point`, plus a free `couple`, so that
/// `Σ F_i = force` and `Σ p_i × F_i = point × force + couple`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    /// `f_vec`, newtons.
    pub force: Vec3,
    /// `r`, the point of application, metres.
    pub point: Vec3,
    /// `C`, a free couple, newton-metres.
    pub couple: Vec3,
}

/// Step A variant (paper §2.2); JSON `"I"` or `"II"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// Eqs (2)-(4) then eq (8): zero interaction in the plane normal to the axis.
    #[default]
    I,
    /// Eqs (9)-(12): the planar and axial sub-problems fully decoupled.
    II,
}

/// Step B variant (paper §2.3); JSON in lower case.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interaction {
    /// Every vertex with `n - k` fingers at their bounds; the smallest maximum wins.
    /// Never fails. The default.
    #[default]
    Combinatorial,
    /// Elimination for `n - k = 1`, the paper's pseudo-inverse scheme (`F_1I = 1`) for
    /// `n - k > 1`; the latter often has no positive scale (status `InteractionFailed`).
    Paper,
    /// Extension outside the paper: always the radial direction `d_i = |p_i|`, scaled.
    Radial,
}

/// Evaluation options; the design friction of contact i is `mu_i / safety`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub method: Method,
    pub interaction: Interaction,
    /// Safety factor `>= 1` in practice (`> 0` required): the forces are built for
    /// `mu / safety`, slipping is judged at the real `mu`.
    pub safety: Real,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::I,
            interaction: Interaction::Combinatorial,
            safety: 1.0,
        }
    }
}
