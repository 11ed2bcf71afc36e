//! The pose stage of a search with a hand model: hand poses are planned for the feasible
//! candidates best first, until the best list is full (docs/search.md, "The pose stage").
//!
//! Planning a pose (collision checks against the mesh at every approach) costs far more
//! than scoring a candidate, and with soft pads most antipodal pairs are feasible. So the
//! candidates are ranked first and posed in rank order: a candidate is posed only when
//! every better one has been posed or dropped, and one that is a near-duplicate of a
//! kept one is dropped unposed. A jaw's candidate is also settled where its pads close
//! (docs/search.md, "Round trips"), so that only grasps the pose check will confirm
//! fill the list. The answer is the same whatever the thread count: poses are planned
//! in batches of a fixed size, and offered in rank order.
//!
//! Each chunk hands over only its best [`PER_CHUNK`]. Should the walk reach past the last
//! of a chunk that left candidates out, that chunk is run again in full (it draws the
//! same candidates) and what it left out joins the walk.

use super::constraints::Refusal;
use super::outcome::Stats;
use super::rank::{Ranked, TopList};
use crate::cancel::Cancel;
use crate::force::Real;
use rayon::prelude::*;
use std::cmp::Ordering;

/// Feasible candidates a chunk hands to the pose stage.
pub const PER_CHUNK: usize = 64;
/// Candidates posed at once: a fixed size, so that the answer does not depend on the
/// thread count.
const BATCH: usize = 16;

/// Gives a candidate its hand pose (for a jaw, settled where its pads close: its
/// contacts and score may change), or says why it has none.
pub type Posed<'a> = dyn Fn(&Ranked) -> Result<Ranked, Refusal> + Sync + 'a;

/// One chunk's candidates for the pose stage, best first.
pub struct ChunkPool {
    pub best: Vec<Ranked>,
    /// The chunk's index among the jobs, when it left feasible candidates out.
    pub cut: Option<usize>,
}

impl ChunkPool {
    /// The best [`PER_CHUNK`] of the feasible candidates `all` of chunk `job`.
    pub fn new(job: usize, mut all: Vec<Ranked>) -> ChunkPool {
        // The order is total (keys are unique), so an unstable sort is deterministic.
        let cut = all.len() > PER_CHUNK;
        if cut {
            all.select_nth_unstable_by(PER_CHUNK, Ranked::rank_cmp);
            all.truncate(PER_CHUNK);
        }
        all.sort_unstable_by(Ranked::rank_cmp);
        ChunkPool {
            best: all,
            cut: cut.then_some(job),
        }
    }
}

/// The best `capacity` distinct candidates of `pools` that have a hand pose (as `pose`
/// gives it). `rerun(job)` gives every feasible candidate of a chunk, in any order (the
/// chunk run again in full).
pub fn pose_in_rank_order(
    pools: Vec<ChunkPool>,
    capacity: usize,
    spread: Real,
    pose: &Posed<'_>,
    rerun: &(dyn Fn(usize) -> Vec<Ranked> + Sync),
    stats: &mut Stats,
    cancel: &Cancel,
) -> TopList {
    // A cut chunk's left-out candidates all rank after its last kept one.
    let mut cuts: Vec<(usize, Ranked)> = Vec::new();
    let mut pool: Vec<Ranked> = Vec::new();
    for p in pools {
        if let (Some(job), Some(last)) = (p.cut, p.best.last()) {
            cuts.push((job, last.clone()));
        }
        pool.extend(p.best);
    }
    pool.sort_by(Ranked::rank_cmp);
    let mut best = TopList::new(capacity, spread);
    let mut next = 0;
    while !best.is_full() && !cancel.is_cancelled() {
        // Past this candidate, a cut chunk may have left a better one out.
        let bound = cuts
            .iter()
            .map(|(_, last)| last)
            .min_by(|a, b| a.rank_cmp(b));
        let mut batch: Vec<usize> = Vec::with_capacity(BATCH);
        while batch.len() < BATCH && next < pool.len() {
            let c = &pool[next];
            if bound.is_some_and(|b| b.rank_cmp(c) == Ordering::Less) {
                break;
            }
            if !best.covers(&c.contacts) {
                batch.push(next);
            }
            next += 1;
        }
        if batch.is_empty() {
            if cuts.is_empty() {
                break;
            }
            let mut rest: Vec<Ranked> = pool.split_off(next);
            let reruns: Vec<Vec<Ranked>> = cuts.par_iter().map(|(job, _)| rerun(*job)).collect();
            for ((_, last), all) in cuts.drain(..).zip(reruns) {
                rest.extend(
                    all.into_iter()
                        .filter(|r| last.rank_cmp(r) == Ordering::Less),
                );
            }
            rest.sort_by(Ranked::rank_cmp);
            pool = rest;
            next = 0;
            continue;
        }
        let posed: Vec<Result<Ranked, Refusal>> =
            batch.par_iter().map(|&i| pose(&pool[i])).collect();
        stats.posed += batch.len() as u64;
        for p in posed {
            match p {
                Ok(candidate) => best.offer(candidate),
                Err(refusal) => stats.rejected.refuse(&refusal),
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::Vec3;
    use crate::object::SurfacePoint;
    use crate::search::params::Strategy;

    /// Chunk `c`'s candidates, best first: distinct places, scores from an LCG.
    fn chunk(c: u64, n: u64) -> Vec<Ranked> {
        let mut state = c
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut out: Vec<Ranked> = (0..n)
            .map(|i| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                let key = c * 1000 + i;
                Ranked {
                    score: (state >> 11) as Real / (1u64 << 53) as Real,
                    key,
                    contacts: [0.0, 1.0]
                        .iter()
                        .map(|y| SurfacePoint {
                            position: Vec3::new(key as Real, *y, 0.0),
                            normal: Vec3::x(),
                            face: 0,
                        })
                        .collect(),
                    strategy: Strategy::Uniform,
                    refined: false,
                    plan: None,
                    robustness: None,
                }
            })
            .collect();
        out.sort_by(Ranked::rank_cmp);
        out
    }

    fn keys(list: TopList) -> Vec<u64> {
        list.into_vec().iter().map(|r| r.key).collect()
    }

    #[test]
    fn cut_chunks_give_the_answer_of_a_walk_over_everything() {
        // Most poses fail, so the walk goes past the cut of several chunks.
        let pose = |r: &Ranked| {
            if r.key % 7 == 0 {
                Ok(r.clone())
            } else {
                Err(crate::search::Rejection::Collision.into())
            }
        };
        let rerun = |job: usize| chunk(job as u64, 40);
        let everything: Vec<ChunkPool> = (0..6)
            .map(|c| ChunkPool {
                best: chunk(c, 40),
                cut: None,
            })
            .collect();
        let cut: Vec<ChunkPool> = (0..6)
            .map(|c| {
                let mut best = chunk(c, 40);
                best.truncate(3);
                ChunkPool {
                    best,
                    cut: Some(c as usize),
                }
            })
            .collect();
        let (mut s1, mut s2) = (Stats::default(), Stats::default());
        let full = keys(pose_in_rank_order(
            everything,
            12,
            0.1,
            &pose,
            &rerun,
            &mut s1,
            &Cancel::never(),
        ));
        let walked = keys(pose_in_rank_order(
            cut,
            12,
            0.1,
            &pose,
            &rerun,
            &mut s2,
            &Cancel::never(),
        ));
        assert_eq!(full.len(), 12);
        assert_eq!(walked, full);
        // The reference: every candidate that has a pose, best first.
        let mut all: Vec<Ranked> = (0..6).flat_map(|c| chunk(c, 40)).collect();
        all.sort_by(Ranked::rank_cmp);
        let greedy: Vec<u64> = all
            .iter()
            .map(|r| r.key)
            .filter(|k| k % 7 == 0)
            .take(12)
            .collect();
        assert_eq!(full, greedy);
        // Posed in batches: never more than one batch past what was needed.
        let needed = all.iter().position(|r| r.key == greedy[11]).unwrap() as u64 + 1;
        assert!(
            s1.posed >= 12 && s1.posed < needed + BATCH as u64,
            "{}",
            s1.posed
        );
    }

    #[test]
    fn a_near_duplicate_of_a_better_grasp_is_dropped() {
        let mut a = chunk(0, 4);
        // Candidate 1 sits on candidate 0 (within the diversity distance).
        let first = a[0].contacts.clone();
        a[1].contacts = first;
        let pose = |r: &Ranked| Ok(r.clone());
        let pools = vec![ChunkPool {
            best: a.clone(),
            cut: None,
        }];
        let got = keys(pose_in_rank_order(
            pools,
            3,
            0.1,
            &pose,
            &|_| Vec::new(),
            &mut Stats::default(),
            &Cancel::never(),
        ));
        assert_eq!(got, vec![a[0].key, a[2].key, a[3].key]);
    }
}
