//! The whole sub-optimal method for one contact set: wrench axis, body frame,
//! step A, step B, friction, residuals, status. No heap allocation.

use super::equilibrating;
use super::frame::{self, BodyFrame};
use super::friction;
use super::interaction::{self, Rank};
use super::validation::{self, reason as ill};
use super::wrench_axis::{WrenchAxis, moment_about};
use super::{Contact, Interaction, Load, MAX_CONTACTS, Options, Real, Vec3};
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

/// Outcome class of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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

impl Status {
    /// The wire name: `"ok" | "infeasible" | "ill_posed" | "interaction_failed"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Infeasible => "infeasible",
            Status::IllPosed => "ill_posed",
            Status::InteractionFailed => "interaction_failed",
        }
    }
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

impl Evaluation {
    /// The per-finger results, in contact order.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    fn ill_posed(reason: &'static str, residual_force: Real, residual_moment: Real) -> Self {
        let finite = |x: Real| if x.is_finite() { x } else { 0.0 };
        Evaluation {
            status: Status::IllPosed,
            reason: Some(reason),
            axis: None,
            fingers: ArrayVec::new(),
            max_finger_force: 0.0,
            max_interaction: 0.0,
            residual_force: finite(residual_force),
            residual_moment: finite(residual_moment),
            interaction_rank: 0,
        }
    }

    fn is_finite(&self) -> bool {
        let v = |v: &Vec3| v.iter().all(|x| x.is_finite());
        let o = |x: Option<Real>| x.is_none_or(|x| x.is_finite());
        self.axis.is_none_or(|a| {
            v(&a.direction) && v(&a.point) && a.force.is_finite() && a.moment.is_finite()
        }) && self.fingers.iter().all(|f| {
            v(&f.force)
                && v(&f.equilibrating_force)
                && v(&f.interaction_force)
                && f.interaction_magnitude.is_finite()
                && f.lower_bound.is_finite()
                && o(f.tan_phi_predicted)
                && o(f.tan_phi_actual)
                && f.normal_force.is_finite()
        }) && self.max_finger_force.is_finite()
            && self.max_interaction.is_finite()
            && self.residual_force.is_finite()
            && self.residual_moment.is_finite()
    }
}

/// Computes every finger's force for `contacts` under `load` by the sub-optimal
/// method of Kumar & Waldron: the fingers supply the load,
/// `Σ F_i = f_vec`, `Σ p_i × F_i = r × f_vec + C`. Never panics, never allocates;
/// an undefined problem comes back as `Status::IllPosed` with its reason.
pub fn evaluate(contacts: &[Contact], load: &Load, options: &Options) -> Evaluation {
    evaluate_with_x_axis(contacts, load, options, None)
}

/// Like [`evaluate`], with `X_B` the part of `x_axis` perpendicular to the wrench
/// axis instead of the spec's default (world results do not depend on it; a hint
/// parallel to the axis falls back to the default).
pub fn evaluate_with_x_axis(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
) -> Evaluation {
    let whole_load = || {
        let c = frame::centroid(contacts.iter().map(|c| c.position));
        (load.force.norm(), moment_about(load, &c).norm())
    };
    if let Err(r) = validation::check(contacts, load, options) {
        let (rf, rm) = if r == ill::NON_FINITE {
            (0.0, 0.0)
        } else {
            whole_load()
        };
        return Evaluation::ill_posed(r, rf, rm);
    }
    let ev = evaluate_checked(contacts, load, options, x_axis);
    if ev.is_finite() {
        ev
    } else {
        let (rf, rm) = whole_load();
        Evaluation::ill_posed(ill::OVERFLOW, rf, rm)
    }
}

fn evaluate_checked(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
) -> Evaluation {
    let n = contacts.len();
    let centroid = frame::centroid(contacts.iter().map(|c| c.position));
    let m_centroid = moment_about(load, &centroid);
    let Some((axis, q_local)) = WrenchAxis::about(load, &centroid) else {
        let r = if load.force == Vec3::zeros() {
            ill::ZERO_FORCE
        } else {
            ill::OVERFLOW
        };
        return Evaluation::ill_posed(r, load.force.norm(), m_centroid.norm());
    };
    let frame = x_axis
        .and_then(|h| BodyFrame::with_x_hint(centroid, axis.direction, h))
        .unwrap_or_else(|| BodyFrame::new(centroid, axis.direction));

    // Body-frame contacts, their distances d_i and postulated normals e_i (eq (15)).
    let mut p = [Vec3::zeros(); MAX_CONTACTS];
    let mut d = [0.0; MAX_CONTACTS];
    let mut e = [Vec3::zeros(); MAX_CONTACTS];
    let mut spread: Real = 0.0;
    for i in 0..n {
        p[i] = frame.point_to_body(&contacts[i].position);
        d[i] = p[i].norm();
        spread = spread.max(d[i]);
    }
    if !(spread > 0.0) {
        return Evaluation::ill_posed(ill::COINCIDENT, axis.force, m_centroid.norm());
    }
    for i in 0..n {
        if !(d[i] > 1e-9 * spread) {
            return Evaluation::ill_posed(ill::AT_CENTROID, axis.force, m_centroid.norm());
        }
        e[i] = p[i] / d[i];
    }

    // Step A.
    let (xs, ys) = (frame.x.dot(&q_local), frame.y.dot(&q_local));
    let mut feq = [Vec3::zeros(); MAX_CONTACTS];
    let mut status = Status::Ok;
    let mut why = None;
    let (f, c) = (axis.force, axis.moment);
    if let Err(r) =
        equilibrating::equilibrating(&p[..n], xs, ys, f, c, options.method, &mut feq[..n])
    {
        status = Status::Infeasible;
        why = Some(r);
    }

    // Step B.
    let mut lower = [0.0; MAX_CONTACTS];
    for i in 0..n {
        lower[i] = interaction::lower_bound(&feq[i], &e[i], contacts[i].mu / options.safety);
    }
    let rank = interaction::rank(&e[..n]);
    let mut fi = [0.0; MAX_CONTACTS];
    if n - rank.k() == 1 || options.interaction == Interaction::Radial {
        interaction::scale_direction(&d[..n], &lower[..n], &mut fi[..n]);
    } else {
        match options.interaction {
            Interaction::Paper => {
                if let Err(r) = interaction::paper(&e[..n], &lower[..n], &mut fi[..n]) {
                    if status == Status::Ok {
                        status = Status::InteractionFailed;
                        why = Some(r);
                    }
                }
            }
            _ => {
                if !interaction::combinatorial(&e[..n], &lower[..n], &rank, &mut fi[..n]) {
                    interaction::scale_direction(&d[..n], &lower[..n], &mut fi[..n]);
                }
            }
        }
    }

    // Totals in the world frame, residual about the centroid.
    let mut fingers = ArrayVec::<Finger, MAX_CONTACTS>::new();
    let (mut sum_f, mut sum_m) = (Vec3::zeros(), Vec3::zeros());
    let (mut max_f, mut max_i): (Real, Real) = (0.0, 0.0);
    let mut e_world = [Vec3::zeros(); MAX_CONTACTS];
    for i in 0..n {
        let ew = frame.vector_to_world(&e[i]);
        let eq = frame.vector_to_world(&feq[i]);
        let int = ew * -fi[i];
        let total = eq + int;
        sum_f += total;
        sum_m += (contacts[i].position - centroid).cross(&total);
        max_f = max_f.max(total.norm());
        max_i = max_i.max(fi[i]);
        e_world[i] = ew;
        fingers.push(Finger {
            force: total,
            equilibrating_force: eq,
            interaction_force: int,
            interaction_magnitude: fi[i],
            lower_bound: lower[i],
            ..Finger::default()
        });
    }
    let residual_force = (sum_f - load.force).norm();
    let residual_moment = (sum_m - m_centroid).norm();
    if status == Status::Ok
        && (residual_force > RESIDUAL_TOL * f
            || residual_moment > RESIDUAL_TOL * (m_centroid.norm() + f * spread))
    {
        status = Status::Infeasible;
        why = Some(match rank {
            Rank::One { dir } if m_centroid.dot(&dir).abs() > RESIDUAL_TOL * m_centroid.norm() => {
                reason::COLLINEAR
            }
            _ => reason::RESIDUAL,
        });
    }

    // Friction: predicted on e_i, actual on the true normal.
    let zero_tol = 1e-12 * max_f;
    for (i, finger) in fingers.iter_mut().enumerate() {
        let predicted = friction::resolve(&finger.force, &e_world[i], zero_tol);
        finger.tan_phi_predicted = predicted.tan_phi;
        finger.normal_force = predicted.normal_force;
        if let Some(nrm) = contacts[i].normal {
            let actual = friction::resolve(&finger.force, &(nrm / nrm.norm()), zero_tol);
            finger.tan_phi_actual = actual.tan_phi;
            finger.normal_force = actual.normal_force;
            finger.slips = Some(friction::slips(actual.tan_phi, contacts[i].mu));
        }
    }

    Evaluation {
        status,
        reason: why,
        axis: Some(axis),
        fingers,
        max_finger_force: max_f,
        max_interaction: max_i,
        residual_force,
        residual_moment,
        interaction_rank: rank.k() as u8,
    }
}
