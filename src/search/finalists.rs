//! The finalists ranked with their robustness computed only as far as the ranking needs
//! it (docs/search.md, "Robustness").
//!
//! A finalist's robustness is the share of its perturbed poses that hold. Before all of
//! them are checked the share lies between `held / n` and `(held + unchecked) / n`, and
//! since the combined score rises with the share, so does its score. A finalist is
//! *decided* once the two bounds meet. The answer is exactly the one every perturbation
//! checked would give:
//!
//! - every finalist outside `P`, the decided ones scoring above every undecided one's
//!   upper bound, ranks below every finalist in `P`;
//! - of two near-duplicates only the better is kept, and `select` keeps a finalist by
//!   those kept before it. So whether a finalist of `P` is kept, and where, depends on
//!   `P` alone;
//! - once `P` yields the `top_k`, the rest cannot change them.
//!
//! The finalists with the highest upper bounds are checked further first, a few draws at a
//! time. Which are checked when depends on the thread count; the answer does not. The
//! chosen ones are then checked to the last draw, since each answer shows its share.

use super::rank::{Ranked, TopList};
use super::score::Scores;
use crate::cancel::Cancel;
use crate::force::Real;
use crate::hand::Pose;
use rayon::prelude::*;

/// Draws checked per finalist per round.
const DRAWS_PER_ROUND: usize = 4;

/// A finalist's perturbations and how many of those checked so far held.
#[derive(Clone, Debug)]
pub struct Tally {
    pose: Pose,
    draws: Vec<[Real; 6]>,
    done: usize,
    held: usize,
}

impl Tally {
    /// The perturbations `draws` (in units of the noise) of the hand pose `pose`, none
    /// checked yet.
    pub fn new(pose: Pose, draws: Vec<[Real; 6]>) -> Tally {
        Tally {
            pose,
            draws,
            done: 0,
            held: 0,
        }
    }

    /// The lowest and the highest share the unchecked draws leave possible.
    fn bounds(&self) -> (Real, Real) {
        let n = self.draws.len() as Real;
        let open = self.draws.len() - self.done;
        (self.held as Real / n, (self.held + open) as Real / n)
    }

    /// Checks up to `count` more draws.
    fn advance(&mut self, count: usize, holds: &Holds<'_>) {
        let end = (self.done + count).min(self.draws.len());
        for draw in &self.draws[self.done..end] {
            self.held += usize::from(holds(&self.pose, draw));
        }
        self.done = end;
    }
}

/// Whether the hand pose, moved by a draw, holds.
pub type Holds<'a> = dyn Fn(&Pose, &[Real; 6]) -> bool + Sync + 'a;

/// A finalist waiting for its place.
#[derive(Clone, Debug)]
pub struct Finalist {
    /// The candidate; its `score` is final when `scores` is `None`.
    pub cand: Ranked,
    /// Its scores but the robustness (`None` when its contacts no longer assess).
    pub scores: Option<Scores>,
    /// Its perturbations, when it has a robustness.
    pub tally: Option<Tally>,
}

/// How the finalists are ranked and chosen.
pub struct Ranking<'a> {
    /// The combined score of a finalist's scores.
    pub combined: &'a (dyn Fn(&Scores) -> Real + Sync),
    /// The perturbation check.
    pub holds: &'a Holds<'a>,
    /// The greedy pick from a ranked list, best first: it must keep or drop each by
    /// those it kept before it (the pose suppression does).
    pub select: &'a (dyn Fn(Vec<Ranked>) -> Vec<Ranked> + Sync),
    /// The near-duplicate distance.
    pub spread: Real,
    /// How many the pick returns at most.
    pub top_k: usize,
    /// Finalists scoring below this are dropped.
    pub min_score: Option<Real>,
}

impl Finalist {
    /// The lowest and the highest combined score its unchecked draws leave possible.
    fn bounds(&self, combined: &(dyn Fn(&Scores) -> Real + Sync)) -> (Real, Real) {
        let Some(scores) = &self.scores else {
            return (self.cand.score, self.cand.score);
        };
        let Some(tally) = &self.tally else {
            let score = combined(scores);
            return (score, score);
        };
        let (low, high) = tally.bounds();
        let at = |share| {
            combined(&Scores {
                robustness: Some(share),
                ..*scores
            })
        };
        (at(low), at(high))
    }
}

/// The chosen finalists, best first, with their scores and robustness; empty once
/// `cancel` is set.
pub fn choose(mut list: Vec<Finalist>, ranking: &Ranking<'_>, cancel: &Cancel) -> Vec<Ranked> {
    let threads = rayon::current_num_threads().max(1);
    loop {
        if cancel.is_cancelled() {
            return Vec::new();
        }
        if let Some(min) = ranking.min_score {
            list.retain(|f| f.bounds(ranking.combined).1 >= min);
        }
        let bounds: Vec<(Real, Real)> = list.iter().map(|f| f.bounds(ranking.combined)).collect();
        let undecided = |(low, high): (Real, Real)| low < high;
        let ceiling = bounds
            .iter()
            .filter(|b| undecided(**b))
            .map(|&(_, high)| high)
            .reduce(Real::max);
        let mut ranked = TopList::new(list.len(), ranking.spread);
        for (f, &(low, high)) in list.iter().zip(&bounds) {
            if !undecided((low, high)) && ceiling.is_none_or(|c| low > c) {
                ranked.offer(Ranked {
                    score: low,
                    ..f.cand.clone()
                });
            }
        }
        let chosen = (ranking.select)(ranked.into_vec());
        if ceiling.is_none() || chosen.len() >= ranking.top_k {
            return finish(list, chosen, ranking.holds);
        }
        // The undecided finalists with the highest upper bounds, one per thread.
        let mut next: Vec<usize> = (0..list.len()).filter(|&i| undecided(bounds[i])).collect();
        next.sort_by(|&a, &b| bounds[b].1.total_cmp(&bounds[a].1).then(a.cmp(&b)));
        next.truncate(threads);
        list.par_iter_mut()
            .enumerate()
            .filter(|(i, _)| next.contains(i))
            .for_each(|(_, f)| {
                if let Some(t) = f.tally.as_mut() {
                    t.advance(DRAWS_PER_ROUND, ranking.holds);
                }
            });
    }
}

/// `chosen` with each one's share, its tally checked to the last draw.
fn finish(mut list: Vec<Finalist>, mut chosen: Vec<Ranked>, holds: &Holds<'_>) -> Vec<Ranked> {
    list.retain(|f| chosen.iter().any(|c| c.key == f.cand.key));
    list.par_iter_mut().for_each(|f| {
        if let Some(t) = f.tally.as_mut() {
            t.advance(t.draws.len(), holds);
        }
    });
    for c in &mut chosen {
        let tally = list.iter().find(|f| f.cand.key == c.key);
        c.robustness = tally.and_then(|f| f.tally.as_ref()).map(|t| t.bounds().0);
    }
    chosen
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::Vec3;
    use crate::object::SurfacePoint;
    use crate::search::params::Strategy;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn scores(rng: &mut ChaCha8Rng) -> Scores {
        Scores {
            friction_margin: rng.random_range(0.0..0.8),
            axis_offset: rng.random_range(0.0..1.0),
            force_ratio: rng.random_range(0.5..2.0),
            normal_misalignment_deg: rng.random_range(0.0..20.0),
            axis_distance: 0.0,
            com_above_contact_line: None,
            stability: None,
            epsilon: None,
            robustness: None,
        }
    }

    /// A finalist whose contacts sit at `x` (near-duplicates within the spread) and
    /// whose draws hold where their first value is below `cut`.
    fn finalist(key: u64, x: Real, rng: &mut ChaCha8Rng) -> Finalist {
        let cut: Real = rng.random_range(-1.5..1.5);
        let draws = (0..32)
            .map(|_| {
                let v: Real = rng.random_range(-2.0..2.0);
                [v, cut, 0.0, 0.0, 0.0, 0.0]
            })
            .collect();
        let point = |z: Real| SurfacePoint {
            position: Vec3::new(x, 0.0, z),
            normal: Vec3::z(),
            face: 0,
        };
        Finalist {
            cand: Ranked {
                score: 0.0,
                key,
                contacts: [point(0.0), point(1.0)].into_iter().collect(),
                strategy: Strategy::Antipodal,
                refined: false,
                plan: None,
                robustness: None,
            },
            scores: Some(scores(rng)),
            tally: Some(Tally::new(
                Pose {
                    iso: nalgebra::Isometry3::identity(),
                },
                draws,
            )),
        }
    }

    #[test]
    fn the_lazy_choice_is_the_choice_of_every_draw_checked() {
        let weights = crate::search::params::Weights::default();
        let combined = |s: &Scores| crate::search::score::combined(s, &weights, 0.8);
        let checks = AtomicUsize::new(0);
        let holds = |_: &Pose, d: &[Real; 6]| {
            checks.fetch_add(1, Ordering::Relaxed);
            d[0] < d[1]
        };
        // Suppression by position alone: a finalist within 0.5 of a kept one is dropped.
        let select = |ranked: Vec<Ranked>| {
            let mut kept: Vec<Ranked> = Vec::new();
            for r in ranked {
                let x = r.contacts[0].position.x;
                if kept.len() < 5
                    && kept
                        .iter()
                        .all(|k| (k.contacts[0].position.x - x).abs() > 0.5)
                {
                    kept.push(r);
                }
            }
            kept
        };
        let (mut lazy_checks, mut all_checks) = (0, 0);
        for seed in 0..40 {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let list: Vec<Finalist> = (0..12)
                .map(|k| {
                    let x = rng.random_range(0.0..4.0);
                    finalist(k, x, &mut rng)
                })
                .collect();
            let ranking = Ranking {
                combined: &combined,
                holds: &holds,
                select: &select,
                spread: 0.2,
                top_k: 5,
                min_score: (seed % 3 == 0).then_some(0.45),
            };
            checks.store(0, Ordering::Relaxed);
            let lazy = choose(list.clone(), &ranking, &Cancel::never());
            lazy_checks += checks.load(Ordering::Relaxed);
            // Every draw checked first: every finalist decided before the first pick.
            checks.store(0, Ordering::Relaxed);
            let mut checked = list;
            for f in &mut checked {
                if let Some(t) = f.tally.as_mut() {
                    t.advance(32, &holds);
                }
            }
            let eager = choose(checked, &ranking, &Cancel::never());
            all_checks += checks.load(Ordering::Relaxed);
            let view = |v: &[Ranked]| {
                v.iter()
                    .map(|r| (r.key, r.score.to_bits(), r.robustness.map(Real::to_bits)))
                    .collect::<Vec<_>>()
            };
            assert_eq!(view(&lazy), view(&eager), "seed {seed}");
            assert!(!eager.is_empty(), "seed {seed}: nothing chosen");
        }
        assert_eq!(all_checks, 40 * 12 * 32);
        assert!(
            lazy_checks < all_checks,
            "the lazy choice checked {lazy_checks} of {all_checks} draws"
        );
    }
}
