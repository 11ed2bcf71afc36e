//! The candidates' first pass: seeded chunks of generated contact sets, each scored by
//! the force core; the caller keeps the feasible ones as it needs (a diverse best list,
//! or the best by rank for the pose stage).
//!
//! Determinism: chunk `j` of finger count `n` draws from its own generator seeded from
//! `(seed, n, j)`, so a chunk's candidates are the same whichever thread runs it, and
//! running it again gives them again (the pose stage relies on that, see
//! [`super::posing`]).

use super::assess::Judge;
use super::candidates::{ContactSet, Geometry, generate, on_allowed_surface};
use super::constraints::Rejection;
use super::outcome::Stats;
use super::params::{Hand, Settings, Strategy};
use super::problem::Problem;
use super::rank::Ranked;
use crate::force::Evaluation;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Candidates generated per chunk: the unit of parallel work and of seeding.
pub const CHUNK: usize = 256;

/// One chunk of work.
#[derive(Clone, Copy, Debug)]
pub struct Job {
    fingers: usize,
    chunk: u64,
    /// Index of the chunk's first candidate among this finger count's candidates.
    first: u64,
    count: usize,
}

/// Splits `settings.candidates` evenly over the finger counts, then into chunks.
pub fn jobs(hand: &Hand, settings: &Settings) -> Vec<Job> {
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
pub fn stream_seed(seed: u64, fingers: usize, chunk: u64, salt: u64) -> u64 {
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

/// Generates and scores the candidates of `job`, handing each feasible one to `keep`;
/// gives the chunk's counts.
pub fn run_chunk(
    job: &Job,
    problem: &Problem<'_>,
    geometry: &Geometry,
    judge: &Judge<'_>,
    mut keep: impl FnMut(Ranked),
) -> Stats {
    let settings = problem.settings;
    let mut rng = ChaCha8Rng::seed_from_u64(stream_seed(settings.seed, job.fingers, job.chunk, 0));
    let mut stats = Stats::default();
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
        if !on_allowed_surface(problem.object, geometry, &set) {
            stats.rejected.add(Rejection::InferredSurface);
            continue;
        }
        let Some(score) = judge.score(
            &set,
            &mut scratch,
            &mut stats.rejected,
            &mut stats.evaluated,
        ) else {
            continue;
        };
        if settings.min_score.is_some_and(|m| score < m) {
            stats.rejected.below_min_score(score);
            continue;
        }
        stats.feasible += 1;
        keep(Ranked {
            score,
            key: key_of(job.fingers, index),
            contacts: set.clone(),
            strategy,
            refined: false,
            plan: None,
            robustness: None,
        });
    }
    stats
}
