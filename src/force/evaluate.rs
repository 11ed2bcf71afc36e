//! The whole sub-optimal method for one contact set: its entry points, which dispatch
//! on the number of contacts and the contact model (docs/method.md, "The two steps");
//! the result types are in `evaluation.rs`, the hot path itself in `kernel.rs`.
//! No heap allocation.

use super::evaluation::{Evaluation, ill_posed_input, overflowed};
use super::kernel;
use super::soft;
use super::{Contact, Load, MAX_CONTACTS, Options, Vec3};

/// Computes every finger's force for `contacts` under `load` by the sub-optimal
/// method of Kumar & Waldron: the fingers supply the load,
/// `Σ F_i = f_vec`, `Σ p_i × F_i = r × f_vec + C`. Never panics, never allocates;
/// an undefined problem comes back as `Status::IllPosed` with its reason.
pub fn evaluate(contacts: &[Contact], load: &Load, options: &Options) -> Evaluation {
    let mut out = Evaluation::new();
    evaluate_into(contacts, load, options, None, &mut out);
    out
}

/// Like [`evaluate`](fn@evaluate), with `X_B` the part of `x_axis` perpendicular to the wrench
/// axis instead of the default least-aligned world axis (docs/method.md, "Conventions
/// the paper leaves open"; world results do not depend on it; a hint parallel to the
/// axis falls back to the default).
pub fn evaluate_with_x_axis(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
) -> Evaluation {
    let mut out = Evaluation::new();
    evaluate_into(contacts, load, options, x_axis, &mut out);
    out
}

/// Like [`evaluate`](fn@evaluate), writing into `out` (overwritten entirely). An [`Evaluation`]
/// holds room for [`MAX_CONTACTS`] fingers (about 2.3 KB), so a caller streaming many
/// contact sets saves copying it by reusing one. `x_axis` as in
/// [`evaluate_with_x_axis`] (`None`: the default `X_B`).
pub fn evaluate_into(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
    out: &mut Evaluation,
) {
    // The length first (it picks the copy of the hot path), the rest of the input check
    // inside that copy, where its loop over the contacts unrolls.
    // Point-only sets (the paper's model) take a copy without any torsion code.
    let finite = if soft::any_soft(contacts) {
        if !soft::gammas_valid(contacts) {
            // `validation::check` names the contact's gamma (or an earlier problem).
            ill_posed_input(contacts, load, options, out);
            return;
        }
        dispatch::<true>(contacts, load, options, x_axis, out)
    } else {
        dispatch::<false>(contacts, load, options, x_axis, out)
    };
    let Some(finite) = finite else {
        return;
    };
    // The hot path's own guard must agree with the full one (checked in tests).
    debug_assert_eq!(finite, out.is_finite());
    if !finite {
        overflowed(contacts, load, out);
    }
}

/// The copy of the hot path for the contact count; `None` (the ill-posed answer written)
/// for a count outside `2..=MAX_CONTACTS`.
#[inline(always)]
fn dispatch<const SOFT: bool>(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
    out: &mut Evaluation,
) -> Option<bool> {
    Some(match contacts.len() {
        2 => kernel::evaluate_checked::<2, SOFT>(contacts, load, options, x_axis, out),
        3 => kernel::evaluate_checked::<3, SOFT>(contacts, load, options, x_axis, out),
        4 => kernel::evaluate_checked::<4, SOFT>(contacts, load, options, x_axis, out),
        5 => kernel::evaluate_checked::<5, SOFT>(contacts, load, options, x_axis, out),
        6 => kernel::evaluate_checked::<6, SOFT>(contacts, load, options, x_axis, out),
        7..=8 => kernel::evaluate_checked::<8, SOFT>(contacts, load, options, x_axis, out),
        9..=MAX_CONTACTS => {
            kernel::evaluate_checked::<MAX_CONTACTS, SOFT>(contacts, load, options, x_axis, out)
        }
        _ => {
            ill_posed_input(contacts, load, options, out);
            return None;
        }
    })
}
