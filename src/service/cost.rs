//! What a request will cost, estimated before it runs: each evaluate, search, pose
//! check and job item is priced from the sizes it asks for, and refused with 422 when
//! the price is over `--max-request-cost` (docs/limits.md, "Request cost").
//!
//! The unit is about a microsecond of one core of the machine the constants were
//! measured on (BENCHMARKS.md, "Request cost"). An estimate is an upper bound of the
//! shape of the work, not a promise of its time: a search that finds its grasps early
//! poses fewer candidates than it is priced for.

use super::error::Error;
use crate::cancel::Cancel;
use crate::quality::{QualityParams, RobustParams};
use crate::search::Settings;

/// How one call may run: the most it may cost and the flag that stops it.
#[derive(Clone, Copy, Debug)]
pub struct Budget<'a> {
    /// Largest estimated cost, work units; `None`: no limit.
    pub max_cost: Option<f64>,
    /// Set when the call's answer is no longer wanted.
    pub cancel: &'a Cancel,
}

static NEVER: Cancel = Cancel::never();

impl Budget<'static> {
    /// No cost limit, never cancelled: the CLI, tests, benches.
    pub const UNLIMITED: Budget<'static> = Budget {
        max_cost: None,
        cancel: &NEVER,
    };
}

impl<'a> Budget<'a> {
    /// The limit of `limits`, stopped by `cancel`.
    pub fn new(limits: &super::Limits, cancel: &'a Cancel) -> Self {
        Budget {
            max_cost: limits.max_request_cost,
            cancel,
        }
    }

    /// [`Error::Cancelled`] once the flag is set.
    pub fn check(&self) -> Result<(), Error> {
        if self.cancel.is_cancelled() {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}

/// Work units of scoring one finger of one candidate in the first pass.
const PER_FINGER_SCORED: f64 = 1.0;
/// Work units of posing one candidate with a hand model (approach, closing,
/// collision), averaged over the candidates a search prices: most are never posed.
const PER_CANDIDATE_POSED: f64 = 4.0;
/// Work units of one pose check (the robustness's perturbed poses, a checked pose).
const PER_POSE_CHECK: f64 = 600.0;
/// Work units of the optimal baseline (an SOCP) of one grasp.
const PER_OPTIMUM: f64 = 300.0;
/// Work units of one 6-D wrench hull of `points` wrenches for ε and force closure (the
/// nearest facets), read off [`HULL_TIMES`].
fn per_hull(points: f64) -> f64 {
    log_log(&HULL_TIMES, points)
}
/// (wrenches, microseconds) of one hull, measured on the robust samples of searches on
/// `builtin:can` with 3 fingers and 8, 16, 32 and 63 cone edges (BENCHMARKS.md,
/// "Request cost"); the first row stands for the fixed cost of a small hull.
const HULL_TIMES: [(f64, f64); 5] = [
    (1.0, 5.0),
    (24.0, 14.5),
    (48.0, 21.0),
    (96.0, 31.0),
    (189.0, 46.5),
];
/// Work units of the whole hull of `points` wrenches that the reported volume needs
/// (every facet), read off [`VOLUME_TIMES`].
fn per_volume(points: f64) -> f64 {
    log_log(&VOLUME_TIMES, points)
}
/// (wrenches, microseconds) of one hull volume: `benches/quality.rs`, "evaluate 3
/// contacts x e edges" less its ε, e = 8, 16, 32, 63 (BENCHMARKS.md, "Request cost").
const VOLUME_TIMES: [(f64, f64); 5] = [
    (1.0, 50.0),
    (24.0, 140.0),
    (48.0, 1300.0),
    (96.0, 10300.0),
    (189.0, 110000.0),
];
/// `table` read at `x` on a log-log line between its rows, and past its end along its
/// last slope: the facets of a hull multiply fast with its wrenches.
fn log_log(table: &[(f64, f64)], x: f64) -> f64 {
    let ln = |v: f64| v.max(1.0).ln();
    let at = table
        .windows(2)
        .find(|w| x <= w[1].0)
        .unwrap_or(&table[table.len() - 2..]);
    let ((x0, y0), (x1, y1)) = (at[0], at[1]);
    let slope = (ln(y1) - ln(y0)) / (ln(x1) - ln(x0));
    (ln(y0) + slope * (ln(x) - ln(x0))).exp()
}
/// At most this many force-closure checks for the GraspNet score (its friction steps).
const GRASPNET_CHECKS: f64 = crate::quality::GRASPNET_MUS.len() as f64;

/// One product of sizes in an estimate, and the fields that lower it.
#[derive(Clone, Debug)]
struct Term {
    /// What is counted, e.g. "candidates × fingers".
    what: &'static str,
    /// The factors, written out: "20000 candidates × 3 fingers".
    product: String,
    units: f64,
    /// The request fields (JSON pointers) that lower it, most effective first.
    lower: &'static [&'static str],
}

/// A request's estimated work: a sum of products.
#[derive(Clone, Debug, Default)]
pub struct Estimate {
    terms: Vec<Term>,
}

impl Estimate {
    /// The estimate in work units.
    pub fn total(&self) -> f64 {
        self.terms.iter().map(|t| t.units).sum()
    }

    fn add(
        &mut self,
        what: &'static str,
        product: String,
        units: f64,
        lower: &'static [&'static str],
    ) {
        if units > 0.0 {
            self.terms.push(Term {
                what,
                product,
                units,
                lower,
            });
        }
    }

    /// Refuses the request (422 `too-costly`) when the estimate is over `max`, naming
    /// the largest product and the field to lower. `what` names the request ("this
    /// search"); `max` of `None` admits everything.
    pub fn admit(&self, what: &str, max: Option<f64>) -> Result<(), Error> {
        let total = self.total();
        tracing::debug!(what, estimate = total, "request cost estimated");
        let Some(max) = max else { return Ok(()) };
        if total <= max {
            return Ok(());
        }
        let Some(big) = self.terms.iter().max_by(|a, b| a.units.total_cmp(&b.units)) else {
            return Ok(());
        };
        let fields = big
            .lower
            .iter()
            .map(|p| p.trim_start_matches('/').replace('/', "."))
            .collect::<Vec<_>>()
            .join(", ");
        Err(Error::TooCostly {
            pointer: big.lower.first().copied().unwrap_or("").to_owned(),
            detail: format!(
                "{what} is estimated at {} work units (about a microsecond of one core each), \
                 over this server's --max-request-cost of {}; {:.0}% of it is {}: {}. \
                 Lower {fields}, or ask the operator to raise --max-request-cost",
                units(total),
                units(max),
                100.0 * big.units / total,
                big.what,
                big.product,
            ),
        })
    }
}

/// A count as a person reads it: 37,000,000 as "3.7e7", small ones whole.
fn units(v: f64) -> String {
    if v < 1e6 {
        format!("{v:.0}")
    } else {
        format!("{v:.2e}")
    }
}

/// The quality measures of `grasps` grasps of `fingers` contacts each: ε, the GraspNet
/// score and, when asked, the robust samples, each a hull of fingers × cone edges.
fn quality(
    e: &mut Estimate,
    grasps: f64,
    fingers: usize,
    params: &QualityParams,
    robust: Option<&RobustParams>,
    lower: &'static [&'static str],
) {
    let samples = robust.map_or(0, |r| r.samples) as f64;
    let hulls = 1.0 + GRASPNET_CHECKS + samples;
    let points = (fingers * params.cone_edges) as f64;
    e.add(
        "the quality measures: grasps × hulls × hull size",
        format!(
            "{grasps} grasps × {hulls} hulls each (ε, up to {GRASPNET_CHECKS} GraspNet \
             checks, {samples} robust samples) of {fingers} fingers × {} cone edges",
            params.cone_edges
        ),
        grasps * hulls * per_hull(points),
        lower,
    );
    e.add(
        "the hull volumes: grasps × one full hull",
        format!(
            "{grasps} grasps × one full hull (the reported volume) of {fingers} fingers × {} \
             cone edges",
            params.cone_edges
        ),
        grasps * per_volume(points),
        &lower[1..],
    );
}

/// A search of `settings` with `fingers_max` fingers at most; `posed`: with a hand
/// model. Quality measures are taken of every result (and of the finalists when the
/// objective ranks by ε).
pub fn search(
    settings: &Settings,
    fingers_max: usize,
    posed: bool,
    jaw: bool,
    params: &QualityParams,
    robust: Option<&RobustParams>,
) -> Estimate {
    let mut e = Estimate::default();
    let candidates = settings.candidates as f64;
    e.add(
        "candidates × fingers",
        format!("{candidates} candidates × {fingers_max} fingers"),
        candidates * fingers_max as f64 * PER_FINGER_SCORED,
        &["/search/candidates", "/hand/fingers"],
    );
    if posed {
        e.add(
            "posed candidates",
            format!("up to {candidates} candidates posed with the hand model"),
            candidates * PER_CANDIDATE_POSED,
            &["/search/candidates"],
        );
    }
    let top_k = settings.top_k as f64;
    let finalists = 2.0 * top_k;
    quality(
        &mut e,
        top_k,
        fingers_max,
        params,
        robust,
        &[
            "/quality/robust/samples",
            "/quality/cone_edges",
            "/search/top_k",
        ],
    );
    if settings.objective == crate::search::params::Objective::Both {
        e.add(
            "the finalists' ε: finalists × hull size",
            format!(
                "{finalists} finalists × one hull of {fingers_max} fingers × {} cone edges",
                params.cone_edges
            ),
            finalists * per_hull((fingers_max * params.cone_edges) as f64),
            &["/quality/cone_edges", "/search/top_k"],
        );
    }
    if let (Some(noise), true) = (settings.robustness, jaw) {
        e.add(
            "the robustness: finalists × perturbed poses",
            format!(
                "{finalists} finalists × {} perturbed pose checks",
                noise.samples
            ),
            finalists * noise.samples as f64 * PER_POSE_CHECK,
            &["/search/pose_noise/samples", "/search/top_k"],
        );
    }
    if settings.optimal {
        e.add(
            "the optimal baselines",
            format!("{top_k} results × one SOCP"),
            top_k * PER_OPTIMUM,
            &["/search/top_k"],
        );
    }
    e
}

/// An evaluation of one contact set of `fingers` contacts, with quality measures when
/// asked and the optimal baseline when `optimal`.
pub fn evaluate(
    fingers: usize,
    optimal: bool,
    quality_asked: Option<(&QualityParams, Option<&RobustParams>)>,
) -> Estimate {
    let mut e = Estimate::default();
    if let Some((params, robust)) = quality_asked {
        quality(
            &mut e,
            1.0,
            fingers,
            params,
            robust,
            &["/quality/robust/samples", "/quality/cone_edges"],
        );
    }
    if optimal {
        e.add(
            "the optimal baseline",
            "one SOCP".to_owned(),
            PER_OPTIMUM,
            &["/optimal"],
        );
    }
    e
}

/// A pose check of `poses` poses of a hand of `fingers` fingers, each with its
/// quality measures.
pub fn poses(
    poses: usize,
    fingers: usize,
    params: &QualityParams,
    robust: Option<&RobustParams>,
) -> Estimate {
    let mut e = Estimate::default();
    let n = poses as f64;
    e.add(
        "the poses checked",
        format!("{n} poses"),
        n * PER_POSE_CHECK,
        &["/poses"],
    );
    quality(
        &mut e,
        n,
        fingers,
        params,
        robust,
        &["/quality/robust/samples", "/quality/cone_edges", "/poses"],
    );
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::Vec3;

    fn params(cone_edges: usize) -> QualityParams {
        QualityParams {
            cone_edges,
            ..QualityParams::new(0.05, Vec3::zeros())
        }
    }

    #[test]
    fn the_largest_product_is_named_with_the_field_to_lower() {
        let robust = RobustParams {
            samples: 10_000,
            position_sigma: 0.002,
            normal_sigma_deg: 2.0,
            mu_sigma: 0.0,
            seed: 1,
        };
        let e = evaluate(4, false, Some((&params(63), Some(&robust))));
        assert!(e.admit("this evaluation", None).is_ok());
        assert!(e.admit("this evaluation", Some(e.total())).is_ok());
        let Err(Error::TooCostly { pointer, detail }) = e.admit("this evaluation", Some(1000.0))
        else {
            panic!("an estimate over the limit is refused");
        };
        assert_eq!(pointer, "/quality/robust/samples");
        assert!(detail.contains("10007 hulls"), "{detail}");
        assert!(detail.contains("63 cone edges"), "{detail}");
        assert!(
            detail.contains("quality.robust.samples, quality.cone_edges"),
            "{detail}"
        );
        assert!(detail.contains("--max-request-cost of 1000"), "{detail}");
    }

    #[test]
    fn a_hull_costs_what_was_measured_and_more_with_more_wrenches() {
        for (points, micros) in HULL_TIMES {
            assert!(
                (per_hull(points) - micros).abs() < 1e-6 * micros,
                "{points}"
            );
        }
        assert!((per_hull(36.0) - 18.0).abs() < 0.1, "{}", per_hull(36.0));
        let mut last = 0.0;
        for points in [2.0, 16.0, 30.0, 100.0, 189.0, 252.0, 640.0] {
            let now = per_hull(points);
            assert!(now > last, "{points}: {now} after {last}");
            last = now;
        }
        // Past the table, along its last slope: 252 wrenches (4 fingers × 63 edges).
        assert!(per_hull(252.0) > 1.1 * per_hull(189.0));
        for (points, micros) in VOLUME_TIMES {
            assert!((per_volume(points) - micros).abs() < 1e-6 * micros);
        }
        // The volume's full hull outgrows ε's nearest facets.
        assert!(per_volume(96.0) > 5.0 * per_hull(96.0));
    }
}
