//! Force distribution after Kumar & Waldron, *Sub-optimal algorithms for force
//! distribution in multifingered grippers*: pure maths, no I/O, no allocation in
//! [`evaluate`](fn@evaluate). The method, the conventions the paper leaves open and the
//! corrections to its printed equations are in docs/method.md; each module's
//! documentation cites the section it implements.
//!
//! The API the rest of the crate builds on (`object`, `hand`, `quality`, `search`,
//! `wire`); new items are added beside these, so callers keep compiling:
//! - [`Real`], [`Vec3`], [`MAX_CONTACTS`]
//! - [`Contact`], [`Load`], [`Method`], [`Interaction`], [`Options`]
//! - [`evaluate`](fn@evaluate)`(&[Contact], &Load, &Options) -> Evaluation`
//! - [`Evaluation`] with `status`, `reason`, `axis`, `fingers()`, `max_finger_force`,
//!   `max_interaction`, `residual_force`, `residual_moment`
//! - [`Finger`] fields as below.
//! - `optimal::solve(&[Contact], &Load, &Options, &Evaluation) -> Optimal`
//!
//! One file per step of the paper: [`wrench_axis`] and [`frame`] (§2.1),
//! [`equilibrating`] (step A, §2.2), [`interaction`] (step B, §2.3), [`friction`],
//! [`evaluate`](mod@evaluate) (all of it; its hot path in `kernel`), [`optimal`] (the LP
//! and SOCP baselines).

// `!(x > 0.0)` is deliberate throughout: it is also true for NaN. Index loops run
// over several parallel fixed-size arrays at once.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod equilibrating;
pub mod evaluate;
pub mod evaluation;
pub mod frame;
pub mod friction;
pub mod interaction;
mod kernel;
pub mod optimal;
pub mod problem;
mod soft;
pub mod validation;
pub mod wrench_axis;

pub use evaluate::{evaluate, evaluate_into, evaluate_with_x_axis};
pub use evaluation::{Evaluation, Finger, RESIDUAL_TOL, Status};
pub use frame::BodyFrame;
pub use optimal::Optimal;
pub use problem::{Contact, ContactModel, Interaction, Load, Method, Options};
pub use wrench_axis::WrenchAxis;

/// The scalar type of all force maths.
pub type Real = f64;
/// A 3-vector in the world frame unless a name says otherwise.
pub type Vec3 = nalgebra::Vector3<Real>;
/// The largest contact set [`evaluate`](fn@evaluate) accepts.
pub const MAX_CONTACTS: usize = 16;

/// `max(a, b)` as one `maxsd`: `f64::max` also orders NaN, which costs a few
/// instructions per call on x86-64. For the hot path, where the operands are finite
/// or a NaN is caught by the finiteness guard either way.
#[inline(always)]
/// `v` as an array, signed zeros made positive (`-0.0 + 0.0 = 0.0`): how every answer
/// writes a vector.
pub fn array(v: &Vec3) -> [Real; 3] {
    [v.x + 0.0, v.y + 0.0, v.z + 0.0]
}

pub(crate) fn fmax(a: Real, b: Real) -> Real {
    if a > b { a } else { b }
}

/// `min(a, b)` as one `minsd`; `b` when `a` is NaN (so a running minimum
/// `m = fmin(x, m)` skips NaN values of `x`).
#[inline(always)]
pub(crate) fn fmin(a: Real, b: Real) -> Real {
    if a < b { a } else { b }
}
