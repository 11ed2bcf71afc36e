//! Force distribution after Kumar & Waldron, *Sub-optimal algorithms for force
//! distribution in multifingered grippers*, with the conventions of
//! `shared/spec/force-distribution.md`: pure maths, no I/O, no allocation in
//! [`evaluate`].
//!
//! INTERFACE CONTRACT (used by `search` and `wire`; add to it, do not rename):
//! - [`Real`], [`Vec3`], [`MAX_CONTACTS`]
//! - [`Contact`], [`Load`], [`Method`], [`Interaction`], [`Options`]
//! - [`evaluate`]`(&[Contact], &Load, &Options) -> Evaluation`
//! - [`Evaluation`] with `status`, `reason`, `axis`, `fingers()`, `max_finger_force`,
//!   `max_interaction`, `residual_force`, `residual_moment`
//! - [`Finger`] fields as below.
//! - `optimal::solve(&[Contact], &Load, &Options, &Evaluation) -> Optimal`

/// The scalar type of all force maths.
pub type Real = f64;
/// A 3-vector in the world frame unless a name says otherwise.
pub type Vec3 = nalgebra::Vector3<Real>;
/// The largest contact set [`evaluate`] accepts.
pub const MAX_CONTACTS: usize = 16;

/// One finger contact: where it touches, the true outward surface normal when the
/// object's geometry is known, and the real friction coefficient there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    pub position: Vec3,
    pub normal: Option<Vec3>,
    pub mu: Real,
}

/// The load the fingers together must supply (spec: "the fingers supply it"):
/// `force` applied at `point`, plus a free `couple`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Load {
    pub force: Vec3,
    pub point: Vec3,
    pub couple: Vec3,
}

/// Step A variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    #[default]
    I,
    II,
}

/// Step B variant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interaction {
    #[default]
    Combinatorial,
    Paper,
    Radial,
}

/// Evaluation options; the design friction of contact i is `mu_i / safety`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub method: Method,
    pub interaction: Interaction,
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

/// Outcome class of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Infeasible,
    IllPosed,
    InteractionFailed,
}

/// The load's wrench axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchAxis {
    pub direction: Vec3,
    /// Point of the axis nearest the world origin.
    pub point: Vec3,
    /// `|f_vec|`.
    pub force: Real,
    /// Moment about the axis, `c`.
    pub moment: Real,
    /// `c / f`.
    pub pitch: Real,
}

/// Per-finger result.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Finger {
    pub force: Vec3,
    pub equilibrating_force: Vec3,
    pub interaction_force: Vec3,
    pub interaction_magnitude: Real,
    pub lower_bound: Real,
    /// `None` when infinite (no compressive normal force but a tangential one).
    pub tan_phi_predicted: Option<Real>,
    /// `None` without a true normal, or when infinite.
    pub tan_phi_actual: Option<Real>,
    /// Compressive normal force on the true normal when known, else on the postulated one.
    pub normal_force: Real,
    /// Whether the finger slips at its real mu on its true normal (`None` without one).
    pub slips: Option<bool>,
}

/// The result of [`evaluate`]. Never contains NaN or infinity.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub status: Status,
    /// A reason a person understands, when `status != Ok`.
    pub reason: Option<&'static str>,
    /// `None` when the load force is zero (ill-posed).
    pub axis: Option<WrenchAxis>,
    pub fingers: arrayvec::ArrayVec<Finger, MAX_CONTACTS>,
    pub max_finger_force: Real,
    pub max_interaction: Real,
    pub residual_force: Real,
    pub residual_moment: Real,
}

impl Evaluation {
    /// The per-finger results, in contact order.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }
}

/// Computes every finger's force for `contacts` under `load` (placeholder until
/// the force core lands).
pub fn evaluate(_contacts: &[Contact], _load: &Load, _options: &Options) -> Evaluation {
    unimplemented!("force core: issue 2")
}

pub mod optimal {
    //! Optimal baselines (LP of the paper, SOCP over true friction cones).
    use super::*;

    /// Optimal baselines for one contact set.
    #[derive(Clone, Debug, PartialEq)]
    pub struct Optimal {
        pub lp_max_interaction: Option<Real>,
        pub socp_max_finger_force: Option<Real>,
        pub socp_sum_normal: Option<Real>,
        pub socp_status: &'static str,
        /// Optimal finger forces of the min-max SOCP, when solved.
        pub socp_forces: Option<Vec<Vec3>>,
    }

    /// Solves the LP and SOCP baselines (placeholder until the force core lands).
    pub fn solve(_c: &[Contact], _l: &Load, _o: &Options, _e: &Evaluation) -> Optimal {
        unimplemented!("force core: issue 2")
    }
}
