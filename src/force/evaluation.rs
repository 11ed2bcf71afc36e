//! What one evaluation answers: every finger's force and friction, the residuals and
//! the status, and the ill-posed answers (docs/method.md, "The degenerate-input table").
//! No heap allocation.

use super::frame;
use super::validation::{self, reason as ill};
use super::wrench_axis::{WrenchAxis, moment_about};
use super::{Contact, Load, MAX_CONTACTS, Options, Real, Vec3};
use arrayvec::ArrayVec;

/// A step-A residual above this fraction of the load (force: of `f`; moment: of
/// `|M| + f · spread`) makes the grasp infeasible.
pub const RESIDUAL_TOL: Real = 1e-6;

/// Reasons for `Status::Infeasible` found after step A.
pub mod reason {
    pub const COLLINEAR: &str = "the contacts are collinear and the load has a moment about \
         their line, which no finger force can supply";
    pub const RESIDUAL: &str = "the equilibrating forces of this method do not balance the load \
         (the residual of the full equilibrium is not zero)";
}

/// Outcome class of one evaluation (its JSON names in snake case: `ill_posed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Forces found; every finger meets its design mu on its postulated normal.
    Ok,
    /// The contacts cannot supply the load (by this method); forces are still reported.
    Infeasible,
    /// The problem is undefined (bad numbers, zero load force, coincident contacts);
    /// no forces are reported.
    IllPosed,
    /// The paper's pseudo-inverse variant found no interaction forces; the
    /// equilibrating forces are reported with zero interaction.
    InteractionFailed,
}

/// Per-finger result, world frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Finger {
    /// `F_i = F_eq,i − F_iI e_i`, exerted by the finger on the object.
    pub force: Vec3,
    /// Step A's `F_eq,i`.
    pub equilibrating_force: Vec3,
    /// `−F_iI e_i` (points inward: a squeeze).
    pub interaction_force: Vec3,
    /// `F_iI ≥ 0`.
    pub interaction_magnitude: Real,
    /// `L_i` of eq (20), for the design mu.
    pub lower_bound: Real,
    /// `None` when infinite (no compressive normal force but a tangential one).
    pub tan_phi_predicted: Option<Real>,
    /// `None` without a true normal, or when infinite.
    pub tan_phi_actual: Option<Real>,
    /// Compressive normal force on the true normal when known, else on the postulated one.
    pub normal_force: Real,
    /// Whether the finger slips at its real mu on its true normal (`None` without one);
    /// for a soft contact, at its real mu and gamma (`friction::grip`).
    pub slips: Option<bool>,
    /// `tau_i`, the torsional moment a soft contact exerts about its true normal (the
    /// postulated one without it), newton-metres; 0 for a point contact.
    pub torsion: Real,
}

/// The result of [`evaluate`](fn@evaluate). Never contains NaN or infinity.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub status: Status,
    /// A reason a person understands, when `status != Ok`.
    pub reason: Option<&'static str>,
    /// `None` when the load force is zero (ill-posed).
    pub axis: Option<WrenchAxis>,
    pub fingers: ArrayVec<Finger, MAX_CONTACTS>,
    /// `max_i |F_i|`, newtons.
    pub max_finger_force: Real,
    /// `max_i F_iI`, newtons.
    pub max_interaction: Real,
    /// `|Σ F_i − f_vec|`, newtons (the whole load when no forces were computed;
    /// zero when the input itself was not finite).
    pub residual_force: Real,
    /// `|Σ p_i × F_i − (r × f_vec + C)|`, newton-metres, about the contact centroid.
    pub residual_moment: Real,
    /// `k = rank E` of eq (16) (0 when not computed); `n − k` is step B's freedom.
    pub interaction_rank: u8,
}

impl Default for Evaluation {
    fn default() -> Self {
        Evaluation::new()
    }
}

impl Evaluation {
    /// The per-finger results, in contact order.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    /// An empty evaluation (ill-posed, no reason yet), to pass to [`evaluate_into`].
    pub fn new() -> Self {
        Evaluation {
            status: Status::IllPosed,
            reason: None,
            axis: None,
            fingers: ArrayVec::new(),
            max_finger_force: 0.0,
            max_interaction: 0.0,
            residual_force: 0.0,
            residual_moment: 0.0,
            interaction_rank: 0,
        }
    }

    pub(super) fn set_ill_posed(
        &mut self,
        reason: &'static str,
        residual_force: Real,
        residual_moment: Real,
    ) {
        let finite = |x: Real| if x.is_finite() { x } else { 0.0 };
        self.status = Status::IllPosed;
        self.reason = Some(reason);
        self.axis = None;
        self.fingers.clear();
        self.max_finger_force = 0.0;
        self.max_interaction = 0.0;
        self.residual_force = finite(residual_force);
        self.residual_moment = finite(residual_moment);
        self.interaction_rank = 0;
    }

    /// Whether every reported number is finite. Branch-free (see
    /// `validation::all_valid`): `x - x` is NaN exactly for a non-finite `x`.
    #[allow(clippy::eq_op)] // `x - x` on purpose: 0 for finite x, NaN otherwise.
    pub(super) fn is_finite(&self) -> bool {
        let v = |v: &Vec3| (v.x - v.x) + (v.y - v.y) + (v.z - v.z);
        let o = |x: Option<Real>| x.map_or(0.0, |x| x - x);
        let s = |x: Real| x - x;
        let mut nan = s(self.max_finger_force)
            + s(self.max_interaction)
            + s(self.residual_force)
            + s(self.residual_moment);
        if let Some(a) = &self.axis {
            nan += v(&a.direction) + v(&a.point) + s(a.force) + s(a.moment);
        }
        for f in &self.fingers {
            nan += v(&f.force)
                + v(&f.equilibrating_force)
                + v(&f.interaction_force)
                + s(f.interaction_magnitude)
                + s(f.lower_bound)
                + o(f.tan_phi_predicted)
                + o(f.tan_phi_actual)
                + s(f.normal_force)
                + s(f.torsion);
        }
        nan == 0.0
    }
}

/// The load's force and moment about the contact centroid, as the residuals of an
/// evaluation that computed no forces.
#[cold]
fn whole_load(contacts: &[Contact], load: &Load) -> (Real, Real) {
    let c = frame::centroid(contacts.iter().map(|c| c.position));
    (load.force.norm(), moment_about(load, &c).norm())
}

/// Writes the ill-posed result of an evaluation whose numbers overflowed.
#[cold]
pub(super) fn overflowed(contacts: &[Contact], load: &Load, out: &mut Evaluation) {
    let (rf, rm) = whole_load(contacts, load);
    out.set_ill_posed(ill::OVERFLOW, rf, rm);
}

/// Writes the ill-posed result when [`validation::check`] refuses the input, and
/// returns whether it did.
#[cold]
#[inline(never)]
pub(super) fn ill_posed_input(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    out: &mut Evaluation,
) -> bool {
    let Err(r) = validation::check(contacts, load, options) else {
        return false;
    };
    let (rf, rm) = if r == ill::NON_FINITE {
        (0.0, 0.0)
    } else {
        whole_load(contacts, load)
    };
    out.set_ill_posed(r, rf, rm);
    true
}
