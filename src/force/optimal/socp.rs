//! The SOCP over the friction cones: the full equilibrium, each contact's force (and a
//! soft contact's torsion) in its design cone, minimising the largest finger force or
//! the sum of normal forces (docs/method.md, "The optimal baseline (SOCP)").

use super::solver::{Rows, run};
use super::status::OptimalStatus;
use crate::force::wrench_axis::moment_about;
use crate::force::{Contact, Load, Options, Real, Vec3, frame};
use clarabel::solver::{SecondOrderConeT, ZeroConeT};

/// What the SOCP minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// `max_i |F_i|`.
    MaxForce,
    /// `Σ_i −n_i · F_i`, the sum of normal forces.
    SumNormal,
}

/// Solves the SOCP alone (no LP, no sub-optimal evaluation needed): the optimum of
/// `objective` and the finger forces, with the status (`"optimal"`, `"infeasible"`,
/// ...). Contacts must be valid (as [`evaluate`](fn@crate::force::evaluate) checks); the
/// benchmarks compare this against [`evaluate`](fn@crate::force::evaluate).
pub fn socp(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    objective: Objective,
) -> (OptimalStatus, Option<(Real, Vec<Vec3>)>) {
    if crate::force::validation::check(contacts, load, options).is_err() {
        return (OptimalStatus::Skipped, None);
    }
    let (status, solution) = Socp::new(contacts, load, options).solve(objective);
    (status, solution.map(|s| (s.value, s.forces)))
}

/// One SOCP solution: the optimum and the finger forces and torsions at it.
pub(super) struct Solution {
    pub(super) value: Real,
    pub(super) forces: Vec<Vec3>,
    pub(super) torsions: Vec<Real>,
}

/// The SOCP of one contact set, in the centroid's frame.
pub(super) struct Socp {
    /// Contacts relative to their centroid.
    r: Vec<Vec3>,
    normals: Vec<Vec3>,
    mus: Vec<Real>,
    /// Design torsional friction lengths; 0 for point contacts (no torsion variable).
    gammas: Vec<Real>,
    force: Vec3,
    /// Load moment about the centroid.
    moment: Vec3,
}

impl Socp {
    pub(super) fn new(contacts: &[Contact], load: &Load, options: &Options) -> Socp {
        let centroid = frame::centroid(contacts.iter().map(|c| c.position));
        Socp {
            r: contacts.iter().map(|c| c.position - centroid).collect(),
            normals: contacts
                .iter()
                .map(|c| {
                    let e = (c.position - centroid).normalize();
                    c.normal.map_or(e, |n| n / n.norm())
                })
                .collect(),
            mus: contacts.iter().map(|c| c.mu / options.safety).collect(),
            gammas: contacts
                .iter()
                .map(|c| c.model.gamma() / options.safety)
                .collect(),
            force: load.force,
            moment: moment_about(load, &centroid),
        }
    }

    /// Solves over `x = (F_1 … F_n [, t])`, forces scaled by `1/f` and distances by
    /// `1/spread` so clarabel sees numbers near 1. The equilibrium rows are projected
    /// on the row space of the 6 × 3n grasp matrix (SVD), dropping redundant rows;
    /// a load outside its range is infeasible outright.
    pub(super) fn solve(&self, objective: Objective) -> (OptimalStatus, Option<Solution>) {
        let n = self.r.len();
        // Torsion variables (scaled by 1/(f spread)) follow the forces: one per soft
        // contact with gamma > 0, in contact order.
        let soft: Vec<usize> = (0..n).filter(|&i| self.gammas[i] > 0.0).collect();
        let nf = 3 * n + soft.len();
        let f = self.force.norm();
        let spread = self.r.iter().fold(0.0, |a: Real, r| a.max(r.norm()));
        if !(f > 0.0) || !(spread > 0.0) {
            return (OptimalStatus::Skipped, None);
        }
        let mut g = nalgebra::DMatrix::<Real>::zeros(6, nf);
        for (i, r) in self.r.iter().enumerate() {
            let r = r / spread;
            for a in 0..3 {
                g[(a, 3 * i + a)] = 1.0;
            }
            // Rows 3..6: r × F = [r]× F.
            let cross = r.cross_matrix();
            for a in 0..3 {
                for b in 0..3 {
                    g[(3 + a, 3 * i + b)] = cross[(a, b)];
                }
            }
        }
        for (k, &i) in soft.iter().enumerate() {
            for a in 0..3 {
                g[(3 + a, 3 * n + k)] = self.normals[i][a];
            }
        }
        let mut w = nalgebra::DVector::<Real>::zeros(6);
        for a in 0..3 {
            w[a] = self.force[a] / f;
            w[3 + a] = self.moment[a] / (f * spread);
        }
        // Row space of G from the eigenvectors of G Gᵀ (6 × 6). Not nalgebra's SVD: at
        // its default tolerance it can return a wrong decomposition on matrices of this
        // structure (dimforge/nalgebra#1172).
        let eig = nalgebra::SymmetricEigen::new(&g * g.transpose());
        let lmax = eig
            .eigenvalues
            .iter()
            .fold(0.0, |a: Real, v| a.max(v.abs()));
        let keep: Vec<usize> = (0..6)
            .filter(|&j| eig.eigenvalues[j] > 1e-12 * lmax)
            .collect();
        let u = &eig.eigenvectors;
        let mut w_in = nalgebra::DVector::<Real>::zeros(6);
        for &j in &keep {
            let uj = u.column(j);
            w_in += uj * uj.dot(&w);
        }
        if (&w - &w_in).norm() > 1e-9 * w.norm() {
            return (OptimalStatus::Infeasible, None);
        }

        let with_t = matches!(objective, Objective::MaxForce);
        let nvar = nf + usize::from(with_t);
        let mut rows = Rows::new();
        for &j in &keep {
            let uj = u.column(j);
            let row_g = uj.transpose() * &g;
            let entries: Vec<(usize, Real)> = (0..nf).map(|c| (c, row_g[c])).collect();
            rows.push(&entries, uj.dot(&w));
        }
        let mut cones = vec![ZeroConeT(keep.len())];
        for i in 0..n {
            let nrm = self.normals[i];
            let (t1, t2) = tangents(&nrm);
            let mu = self.mus[i];
            let col = |v: &Vec3, k: Real| -> Vec<(usize, Real)> {
                (0..3).map(|a| (3 * i + a, k * v[a])).collect()
            };
            // s0 = mu (−n · F) >= |(t1 · F, t2 · F)|, and for a soft contact
            // >= |(t1 · F, t2 · F, (mu / gamma) tau)| (tau = τ̃ f spread).
            rows.push(&col(&nrm, mu), 0.0);
            rows.push(&col(&t1, -1.0), 0.0);
            rows.push(&col(&t2, -1.0), 0.0);
            match soft.iter().position(|&j| j == i) {
                Some(k) => {
                    rows.push(&[(3 * n + k, -(mu / self.gammas[i]) * spread)], 0.0);
                    cones.push(SecondOrderConeT(4));
                }
                None => cones.push(SecondOrderConeT(3)),
            }
        }
        let mut q = vec![0.0; nvar];
        if with_t {
            for i in 0..n {
                // s = (t, F_i) in the cone: t >= |F_i|.
                rows.push(&[(nf, -1.0)], 0.0);
                for a in 0..3 {
                    rows.push(&[(3 * i + a, -1.0)], 0.0);
                }
                cones.push(SecondOrderConeT(4));
            }
            q[nf] = 1.0;
        } else {
            for i in 0..n {
                for a in 0..3 {
                    q[3 * i + a] = -self.normals[i][a];
                }
            }
        }
        let (status, sol) = run(nvar, q, rows, &cones);
        let Some((obj, x)) = sol else {
            return (status, None);
        };
        let forces: Vec<Vec3> = (0..n)
            .map(|i| Vec3::new(x[3 * i], x[3 * i + 1], x[3 * i + 2]) * f)
            .collect();
        let mut torsions = vec![0.0; n];
        for (k, &i) in soft.iter().enumerate() {
            torsions[i] = x[3 * n + k] * f * spread;
        }
        let value = match objective {
            Objective::MaxForce => forces.iter().fold(0.0, |a: Real, v| a.max(v.norm())),
            Objective::SumNormal => obj * f,
        };
        (
            status,
            Some(Solution {
                value,
                forces,
                torsions,
            }),
        )
    }
}

/// Two unit vectors completing the unit `n` to an orthonormal basis.
fn tangents(n: &Vec3) -> (Vec3, Vec3) {
    let hint = if n.x.abs() < 0.6 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let t1 = (hint - n * n.dot(&hint)).normalize();
    (t1, n.cross(&t1))
}
