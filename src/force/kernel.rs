//! The hot path of [`evaluate`](fn@super::evaluate), one copy per contact count: wrench
//! axis, body frame, step A, step B, friction, residuals and status for a contact set
//! whose length is known at compile time (so its loops unroll and its scratch arrays
//! live on the stack).

use super::equilibrating;
use super::evaluation::{Evaluation, Finger, RESIDUAL_TOL, Status, ill_posed_input, reason};
use super::frame::{self, BodyFrame};
use super::friction;
use super::interaction::{self, Rank};
use super::soft;
use super::validation::{self, reason as ill};
use super::wrench_axis::{WrenchAxis, moment_about};
use super::{Contact, Interaction, Load, Method, Options, Real, Vec3, fmax};

/// The hot path for `contacts.len() <= N` (exactly `N` when `N <= 6`, which makes `n`
/// a constant there). `SOFT`: some contact is soft (its gamma checked by the caller);
/// the point-only copy has no torsion code at all.
#[allow(clippy::eq_op)]
// `x - x` on purpose: 0 for finite x, NaN otherwise.
// Inlined into `evaluate_into` (one function, as when both lived in one module).
#[inline]
pub(super) fn evaluate_checked<const N: usize, const SOFT: bool>(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    x_axis: Option<Vec3>,
    out: &mut Evaluation,
) -> bool {
    let n = if N <= 6 { N } else { contacts.len().min(N) };
    let contacts = &contacts[..n];
    // The input check (`validation::check`) from numbers the hot path computes anyway,
    // exact reason from the full check only when something may be wrong: the centroid
    // is a sum of the positions, finite only if every position is (a finite sum may
    // still overflow: then the full check decides, and passes it); the load is finite
    // when the wrench axis is (checked there); mu, the normals' squared lengths (kept
    // for friction) and the safety factor are checked here.
    let centroid = frame::centroid(contacts.iter().map(|c| c.position));
    let mut normal_len2 = [0.0; N];
    let valid = (centroid - centroid) == Vec3::zeros()
        && validation::mu_and_normals_valid(contacts, options.safety, &mut normal_len2);
    if !valid && ill_posed_input(contacts, load, options, out) {
        return true;
    }
    // Contacts relative to the centroid (world axes) `r`, their distances `d_i` and
    // world postulated normals first: they need only the centroid, so their square
    // roots and divisions overlap with the wrench axis → body frame chain (`|R r| = |r|`).
    // Arrays of N: small, on the stack, indexed without length checks.
    let mut r = [Vec3::zeros(); N];
    let mut d = [0.0; N];
    let mut inv_d = [0.0; N];
    let (mut spread, mut magnitude): (Real, Real) = (0.0, 0.0);
    for i in 0..n {
        let q = contacts[i].position;
        magnitude = fmax(fmax(fmax(magnitude, q.x.abs()), q.y.abs()), q.z.abs());
        r[i] = q - centroid;
        d[i] = r[i].norm();
        spread = fmax(spread, d[i]);
        // Infinite for a contact at the centroid: then unused (ill-posed below).
        inv_d[i] = 1.0 / d[i];
    }
    let (r, d, inv_d) = (&r[..n], &d[..n], &inv_d[..n]);
    let m_load = moment_about(load, &centroid);
    // With soft contacts, torsions take the moment about the contacts' line (if they
    // are collinear) and the point forces the rest: `m_centroid` is what they supply.
    let torsion = if SOFT {
        Some(soft::torsions::<N>(
            contacts,
            r,
            inv_d,
            &normal_len2[..n],
            &m_load,
        ))
    } else {
        None
    };
    let m_centroid = match &torsion {
        Some(t) => m_load - t.moment,
        None => m_load,
    };
    let Some((axis, q_local)) = WrenchAxis::about_with_moment(load, &m_centroid) else {
        // A non-finite load (or contact) comes here too.
        if ill_posed_input(contacts, load, options, out) {
            return true;
        }
        let r = if load.force == Vec3::zeros() {
            ill::ZERO_FORCE
        } else {
            ill::OVERFLOW
        };
        out.set_ill_posed(r, load.force.norm(), m_centroid.norm());
        return true;
    };
    // Relative to the coordinates (`magnitude`): equal contacts far from the origin
    // leave a round-off spread after subtracting their centroid.
    if !(spread > 1e-12 * magnitude) {
        out.set_ill_posed(ill::COINCIDENT, axis.force, m_centroid.norm());
        return true;
    }
    if d.iter().any(|di| !(*di > 1e-9 * spread)) {
        out.set_ill_posed(ill::AT_CENTROID, axis.force, m_centroid.norm());
        return true;
    }
    let frame = x_axis
        .and_then(|h| BodyFrame::with_x_hint(centroid, axis.direction, h))
        .unwrap_or_else(|| BodyFrame::for_force(centroid, &load.force, axis.direction, axis.force));

    // Body-frame contacts and postulated normals e_i (eq (15)).
    let mut p = [Vec3::zeros(); N];
    let mut e = [Vec3::zeros(); N];
    for i in 0..n {
        p[i] = frame.vector_to_body(&r[i]);
        e[i] = p[i] * inv_d[i];
    }
    let (p, e) = (&p[..n], &e[..n]);

    // Step A.
    let (xs, ys) = (frame.x.dot(&q_local), frame.y.dot(&q_local));
    let mut feq = [Vec3::zeros(); N];
    let feq = &mut feq[..n];
    let mut status = Status::Ok;
    let mut why = None;
    // The moment about the axis the point forces supply (the axis itself is the load's).
    let c = match &torsion {
        Some(t) => axis.moment - t.moment.dot(&axis.direction),
        None => axis.moment,
    };
    let f = axis.force;
    if let Err(r) = equilibrating::equilibrating(p, xs, ys, f, c, options.method, feq) {
        status = Status::Infeasible;
        why = Some(r);
    }

    // Step B.
    let mut lower = [0.0; N];
    let mut resolved = [interaction::Resolved::default(); N];
    // 1 / (mu_i / safety), recomputed only when mu changes from one contact to the next.
    let (mut last_mu, mut inv_mu) = (Real::NAN, 0.0);
    let method_i = options.method == Method::I;
    for i in 0..n {
        if contacts[i].mu != last_mu {
            last_mu = contacts[i].mu;
            inv_mu = options.safety / last_mu;
        }
        resolved[i] = if method_i {
            interaction::resolve_method_i(&feq[i], &p[i], inv_d[i], inv_mu)
        } else {
            interaction::resolve_inv(&feq[i], &e[i], inv_mu)
        };
        if let Some(t) = &torsion
            && t.tau[i] != 0.0
        {
            // The soft limit on the postulated normal: F_n ≥ sqrt((F_t/mu)² + (tau/gamma)²),
            // design mu and gamma both divided by the safety factor.
            let gamma_design = contacts[i].model.gamma() / options.safety;
            let need = (resolved[i].tangential * inv_mu).hypot(t.tau[i] / gamma_design);
            resolved[i].lower = (need + resolved[i].along).max(0.0);
        }
        lower[i] = resolved[i].lower;
    }
    let lower = &lower[..n];
    let mut rank = interaction::rank_unnormalised(e);
    let mut fi = [0.0; N];
    let fi = &mut fi[..n];
    if n - rank.k() == 1 || options.interaction == Interaction::Radial {
        interaction::scale_direction_inv(d, inv_d, lower, fi);
    } else {
        match options.interaction {
            Interaction::Paper => {
                if let Err(r) = interaction::paper(e, lower, fi)
                    && status == Status::Ok
                {
                    status = Status::InteractionFailed;
                    why = Some(r);
                }
            }
            _ => {
                if let Rank::Two { normal } = &mut rank {
                    *normal = interaction::unit_normal(normal);
                }
                if !interaction::combinatorial(e, lower, &rank, fi) {
                    interaction::scale_direction_inv(d, inv_d, lower, fi);
                }
            }
        }
    }

    // Totals in the world frame, residual about the centroid; friction: predicted on
    // e_i (the interaction is along e_i, so F_n = F_iI − a_i and the tangential part
    // is step A's), actual on the true normal. One pass writes each finger in place.
    // `friction::from_parts` calls a force below `1e-12 max_i |F_i|` in both parts no
    // force (tan φ = 0): the maximum is known only after the pass, so the pass keeps
    // `max(F_t, |F_n|)` of both frictions and the pass after it fixes those fingers.
    let (mut sum_f, mut sum_m) = (Vec3::zeros(), Vec3::zeros());
    // Squared norms for the maximum: one square root instead of n.
    let (mut max_f2, mut max_i): (Real, Real) = (0.0, 0.0);
    let mut small = [(0.0, 0.0); N];
    // The finiteness guard, accumulated as the fingers are written (`x - x` is NaN
    // exactly for a non-finite `x`). tan φ values are finite by construction
    // (`friction::tan_phi`), the axis by `WrenchAxis::about`.
    // Per coordinate (`nan_v`), so that the chains pack into SIMD lanes.
    let zero = |v: &Vec3| v - v;
    let (mut nan_v, mut nan) = (Vec3::zeros(), 0.0);
    out.fingers.clear();
    for i in 0..n {
        let eq = frame.vector_to_world(&feq[i]);
        // `−F_iI e_i` in world axes: `e_i = r_i / d_i`.
        let int = r[i] * -(fi[i] * inv_d[i]);
        let total = eq + int;
        sum_f += total;
        sum_m += r[i].cross(&total);
        max_f2 = fmax(max_f2, total.norm_squared());
        max_i = fmax(max_i, fi[i]);
        let fn_ = fi[i] - resolved[i].along;
        let ft = resolved[i].tangential;
        let tan_phi_predicted = friction::tan_phi(fn_, ft);
        // NaN-propagating in `|F_n|` (`fmax` returns its second operand unless the
        // first is larger); a NaN `F_t` comes only with a non-finite force, which the
        // guard catches.
        small[i].0 = fmax(ft, fn_.abs());
        let tau = torsion.as_ref().map_or(0.0, |t| t.tau[i]);
        let (tan_phi_actual, normal_force, slips) = match contacts[i].normal {
            Some(nrm) => {
                // Normals from the wire layer or a mesh are unit already.
                let n2 = normal_len2[i];
                let unit = if (n2 - 1.0).abs() <= 4.0 * Real::EPSILON {
                    nrm
                } else {
                    nrm * (1.0 / n2.sqrt())
                };
                let an = -total.dot(&unit);
                // The reciprocal of F_n runs beside the square root of |F_t|, instead
                // of a division after it.
                let inv_an = 1.0 / an;
                let at = (total + unit * an).norm();
                small[i].1 = fmax(at, an.abs());
                let tan_phi = friction::tan_phi_inv(an, inv_an, at);
                let slips = if SOFT && tau != 0.0 {
                    let gamma = contacts[i].model.gamma();
                    friction::grip(tan_phi, an, tau, contacts[i].mu, gamma).slips()
                } else {
                    friction::slips(tan_phi, contacts[i].mu)
                };
                (tan_phi, an, Some(slips))
            }
            None => {
                small[i].1 = Real::INFINITY;
                (None, fn_, None)
            }
        };
        nan_v += zero(&total) + zero(&eq) + zero(&int);
        nan += (fi[i] - fi[i]) + (lower[i] - lower[i]) + (normal_force - normal_force);
        if SOFT {
            nan += tau - tau;
        }
        out.fingers.push(Finger {
            force: total,
            equilibrating_force: eq,
            interaction_force: int,
            interaction_magnitude: fi[i],
            lower_bound: lower[i],
            tan_phi_predicted,
            tan_phi_actual,
            normal_force,
            slips,
            torsion: tau,
        });
    }
    let max_f = max_f2.sqrt();
    nan += max_f - max_f;
    let zero_tol = 1e-12 * max_f;
    for (finger, (predicted, actual)) in out.fingers.iter_mut().zip(&small[..n]) {
        if *predicted <= zero_tol {
            finger.tan_phi_predicted = Some(0.0);
        }
        if *actual <= zero_tol {
            finger.tan_phi_actual = Some(0.0);
            // `friction::slips(Some(0.0), mu)` for `mu > 0`; a torsion with no normal
            // force keeps its verdict (it slips).
            if !SOFT || finger.torsion == 0.0 {
                finger.slips = Some(false);
            }
        }
    }
    let residual_force = (sum_f - load.force).norm();
    let residual_moment = (sum_m - m_centroid).norm();
    nan += (residual_force - residual_force) + (residual_moment - residual_moment);
    nan += nan_v.x + nan_v.y + nan_v.z;
    // The moment test's bound is at least RESIDUAL_TOL · f · spread: below that, no
    // square root for |M| is needed.
    if status == Status::Ok
        && (residual_force > RESIDUAL_TOL * f
            || (residual_moment > RESIDUAL_TOL * (f * spread)
                && residual_moment > RESIDUAL_TOL * (m_centroid.norm() + f * spread)))
    {
        status = Status::Infeasible;
        why = Some(match rank {
            // `dir` is a body-frame direction (from the e_i), the moment a world one.
            Rank::One { dir }
                if m_centroid.dot(&frame.vector_to_world(&dir)).abs()
                    > RESIDUAL_TOL * m_centroid.norm() =>
            {
                reason::COLLINEAR
            }
            _ => reason::RESIDUAL,
        });
    }

    out.status = status;
    out.reason = why;
    out.axis = Some(axis);
    out.max_finger_force = max_f;
    out.max_interaction = max_i;
    out.residual_force = residual_force;
    out.residual_moment = residual_moment;
    out.interaction_rank = rank.k() as u8;
    nan == 0.0
}
