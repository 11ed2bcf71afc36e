//! Soft contacts in the sub-optimal method (docs/contact-models.md, "The sub-optimal
//! method with soft contacts"): torsions carry only the moment that point forces
//! cannot, the moment about the contacts' common line. The point-force steps A and
//! B then solve the rest of the load. Only [`evaluate`](fn@super::evaluate)'s soft
//! copy of the hot path calls this; point-only contact sets never do.

use super::interaction::{self, Rank};
use super::{Contact, ContactModel, Real, Vec3};

/// The torsions of one contact set, the axis each acts about, and their total moment.
pub(super) struct Torsions<const N: usize> {
    /// `tau_i`, newton-metres, about `axis[i]` (0 for point contacts).
    pub tau: [Real; N],
    /// Unit axis of each torsion: the true normal when known, else the postulated one.
    pub axis: [Vec3; N],
    /// `Σ tau_i axis_i`: the moment the torsions supply.
    pub moment: Vec3,
}

/// Splits the part of `moment` (the load's moment about the centroid) along the
/// contacts' common line, when they are collinear, over the soft contacts. Of all
/// splits that supply it, this one minimises `Σ tau_i² / gamma_i` (each pad takes a
/// share proportional to its torsional friction length and to how well its normal
/// lines up with the line): `tau_i = λ gamma_i (n_i · u)`,
/// `λ = (M · u) / Σ_j gamma_j (n_j · u)²`. Non-collinear contacts, or no soft contact
/// with `gamma > 0` and a normal off the line's perpendicular plane: no torsion.
///
/// `r` are the contacts relative to their centroid, `inv_d` the reciprocals of their
/// lengths, `normal_len2` the squared lengths of the true normals (unused without one).
#[inline]
pub(super) fn torsions<const N: usize>(
    contacts: &[Contact],
    r: &[Vec3],
    inv_d: &[Real],
    normal_len2: &[Real],
    moment: &Vec3,
) -> Torsions<N> {
    let n = r.len();
    let mut out = Torsions {
        tau: [0.0; N],
        axis: [Vec3::zeros(); N],
        moment: Vec3::zeros(),
    };
    let mut e = [Vec3::zeros(); N];
    for i in 0..n {
        e[i] = r[i] * inv_d[i];
        out.axis[i] = match contacts[i].normal {
            Some(nrm) => nrm * (1.0 / normal_len2[i].sqrt()),
            None => e[i],
        };
    }
    let Rank::One { dir: u } = interaction::rank_unnormalised(&e[..n]) else {
        return out;
    };
    let m_u = moment.dot(&u);
    let mut weight = [0.0; N];
    let mut total = 0.0;
    for i in 0..n {
        if let ContactModel::Soft { gamma } = contacts[i].model {
            weight[i] = gamma * out.axis[i].dot(&u);
            total += weight[i] * out.axis[i].dot(&u);
        }
    }
    // Torsions whose axes barely reach the line would need huge values: leave the
    // moment to the residual test (infeasible, as for point contacts).
    let max_gamma = contacts
        .iter()
        .fold(0.0, |a: Real, c| a.max(c.model.gamma()));
    if !(total > 1e-12 * max_gamma) || m_u == 0.0 {
        return out;
    }
    let lambda = m_u / total;
    for i in 0..n {
        out.tau[i] = lambda * weight[i];
        out.moment += out.axis[i] * out.tau[i];
    }
    out
}

/// Whether every soft contact's `gamma` is finite and not negative.
#[inline]
pub(super) fn gammas_valid(contacts: &[Contact]) -> bool {
    contacts.iter().all(|c| match c.model {
        ContactModel::Point => true,
        ContactModel::Soft { gamma } => gamma >= 0.0 && gamma.is_finite(),
    })
}

/// Whether any contact is soft.
#[inline]
pub fn any_soft(contacts: &[Contact]) -> bool {
    contacts
        .iter()
        .any(|c| matches!(c.model, ContactModel::Soft { .. }))
}
