//! Dex-Net-style robust epsilon: epsilon over seeded random perturbations of the contacts
//! (docs/quality.md, "Robust epsilon").

use super::{QualityParams, evaluate_inner, graspnet::with_mu, tangents, wrench::inward_normal};
use crate::cancel::Cancel;
use crate::force::{Contact, Real, Vec3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

/// Perturbed friction is clamped to at least this.
pub const MU_FLOOR: Real = 1e-6;

/// How the contacts are perturbed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobustParams {
    /// Number of perturbed grasps.
    pub samples: usize,
    /// Standard deviation of each coordinate of a contact position, metres.
    pub position_sigma: Real,
    /// Standard deviation, degrees, of each of the two tangential components of the normal's
    /// tilt.
    pub normal_sigma_deg: Real,
    /// Standard deviation of each contact's friction coefficient.
    pub mu_sigma: Real,
    /// Seed of the per-sample random streams.
    pub seed: u64,
}

impl RobustParams {
    /// Why these parameters cannot be used, if they cannot; [`robust`](fn@robust) answers
    /// zero samples for them.
    pub fn validate(&self) -> Result<(), &'static str> {
        for s in [self.position_sigma, self.normal_sigma_deg, self.mu_sigma] {
            if !(s.is_finite() && s >= 0.0) {
                return Err("a negative or non-finite noise sigma");
            }
        }
        Ok(())
    }
}

/// Statistics of epsilon over the perturbed grasps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robust {
    /// Grasps sampled.
    pub samples: usize,
    /// Fraction of them in force closure.
    pub force_closure_probability: Real,
    /// Mean epsilon (0 for those not in force closure).
    pub epsilon_mean: Real,
    /// The 5th percentile of epsilon, nearest rank: the `ceil(0.05 n)`-th smallest.
    pub epsilon_p05: Real,
}

/// The random stream of sample `index`: ChaCha8 seeded with `seed`, stream `index`.
fn stream(seed: u64, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    rng
}

fn gauss(rng: &mut ChaCha8Rng) -> Real {
    rng.sample(StandardNormal)
}

/// One perturbed contact, or `None` when the projection finds no surface.
fn perturb(
    c: &Contact,
    params: &QualityParams,
    rp: &RobustParams,
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
    rng: &mut ChaCha8Rng,
) -> Option<Contact> {
    let g: [Real; 6] = std::array::from_fn(|_| gauss(rng));
    let mut out = *c;
    if rp.position_sigma > 0.0 {
        let noisy = c.position + Vec3::new(g[0], g[1], g[2]) * rp.position_sigma;
        let (p, n) = project(&noisy)?;
        out.position = p;
        out.normal = Some(n);
    }
    if rp.normal_sigma_deg > 0.0 {
        // Tilt along a great circle by the tangential Gaussian vector (exponential map).
        let n_in = inward_normal(&out).ok()?;
        let (t1, t2) = tangents(&n_in, &out.position, &params.reference);
        let delta = (t1 * g[3] + t2 * g[4]) * rp.normal_sigma_deg.to_radians();
        let angle = delta.norm();
        if angle > 0.0 {
            let n_out = -n_in;
            out.normal = Some(n_out * angle.cos() + delta * (angle.sin() / angle));
        }
    }
    if rp.mu_sigma > 0.0 {
        out = with_mu(&out, (c.mu + rp.mu_sigma * g[5]).max(MU_FLOOR));
    }
    Some(out)
}

/// Robust epsilon over `robust.samples` perturbed grasps. Each sample draws, per contact,
/// Gaussian noise on the position (then `project` maps the noisy point back onto the surface
/// and gives the outward normal there), then on the normal's direction, then on `mu`
/// (clamped to [`MU_FLOOR`]; a soft contact's gamma scales with it). A sigma of 0 leaves that
/// quantity exactly as given (no projection when the position sigma is 0). A sample whose
/// projection fails counts as not force closure. Sample `i` uses its own stream of
/// (seed, i), and the results are reduced in sample order, so the answer is the same on any
/// number of rayon threads.
pub fn robust(
    contacts: &[Contact],
    params: &QualityParams,
    robust: &RobustParams,
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
) -> Robust {
    robust_until(contacts, params, robust, project, &Cancel::never())
}

/// [`robust`](fn@robust), skipping the samples not yet taken once `cancel` is set (its
/// answer is then meaningless: the caller drops it).
pub fn robust_until(
    contacts: &[Contact],
    params: &QualityParams,
    robust: &RobustParams,
    project: &(dyn Fn(&Vec3) -> Option<(Vec3, Vec3)> + Sync),
    cancel: &Cancel,
) -> Robust {
    if robust.validate().is_err() || robust.samples == 0 {
        return Robust {
            samples: 0,
            force_closure_probability: 0.0,
            epsilon_mean: 0.0,
            epsilon_p05: 0.0,
        };
    }
    let results: Vec<(bool, Real)> = (0..robust.samples)
        .into_par_iter()
        .map(|i| {
            if cancel.is_cancelled() {
                return (false, 0.0);
            }
            let mut rng = stream(robust.seed, i);
            let perturbed: Option<Vec<Contact>> = contacts
                .iter()
                .map(|c| perturb(c, params, robust, project, &mut rng))
                .collect();
            match perturbed {
                Some(cs) => {
                    let q = evaluate_inner(&cs, params, false);
                    (q.force_closure, q.epsilon)
                }
                None => (false, 0.0),
            }
        })
        .collect();
    let n = results.len();
    let closed = results.iter().filter(|r| r.0).count();
    let mean = results.iter().map(|r| r.1).sum::<Real>() / n as Real;
    let mut eps: Vec<Real> = results.iter().map(|r| r.1).collect();
    eps.sort_by(Real::total_cmp);
    let rank = ((0.05 * n as Real).ceil() as usize).max(1);
    Robust {
        samples: n,
        force_closure_probability: closed as Real / n as Real,
        epsilon_mean: mean,
        epsilon_p05: eps[rank - 1],
    }
}
