//! The search: candidates in seeded chunks over rayon, the best kept per chunk, merged in
//! chunk order, refined, re-ranked, and the optimum solved for the results.
//!
//! Determinism: chunk `j` of finger count `n` draws from its own generator seeded from
//! `(seed, n, j)` and chunks are merged in index order, so the answer is the same
//! whatever the number of threads.

use super::assess::{Assessed, Judge};
use super::candidates::{ContactSet, Geometry, generate};
use super::constraints::{Rejection, Rejections};
use super::gripper::{Gripper, HandPlan};
use super::hint::explain;
use super::load::Stability;
use super::params::{Hand, Objective, Settings, Strategy};
use super::rank::{Ranked, TopList};
use super::refine::refine;
use crate::force::Vec3;
use crate::force::optimal::{self, Optimal};
use crate::force::{Evaluation, Interaction, Load, Method, Options, Real, WrenchAxis};
use crate::hand::suppress::pose_distance;
use crate::object::PreparedObject;
use crate::quality::{self, Measures, QualityParams, RobustParams};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Candidates generated per chunk: the unit of parallel work and of seeding.
pub const CHUNK: usize = 256;

/// What to search.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    pub object: &'a PreparedObject,
    /// The wrench the fingers must supply (see `load::TaskLoad::supplied`).
    pub load: Load,
    /// Gravity's direction and the centre of mass (`TaskLoad::stability`), for the
    /// stability of two-contact grasps; `None` without gravity.
    pub stability: Option<Stability>,
    pub hand: &'a Hand,
    pub settings: &'a Settings,
    /// The hand model: with one, every result also gets a hand pose.
    pub gripper: Option<&'a Gripper>,
    /// How the quality measures are taken (docs/quality.md): with them every result
    /// carries its measures, and objectives `closure` and `both` rank by ε.
    pub quality: Option<&'a QualityParams>,
    /// Dex-Net's robust ε for every result, when asked for.
    pub robust: Option<&'a RobustParams>,
}

/// One ranked grasp.
#[derive(Clone, Debug)]
pub struct Grasp {
    /// 1 for the best.
    pub rank: usize,
    pub contacts: ContactSet,
    pub assessed: Assessed,
    pub strategy: Strategy,
    pub refined: bool,
    /// The SOCP optimum on the true cones, when `settings.optimal`.
    pub optimal: Option<Optimal>,
    /// The hand pose (object frame), when the problem has a hand model.
    pub plan: Option<HandPlan>,
    /// Force closure, ε, volume, the GraspNet score (and the robust ε), when the
    /// problem has quality parameters.
    pub measures: Option<Measures>,
}

/// Counts of one search.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Candidates asked for.
    pub candidates: u64,
    /// Contact sets placed on the surface.
    pub generated: u64,
    /// Candidates whose generator found no set (a ray missed, no opposing face).
    pub generation_failed: u64,
    /// Candidates the force core evaluated (those past the geometric checks).
    pub evaluated: u64,
    /// Candidates that passed every contact and force constraint and `min_score`.
    pub feasible: u64,
    /// Feasible candidates the pose stage planned a hand pose for: those that could
    /// still enter the best list (planning the others would not change the answer).
    /// Its refusals are counted in `rejected` (`approach`, `workspace`, `reach`,
    /// `collision`, `keep_out`).
    pub posed: u64,
    pub rejected: Rejections,
    /// Generated sets per strategy: uniform, antipodal, axis.
    pub by_strategy: [u64; 3],
    /// Results whose contacts the local refinement moved.
    pub refined: u64,
    pub elapsed: Duration,
}

/// A finished search.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub axis: WrenchAxis,
    pub grasps: Vec<Grasp>,
    pub stats: Stats,
    /// What to relax, when no grasp survived.
    pub hint: Option<String>,
}

/// Why a search could not start.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SearchError {
    /// The load has no force, so it has no wrench axis (Kumar & Waldron need one).
    #[error(
        "the load has no force, so its wrench axis is undefined; give gravity with a mass or a task force"
    )]
    NoLoadForce,
}

/// One chunk of work.
#[derive(Clone, Copy, Debug)]
struct Job {
    fingers: usize,
    chunk: u64,
    /// Index of the chunk's first candidate among this finger count's candidates.
    first: u64,
    count: usize,
}

#[derive(Default)]
struct ChunkResult {
    stats: Stats,
    best: Option<TopList>,
}

/// Splits `settings.candidates` evenly over the finger counts, then into chunks.
fn plan(hand: &Hand, settings: &Settings) -> Vec<Job> {
    let counts: Vec<usize> = (hand.fingers_min..=hand.fingers_max).collect();
    let per = settings.candidates / counts.len();
    let extra = settings.candidates % counts.len();
    let mut jobs = Vec::new();
    for (i, &fingers) in counts.iter().enumerate() {
        let total = per + usize::from(i < extra);
        let mut first = 0;
        let mut chunk = 0;
        while first < total {
            let count = CHUNK.min(total - first);
            jobs.push(Job {
                fingers,
                chunk,
                first: first as u64,
                count,
            });
            first += count;
            chunk += 1;
        }
    }
    jobs
}

/// The strategy of candidate `index` under `strategy` (mixed cycles through the three).
fn strategy_of(strategy: Strategy, index: u64) -> Strategy {
    match strategy {
        Strategy::Mixed => {
            [Strategy::Uniform, Strategy::Antipodal, Strategy::Axis][(index % 3) as usize]
        }
        s => s,
    }
}

fn strategy_slot(s: Strategy) -> usize {
    match s {
        Strategy::Uniform | Strategy::Mixed => 0,
        Strategy::Antipodal => 1,
        Strategy::Axis => 2,
    }
}

/// Mixes the request seed with a stream label (SplitMix64) so neighbouring chunks get
/// unrelated generators.
fn stream_seed(seed: u64, fingers: usize, chunk: u64, salt: u64) -> u64 {
    let mut z = seed
        ^ (fingers as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ chunk.wrapping_mul(0xD1B5_4A32_D192_ED03)
        ^ salt.wrapping_mul(0x94D0_49BB_1331_11EB);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Global, unique candidate key: finger count in the top bits, index below.
fn key_of(fingers: usize, index: u64) -> u64 {
    ((fingers as u64) << 48) | index
}

/// The near-duplicate distance of a search.
fn diversity(settings: &Settings, radius: Real) -> Real {
    settings.diversity.unwrap_or(0.1 * radius)
}

/// Runs the search.
pub fn run(problem: &Problem<'_>) -> Result<Outcome, SearchError> {
    let started = Instant::now();
    let axis = WrenchAxis::of_load(&problem.load).ok_or(SearchError::NoLoadForce)?;
    let hand = problem.hand;
    let settings = problem.settings;
    let geometry = Geometry::new(problem.object, &axis, hand.mu);
    let judge = Judge {
        load: &problem.load,
        stability: problem.stability.as_ref(),
        axis: &axis,
        hand,
        weights: &settings.weights,
        options: Options {
            method: Method::I,
            interaction: Interaction::Combinatorial,
            safety: hand.safety,
        },
        objective: settings.objective,
        quality: problem.quality,
    };
    let spread = diversity(settings, geometry.radius);
    let centre = problem.object.com.unwrap_or_else(|| {
        let (lo, hi) = problem.object.aabb();
        (lo + hi) / 2.0
    });
    let pose_of = |set: &ContactSet| -> Result<Option<HandPlan>, Rejection> {
        problem
            .gripper
            .map(|g| g.plan(problem.object, set, &centre, &hand.keep_out))
            .transpose()
    };
    let keep = 4 * settings.top_k + 8;
    let jobs = plan(hand, settings);
    let chunks: Vec<ChunkResult> = jobs
        .par_iter()
        .map(|job| run_chunk(job, problem, &geometry, &judge, &pose_of, keep, spread))
        .collect();

    let mut stats = Stats {
        candidates: settings.candidates as u64,
        ..Stats::default()
    };
    let mut best = TopList::new(keep, spread);
    for c in chunks {
        add_stats(&mut stats, &c.stats);
        if let Some(list) = c.best {
            best.merge(list);
        }
    }

    let mut finalists = best.into_vec();
    finalists.truncate(2 * settings.top_k);
    if settings.refine {
        finalists.par_iter_mut().for_each(|cand| {
            let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(settings.seed, 0, cand.key, 1));
            refine(
                cand,
                problem.object,
                &judge,
                &pose_of,
                geometry.radius,
                &mut rng,
            );
        });
        stats.refined = finalists.iter().filter(|c| c.refined).count() as u64;
    }
    if settings.objective == Objective::Both && problem.quality.is_some() {
        // ε joins the ranking here: a hull for each finalist, not for every candidate.
        finalists.par_iter_mut().for_each(|cand| {
            if let Some(a) = judge.assess(&cand.contacts, &mut Rejections::default()) {
                cand.score = a.score;
            }
        });
        if let Some(min) = settings.min_score {
            finalists.retain(|c| c.score >= min);
        }
    }
    // A jaw's finalists are settled where its pads close (docs/search.md, "Round
    // trips"): their contacts replaced, judged again, dropped (and counted) if they fail.
    if let Some(g) = problem.gripper {
        let settled: Vec<Result<Ranked, Rejection>> = finalists
            .into_par_iter()
            .map(|cand| settle(g, cand, problem, &judge))
            .collect();
        finalists = Vec::with_capacity(settled.len());
        for s in settled {
            match s {
                Ok(c) => finalists.push(c),
                Err(reason) => stats.rejected.add(reason),
            }
        }
    }
    let mut ranked = TopList::new(finalists.len(), spread);
    for f in finalists {
        ranked.offer(f);
    }
    let chosen = select(ranked.into_vec(), settings);
    let grasps: Vec<Grasp> = chosen
        .into_par_iter()
        .enumerate()
        .filter_map(|(i, r)| finish(i + 1, r, problem, &judge))
        .collect();
    let hint = grasps
        .is_empty()
        .then(|| explain(&stats.rejected, hand, settings, stats.generated));
    stats.elapsed = started.elapsed();
    Ok(Outcome {
        axis,
        grasps,
        stats,
        hint,
    })
}

/// The best `top_k` of `ranked` (best first), dropping a result whose hand pose is
/// within `settings.pose_nms` of a better kept one.
fn select(ranked: Vec<Ranked>, settings: &Settings) -> Vec<Ranked> {
    let mut kept: Vec<Ranked> = Vec::with_capacity(settings.top_k);
    for r in ranked {
        if kept.len() == settings.top_k {
            break;
        }
        let duplicate = match (&settings.pose_nms, &r.plan) {
            (Some(nms), Some(plan)) => kept.iter().any(|k| {
                k.plan.as_ref().is_some_and(|kp| {
                    let jaw = matches!(plan, HandPlan::Jaw(_));
                    let (dt, dr) = pose_distance(kp.pose(), plan.pose(), jaw);
                    dt <= nms.translation && dr <= nms.rotation_deg
                })
            }),
            _ => false,
        };
        if !duplicate {
            kept.push(r);
        }
    }
    kept
}

fn add_stats(total: &mut Stats, s: &Stats) {
    total.generated += s.generated;
    total.posed += s.posed;
    total.generation_failed += s.generation_failed;
    total.evaluated += s.evaluated;
    total.feasible += s.feasible;
    total.rejected.merge(&s.rejected);
    for (a, b) in total.by_strategy.iter_mut().zip(s.by_strategy) {
        *a += b;
    }
}

/// Plans the hand pose of a contact set (`Ok(None)` without a hand model).
type PoseOf<'a> = dyn Fn(&ContactSet) -> Result<Option<HandPlan>, Rejection> + Sync + 'a;

fn run_chunk(
    job: &Job,
    problem: &Problem<'_>,
    geometry: &Geometry,
    judge: &Judge<'_>,
    pose_of: &PoseOf<'_>,
    keep: usize,
    spread: Real,
) -> ChunkResult {
    let settings = problem.settings;
    let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(settings.seed, job.fingers, job.chunk, 0));
    let mut stats = Stats::default();
    let mut best = TopList::new(keep, spread);
    let mut set = ContactSet::new();
    let mut scratch = Evaluation::default();
    for i in 0..job.count as u64 {
        let index = job.first + i;
        let strategy = strategy_of(settings.strategy, index);
        if !generate(
            strategy,
            problem.object,
            geometry,
            job.fingers,
            &mut rng,
            &mut set,
        ) {
            stats.generation_failed += 1;
            continue;
        }
        stats.generated += 1;
        stats.by_strategy[strategy_slot(strategy)] += 1;
        if let Some(score) = judge.score(
            &set,
            &mut scratch,
            &mut stats.rejected,
            &mut stats.evaluated,
        ) {
            if settings.min_score.is_some_and(|m| score < m) {
                stats.rejected.below_min_score(score);
                continue;
            }
            stats.feasible += 1;
            let plan = if problem.gripper.is_some() {
                if !best.admits(score) {
                    continue;
                }
                stats.posed += 1;
                match pose_of(&set) {
                    Ok(plan) => plan,
                    Err(reason) => {
                        stats.rejected.add(reason);
                        continue;
                    }
                }
            } else {
                None
            };
            best.offer(Ranked {
                score,
                key: key_of(job.fingers, index),
                contacts: set.clone(),
                strategy,
                refined: false,
                plan,
            });
        }
    }
    ChunkResult {
        stats,
        best: Some(best),
    }
}

/// A finalist with a jaw plan, its contacts replaced by where the pads close at the
/// pose and scored again there; other plans unchanged.
fn settle(
    gripper: &Gripper,
    mut cand: Ranked,
    problem: &Problem<'_>,
    judge: &Judge<'_>,
) -> Result<Ranked, Rejection> {
    let Some(plan) = &cand.plan else {
        return Ok(cand);
    };
    let Some((plan, contacts)) = gripper.settle(problem.object, plan, &problem.hand.keep_out)?
    else {
        return Ok(cand);
    };
    let mut rejected = Rejections::default();
    let assessed = judge.assess(&contacts, &mut rejected).ok_or_else(|| {
        Rejection::ALL
            .into_iter()
            .find(|r| rejected.count(*r) > 0)
            .unwrap_or(Rejection::Infeasible)
    })?;
    if problem
        .settings
        .min_score
        .is_some_and(|m| assessed.score < m)
    {
        return Err(Rejection::MinScore);
    }
    cand.contacts = contacts;
    cand.score = assessed.score;
    cand.plan = Some(plan);
    Ok(cand)
}

/// Re-assesses a ranked candidate for its full result and solves its optimum.
fn finish(rank: usize, r: Ranked, problem: &Problem<'_>, judge: &Judge<'_>) -> Option<Grasp> {
    let assessed = judge.assess(&r.contacts, &mut Rejections::default())?;
    let contacts = judge.contacts(&r.contacts);
    let optimal = problem.settings.optimal.then(|| {
        optimal::solve(
            &contacts,
            &problem.load,
            &judge.options,
            &assessed.evaluation,
        )
    });
    let project = |p: &Vec3| {
        let s = problem.object.project(p);
        let ok = s
            .position
            .iter()
            .chain(s.normal.iter())
            .all(|x| x.is_finite());
        ok.then_some((s.position, s.normal))
    };
    let measures = problem
        .quality
        .map(|q| quality::measure(&contacts, q, problem.robust, &project));
    Some(Grasp {
        rank,
        contacts: r.contacts,
        assessed,
        strategy: r.strategy,
        refined: r.refined,
        optimal,
        plan: r.plan,
        measures,
    })
}
