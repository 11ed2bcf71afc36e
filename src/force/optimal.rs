//! Optimal baselines (beyond the paper; docs/method.md, "The optimal baseline (SOCP)"),
//! solved with clarabel:
//!
//! - the paper's LP: equilibrating forces fixed, minimise `max_i F_iI` subject to
//!   eq (16) `E F_I = 0` and eq (20) `F_iI ≥ L_i`;
//! - the SOCP over friction cones: variables `F_i`, the full equilibrium,
//!   `|(I − n_i n_iᵀ) F_i| ≤ mu_i (−n_i · F_i)` with the design `mu_i = mu / safety`,
//!   minimising `max_i |F_i|` (and, separately, `Σ_i −n_i · F_i`). True normals where
//!   the contacts have them, postulated `e_i` elsewhere (`normals_source` says which).
//!   A soft contact adds a torsion `tau_i` about its normal to the moment balance, and
//!   its cone becomes `|(F_t / mu_i, tau_i / gamma_i)| ≤ −n_i · F_i` (design gamma
//!   `gamma / safety`), the second-order cone of its limit (docs/contact-models.md).
//!
//! These allocate (clarabel's sparse matrices): they are yardsticks, not the hot path.

use super::interaction::{self, Rank};
use super::wrench_axis::moment_about;
use super::{Contact, Evaluation, Load, Options, Real, Status, Vec3, frame};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT,
    SolverStatus, SupportedConeT, ZeroConeT,
};

/// How a baseline's solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimalStatus {
    /// Solved to the solver's tolerances.
    Optimal,
    /// Solved to the solver's reduced tolerances.
    AlmostOptimal,
    /// No forces within the cones supply the load.
    Infeasible,
    /// The solver stopped without an answer.
    Failed,
    /// Not solved (an ill-posed evaluation).
    Skipped,
    /// Not asked for: a caller's answer for a grasp it did not solve ([`solve`] never
    /// returns it).
    NotRequested,
}

/// Which normals the SOCP's friction cones were built on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConeNormals {
    /// Every contact's true normal.
    True,
    /// No contact had one: the postulated `e_i`.
    Postulated,
    /// Some of each.
    Mixed,
}

/// Optimal baselines for one contact set.
#[derive(Clone, Debug, PartialEq)]
pub struct Optimal {
    /// The LP optimum `min max_i F_iI`, newtons.
    pub lp_max_interaction: Option<Real>,
    /// The min-max SOCP optimum `min max_i |F_i|`, newtons.
    pub socp_max_finger_force: Option<Real>,
    /// The min-sum SOCP optimum `min Σ_i F_in`, newtons.
    pub socp_sum_normal: Option<Real>,
    /// How the min-max SOCP ended.
    pub socp_status: OptimalStatus,
    /// Optimal finger forces of the min-max SOCP, when solved.
    pub socp_forces: Option<Vec<Vec3>>,
    /// The optimal torsions about the normals (N·m, 0 for point contacts), when solved.
    pub socp_torsions: Option<Vec<Real>>,
    /// How the LP ended.
    pub lp_status: OptimalStatus,
    /// Which normals the SOCP cones used.
    pub normals_source: ConeNormals,
    /// Sub-optimal `max_finger_force` over the SOCP optimum (>= 1 when the sub-optimal
    /// forces lie in the same cones).
    pub finger_force_ratio: Option<Real>,
    /// Sub-optimal `max_interaction` over the LP optimum (>= 1; 1 when `n − k = 1`).
    pub interaction_ratio: Option<Real>,
}

/// Solves the LP and SOCP baselines for the problem `evaluation` came from. An
/// ill-posed evaluation is not solved (`"skipped"`).
pub fn solve(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    evaluation: &Evaluation,
) -> Optimal {
    let normals_source = normals_source(contacts);
    let mut out = Optimal {
        lp_max_interaction: None,
        socp_max_finger_force: None,
        socp_sum_normal: None,
        socp_status: OptimalStatus::Skipped,
        socp_forces: None,
        socp_torsions: None,
        lp_status: OptimalStatus::Skipped,
        normals_source,
        finger_force_ratio: None,
        interaction_ratio: None,
    };
    if evaluation.status == Status::IllPosed || evaluation.fingers.len() != contacts.len() {
        return out;
    }
    let centroid = frame::centroid(contacts.iter().map(|c| c.position));
    let e: Vec<Vec3> = contacts
        .iter()
        .map(|c| (c.position - centroid).normalize())
        .collect();

    let lower: Vec<Real> = evaluation.fingers.iter().map(|f| f.lower_bound).collect();
    let (lp_status, lp) = solve_lp(&e, &lower);
    out.lp_status = lp_status;
    out.lp_max_interaction = lp;
    out.interaction_ratio = ratio(evaluation.max_interaction, lp);

    let problem = Socp::new(contacts, load, options);
    let (status, minmax) = problem.solve(Objective::MaxForce);
    out.socp_status = status;
    if let Some(solution) = minmax {
        out.socp_max_finger_force = Some(solution.value);
        out.finger_force_ratio = ratio(evaluation.max_finger_force, Some(solution.value));
        out.socp_forces = Some(solution.forces);
        out.socp_torsions = Some(solution.torsions);
    }
    out.socp_sum_normal = problem.solve(Objective::SumNormal).1.map(|s| s.value);
    out
}

fn ratio(num: Real, den: Option<Real>) -> Option<Real> {
    den.filter(|d| *d > 1e-12 * num.abs().max(1e-300))
        .map(|d| num / d)
        .filter(|r| r.is_finite())
}

fn normals_source(contacts: &[Contact]) -> ConeNormals {
    let known = contacts.iter().filter(|c| c.normal.is_some()).count();
    match known {
        0 => ConeNormals::Postulated,
        k if k == contacts.len() => ConeNormals::True,
        _ => ConeNormals::Mixed,
    }
}

fn status_name(s: SolverStatus) -> OptimalStatus {
    match s {
        SolverStatus::Solved => OptimalStatus::Optimal,
        SolverStatus::AlmostSolved => OptimalStatus::AlmostOptimal,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            OptimalStatus::Infeasible
        }
        _ => OptimalStatus::Failed,
    }
}

/// Triplet builder for clarabel's `A` (row-major appends, no duplicates).
struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<Real>,
    b: Vec<Real>,
}

impl Rows {
    fn new() -> Self {
        Rows {
            i: vec![],
            j: vec![],
            v: vec![],
            b: vec![],
        }
    }
    /// Appends the row `Σ coef · x_col`, right-hand side `rhs` (clarabel: `s = b − A x`).
    fn push(&mut self, entries: &[(usize, Real)], rhs: Real) {
        let row = self.b.len();
        for &(col, val) in entries {
            if val != 0.0 {
                self.i.push(row);
                self.j.push(col);
                self.v.push(val);
            }
        }
        self.b.push(rhs);
    }
}

fn run(
    nvar: usize,
    q: Vec<Real>,
    rows: Rows,
    cones: &[SupportedConeT<Real>],
) -> (OptimalStatus, Option<(Real, Vec<Real>)>) {
    let p = CscMatrix::<Real>::zeros((nvar, nvar));
    let a = CscMatrix::new_from_triplets(rows.b.len(), nvar, rows.i, rows.j, rows.v);
    let Ok(settings) = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .build()
    else {
        return (OptimalStatus::Failed, None);
    };
    let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &rows.b, cones, settings) else {
        return (OptimalStatus::Failed, None);
    };
    solver.solve();
    let st = solver.solution.status;
    let name = status_name(st);
    if matches!(st, SolverStatus::Solved | SolverStatus::AlmostSolved)
        && solver.solution.x.iter().all(|x| x.is_finite())
    {
        (
            name,
            Some((solver.solution.obj_val, solver.solution.x.clone())),
        )
    } else {
        (name, None)
    }
}

/// The paper's LP over `x = (F_1I … F_nI, t)`: minimise `t` subject to eq (16)
/// (projected on an orthonormal basis of span E, so no redundant rows),
/// `F_iI ≥ L_i` and `F_iI ≤ t`. Solved on bounds scaled to at most 1.
fn solve_lp(e: &[Vec3], lower: &[Real]) -> (OptimalStatus, Option<Real>) {
    let n = e.len();
    let scale = lower.iter().fold(0.0, |a: Real, l| a.max(*l));
    if !(scale > 0.0) {
        // Every bound zero: F_I = 0 is optimal.
        return (OptimalStatus::Optimal, Some(0.0));
    }
    let basis: Vec<Vec3> = match interaction::rank(e) {
        Rank::One { dir } => vec![dir],
        Rank::Two { normal } => {
            let b1 = e[0] - normal * normal.dot(&e[0]);
            let b1 = b1.normalize();
            vec![b1, normal.cross(&b1)]
        }
        Rank::Three => vec![Vec3::x(), Vec3::y(), Vec3::z()],
    };
    let mut rows = Rows::new();
    for b in &basis {
        let entries: Vec<(usize, Real)> =
            e.iter().enumerate().map(|(i, ei)| (i, b.dot(ei))).collect();
        rows.push(&entries, 0.0);
    }
    for (i, l) in lower.iter().enumerate() {
        rows.push(&[(i, -1.0)], -l / scale);
    }
    for i in 0..n {
        rows.push(&[(i, 1.0), (n, -1.0)], 0.0);
    }
    let cones = [ZeroConeT(basis.len()), NonnegativeConeT(2 * n)];
    let mut q = vec![0.0; n + 1];
    q[n] = 1.0;
    let (status, sol) = run(n + 1, q, rows, &cones);
    (status, sol.map(|(v, _)| v * scale))
}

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
/// ...). Contacts must be valid (as [`evaluate`](fn@super::evaluate) checks); the
/// benchmarks compare this against [`evaluate`](fn@super::evaluate).
pub fn socp(
    contacts: &[Contact],
    load: &Load,
    options: &Options,
    objective: Objective,
) -> (OptimalStatus, Option<(Real, Vec<Vec3>)>) {
    if super::validation::check(contacts, load, options).is_err() {
        return (OptimalStatus::Skipped, None);
    }
    let (status, solution) = Socp::new(contacts, load, options).solve(objective);
    (status, solution.map(|s| (s.value, s.forces)))
}

/// One SOCP solution: the optimum and the finger forces and torsions at it.
struct Solution {
    value: Real,
    forces: Vec<Vec3>,
    torsions: Vec<Real>,
}

struct Socp {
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
    fn new(contacts: &[Contact], load: &Load, options: &Options) -> Socp {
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
    fn solve(&self, objective: Objective) -> (OptimalStatus, Option<Solution>) {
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
