//! The search: candidates in seeded chunks over rayon ([`super::chunks`]), the best kept
//! per chunk, merged in chunk order (with a hand model: posed in rank order,
//! [`super::posing`]), refined, re-ranked, and the optimum solved for the results.
//!
//! Determinism: every chunk draws from its own seeded generator and chunks are merged in
//! index order, so the answer is the same whatever the number of threads.

use super::assess::Judge;
use super::candidates::{ContactSet, Geometry};
use super::chunks::{self, run_chunk, stream_seed};
use super::constraints::{Refusal, Rejection, Rejections};
use super::finalists::{self, Finalist, Ranking, Tally};
use super::gripper::HandPlan;
use super::hint::explain;
use super::outcome::{Grasp, ObstacleRefusals, Outcome, SceneClearance, Stats};
use super::params::{ContactsOn, Objective, Settings};
use super::posing::{self, ChunkPool};
use super::problem::{Problem, SearchError};
use super::rank::{Ranked, TopList};
use super::refine::refine;
use super::robustness;
use super::score::Scores;
use super::verdict::PoseStatus;
use crate::cancel::Cancel;
use crate::force::Vec3;
use crate::force::optimal;
use crate::force::{Evaluation, Interaction, Method, Options, Real, WrenchAxis};
use crate::hand::HandKind;
use crate::hand::suppress::pose_distance;
use crate::quality;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::Instant;

/// The near-duplicate distance of a search.
fn diversity(settings: &Settings, radius: Real) -> Real {
    settings.diversity.unwrap_or(0.1 * radius)
}

/// Runs the search.
pub fn run(problem: &Problem<'_>) -> Result<Outcome, SearchError> {
    run_until(problem, &Cancel::never())
}

/// [`run`], stopping within a chunk, a batch of poses, a finalist or a robust sample
/// once `cancel` is set, with [`SearchError::Cancelled`].
pub fn run_until(problem: &Problem<'_>, cancel: &Cancel) -> Result<Outcome, SearchError> {
    let started = Instant::now();
    let axis = WrenchAxis::of_load(&problem.load).ok_or(SearchError::NoLoadForce)?;
    let hand = problem.hand;
    let settings = problem.settings;
    let mut geometry = Geometry::new(problem.object, &axis, hand.mu);
    geometry.observed_only =
        settings.contacts_on == ContactsOn::Observed && problem.object.from_cloud();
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
        patches: [None; super::params::MAX_FINGERS],
    };
    let spread = diversity(settings, geometry.radius);
    let centre = problem.object.com.unwrap_or_else(|| {
        let (lo, hi) = problem.object.aabb();
        (lo + hi) / 2.0
    });
    let pose_of = |set: &ContactSet| -> Result<Option<HandPlan>, Refusal> {
        problem
            .gripper
            .map(|g| {
                let world = g.surroundings(&hand.keep_out, problem.scene);
                g.plan(problem.object, set, &centre, &world)
            })
            .transpose()
    };
    let jobs = chunks::jobs(hand, settings);
    let mut stats = Stats {
        candidates: settings.candidates as u64,
        ..Stats::default()
    };
    // Every feasible candidate of chunk `job`, in generation order.
    let feasible = |job: usize| {
        let mut all = Vec::new();
        if cancel.is_cancelled() {
            return (Stats::default(), all);
        }
        let stats = run_chunk(&jobs[job], problem, &geometry, &judge, |c| all.push(c));
        (stats, all)
    };
    let best = if problem.gripper.is_some() {
        let results: Vec<(Stats, ChunkPool)> = (0..jobs.len())
            .into_par_iter()
            .map(|job| {
                let (stats, all) = feasible(job);
                (stats, ChunkPool::new(job, all))
            })
            .collect();
        let mut pools = Vec::with_capacity(results.len());
        for (s, pool) in results {
            add_stats(&mut stats, &s);
            pools.push(pool);
        }
        // Only the finalists are kept past here, so only they need poses.
        let rerun = |job: usize| feasible(job).1;
        let pose = |cand: &Ranked| -> Result<Ranked, Refusal> {
            let plan = pose_of(&cand.contacts)?;
            settle(
                problem,
                &judge,
                Ranked {
                    plan,
                    ..cand.clone()
                },
            )
        };
        posing::pose_in_rank_order(
            pools,
            2 * settings.top_k,
            spread,
            &pose,
            &rerun,
            &mut stats,
            cancel,
        )
    } else {
        let capacity = 4 * settings.top_k + 8;
        let results: Vec<(Stats, TopList)> = jobs
            .par_iter()
            .map(|job| {
                let mut list = TopList::new(capacity, spread);
                if cancel.is_cancelled() {
                    return (Stats::default(), list);
                }
                let stats = run_chunk(job, problem, &geometry, &judge, |c| list.offer(c));
                (stats, list)
            })
            .collect();
        let mut best = TopList::new(capacity, spread);
        for (s, list) in results {
            add_stats(&mut stats, &s);
            best.merge(list);
        }
        best
    };

    let mut finalists = best.into_vec();
    finalists.truncate(2 * settings.top_k);
    if settings.refine {
        // A refined jaw grasp is settled again; if it no longer closes, it stays as it was.
        let before = problem.gripper.map(|_| finalists.clone());
        finalists.par_iter_mut().for_each(|cand| {
            if cancel.is_cancelled() {
                return;
            }
            let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(settings.seed, 0, cand.key, 1));
            refine(cand, problem.object, &judge, &pose_of, &geometry, &mut rng);
        });
        if let Some(before) = before {
            finalists = finalists
                .into_par_iter()
                .zip(before)
                .map(|(cand, before)| {
                    if cand.refined {
                        settle(problem, &judge, cand).unwrap_or(before)
                    } else {
                        cand
                    }
                })
                .collect();
        }
        stats.refined = finalists.iter().filter(|c| c.refined).count() as u64;
    }
    let with_epsilon = settings.objective == Objective::Both && problem.quality.is_some();
    let check = match (settings.robustness, problem.gripper) {
        (Some(noise), Some(g)) if g.description.kind == HandKind::ParallelJaw => {
            Some((noise, robustness::pose_check(problem, g, judge.options)))
        }
        _ => None,
    };
    let chosen = if with_epsilon || check.is_some() {
        // ε and the robustness join the ranking here: a hull and up to a few dozen pose
        // checks for each finalist, not for every candidate.
        let list: Vec<Finalist> = finalists
            .into_par_iter()
            .map(|cand| {
                let tally = match (&check, &cand.plan) {
                    (Some((noise, _)), Some(HandPlan::Jaw(jaw))) => {
                        let seed = stream_seed(settings.seed, 0, cand.key, 2);
                        let mut rng = ChaCha8Rng::seed_from_u64(seed);
                        let draws = robustness::draws(noise.samples.max(1), &mut rng);
                        Some(Tally::new(jaw.pose, draws))
                    }
                    _ => None,
                };
                let scores = judge
                    .for_plan(cand.plan.as_ref())
                    .assess(&cand.contacts, &mut Rejections::default())
                    .map(|a| a.scores);
                Finalist {
                    cand,
                    scores,
                    tally,
                }
            })
            .collect();
        let holds = |pose: &crate::hand::Pose, draw: &[Real; 6]| {
            check.as_ref().is_some_and(|(noise, check)| {
                check.jaw_status(&robustness::perturbed(pose, noise, draw)) == PoseStatus::Ok
            })
        };
        let combined = |s: &Scores| judge.combined(s);
        let pick = |ranked: Vec<Ranked>| select(ranked, settings);
        let ranking = Ranking {
            combined: &combined,
            holds: &holds,
            select: &pick,
            spread,
            top_k: settings.top_k,
            min_score: settings.min_score,
        };
        finalists::choose(list, &ranking, cancel)
    } else {
        let mut ranked = TopList::new(finalists.len(), spread);
        for f in finalists {
            ranked.offer(f);
        }
        select(ranked.into_vec(), settings)
    };
    let grasps: Vec<Grasp> = chosen
        .into_par_iter()
        .enumerate()
        .filter_map(|(i, r)| finish(i + 1, r, problem, &judge, cancel))
        .collect();
    if cancel.is_cancelled() {
        return Err(SearchError::Cancelled);
    }
    let hint = grasps.is_empty().then(|| {
        explain(
            &stats.rejected,
            hand,
            settings,
            stats.generated,
            problem.scene,
        )
    });
    if let Some(placed) = problem.scene {
        stats.by_obstacle = (0..placed.len())
            .map(|i| ObstacleRefusals {
                obstacle: placed.label(i).to_owned(),
                refused: stats.rejected.by_obstacle.get(i).copied().unwrap_or(0),
            })
            .collect();
    }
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

/// A candidate with a jaw plan, its contacts replaced by where the pads close at the
/// pose and scored again there (the score without ε, as in the first pass); other
/// candidates unchanged.
fn settle(problem: &Problem<'_>, judge: &Judge<'_>, mut cand: Ranked) -> Result<Ranked, Refusal> {
    let (Some(gripper), Some(plan)) = (problem.gripper, &cand.plan) else {
        return Ok(cand);
    };
    let world = gripper.surroundings(&problem.hand.keep_out, problem.scene);
    let Some((plan, contacts)) = gripper.settle(problem.object, plan, &world)? else {
        return Ok(cand);
    };
    let mut rejected = Rejections::default();
    let score = judge
        .for_plan(Some(&plan))
        .score(&contacts, &mut Evaluation::default(), &mut rejected, &mut 0)
        .ok_or_else(|| {
            Rejection::ALL
                .into_iter()
                .find(|r| rejected.count(*r) > 0)
                .unwrap_or(Rejection::Infeasible)
        })?;
    if problem.settings.min_score.is_some_and(|m| score < m) {
        return Err(Rejection::MinScore.into());
    }
    cand.contacts = contacts;
    cand.score = score;
    cand.plan = Some(plan);
    Ok(cand)
}

/// Re-assesses a ranked candidate for its full result and solves its optimum.
fn finish(
    rank: usize,
    r: Ranked,
    problem: &Problem<'_>,
    judge: &Judge<'_>,
    cancel: &Cancel,
) -> Option<Grasp> {
    if cancel.is_cancelled() {
        return None;
    }
    let judge = &judge.for_plan(r.plan.as_ref());
    let mut assessed = judge.assess(&r.contacts, &mut Rejections::default())?;
    assessed.scores.robustness = r.robustness;
    assessed.score = judge.combined(&assessed.scores);
    let contacts = judge.contacts(&r.contacts);
    let optimal = problem.settings.optimal.then(|| {
        optimal::solve(
            &contacts,
            &problem.load,
            &judge.options,
            &assessed.evaluation,
        )
    });
    let project = |p: &Vec3| problem.object.surface_at(p);
    let measures = problem
        .quality
        .map(|q| quality::measure_until(&contacts, q, problem.robust, &project, cancel));
    let scene = match (problem.gripper, problem.scene, &r.plan) {
        (Some(g), Some(placed), Some(plan)) => g
            .surroundings(&problem.hand.keep_out, Some(placed))
            .nearest(&g.open_boxes(plan))
            .map(|(d, i)| SceneClearance {
                min_distance: d,
                nearest: placed.label(i).to_owned(),
            }),
        _ => None,
    };
    Some(Grasp {
        rank,
        contacts: r.contacts,
        assessed,
        strategy: r.strategy,
        refined: r.refined,
        optimal,
        plan: r.plan,
        measures,
        scene,
        gammas: contacts.iter().map(|c| c.model.gamma()).collect(),
    })
}
