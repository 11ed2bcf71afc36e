//! A bounded, diverse list of the best candidates.
//!
//! Order: higher combined score first; equal scores by lower candidate key (generation
//! order), so the order is total and does not depend on which thread found what.
//! Diversity: a candidate is a near-duplicate of another when both have the same number
//! of contacts and every contact of each lies within the diversity distance of a contact
//! of the other; of two near-duplicates only the better is kept.

use super::candidates::ContactSet;
use super::gripper::HandPlan;
use super::params::Strategy;
use crate::force::Real;
use std::cmp::Ordering;

/// A feasible candidate waiting to be ranked.
#[derive(Clone, Debug)]
pub struct Ranked {
    pub score: Real,
    /// Generation-order key: unique per candidate, the tie-breaker.
    pub key: u64,
    pub contacts: ContactSet,
    pub strategy: Strategy,
    /// Whether local refinement moved its contacts.
    pub refined: bool,
    /// Its hand pose, when the search has a hand model.
    pub plan: Option<HandPlan>,
    /// The share of perturbed hand poses that hold, once computed (finalists).
    pub robustness: Option<Real>,
}

impl Ranked {
    /// The ranking order: `Less` means `self` ranks before `other`.
    pub fn rank_cmp(&self, other: &Ranked) -> Ordering {
        other
            .score
            .total_cmp(&self.score)
            .then(self.key.cmp(&other.key))
    }
}

/// Whether `a` and `b` are near-duplicates at distance `d`.
pub fn near_duplicate(a: &ContactSet, b: &ContactSet, d: Real) -> bool {
    let d2 = d * d;
    let covered = |x: &ContactSet, y: &ContactSet| {
        x.iter().all(|p| {
            y.iter()
                .any(|q| (p.position - q.position).norm_squared() <= d2)
        })
    };
    a.len() == b.len() && covered(a, b) && covered(b, a)
}

/// The best `capacity` mutually distinct candidates seen so far.
#[derive(Clone, Debug)]
pub struct TopList {
    capacity: usize,
    diversity: Real,
    items: Vec<Ranked>,
}

impl TopList {
    /// An empty list keeping at most `capacity` candidates, none near-duplicates at
    /// distance `diversity`.
    pub fn new(capacity: usize, diversity: Real) -> TopList {
        TopList {
            capacity,
            diversity,
            items: Vec::with_capacity(capacity + 1),
        }
    }

    /// Offers `candidate`: it is dropped when a better near-duplicate is kept or when
    /// it ranks below a full list; otherwise it displaces its worse near-duplicates.
    pub fn offer(&mut self, candidate: Ranked) {
        if self.items.len() == self.capacity
            && self
                .items
                .last()
                .is_some_and(|w| w.rank_cmp(&candidate) == Ordering::Less)
        {
            return;
        }
        let d = self.diversity;
        let mut dominated = false;
        self.items.retain(|kept| {
            if !near_duplicate(&kept.contacts, &candidate.contacts, d) {
                return true;
            }
            if kept.rank_cmp(&candidate) == Ordering::Less {
                dominated = true;
                true
            } else {
                false
            }
        });
        if dominated {
            return;
        }
        let at = self
            .items
            .partition_point(|k| k.rank_cmp(&candidate) == Ordering::Less);
        self.items.insert(at, candidate);
        self.items.truncate(self.capacity);
    }

    /// Whether the list holds `capacity` candidates.
    pub fn is_full(&self) -> bool {
        self.items.len() >= self.capacity
    }

    /// Whether a kept candidate is a near-duplicate of `contacts`: offered after every
    /// kept one (ranking below them), such a candidate would be dropped.
    pub fn covers(&self, contacts: &ContactSet) -> bool {
        self.items
            .iter()
            .any(|k| near_duplicate(&k.contacts, contacts, self.diversity))
    }

    /// Offers every candidate of `other`, best first.
    pub fn merge(&mut self, other: TopList) {
        for c in other.items {
            self.offer(c);
        }
    }

    /// The kept candidates, best first.
    pub fn into_vec(self) -> Vec<Ranked> {
        self.items
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::force::Vec3;
    use crate::object::SurfacePoint;

    fn set(xs: &[Real]) -> ContactSet {
        xs.iter()
            .enumerate()
            .map(|(i, &x)| SurfacePoint {
                position: Vec3::new(x, i as Real, 0.0),
                normal: Vec3::x(),
                face: 0,
            })
            .collect()
    }

    fn ranked(score: Real, key: u64, xs: &[Real]) -> Ranked {
        Ranked {
            score,
            key,
            contacts: set(xs),
            strategy: Strategy::Uniform,
            refined: false,
            plan: None,
            robustness: None,
        }
    }

    #[test]
    fn keeps_best_and_breaks_ties_by_key() {
        let mut t = TopList::new(2, 0.01);
        t.offer(ranked(0.5, 3, &[0.0, 0.0]));
        t.offer(ranked(0.9, 2, &[1.0, 1.0]));
        t.offer(ranked(0.5, 1, &[2.0, 2.0]));
        t.offer(ranked(0.1, 0, &[3.0, 3.0]));
        let keys: Vec<u64> = t.into_vec().iter().map(|r| r.key).collect();
        assert_eq!(keys, vec![2, 1]);
    }

    #[test]
    fn near_duplicates_keep_only_the_better() {
        let mut t = TopList::new(5, 0.1);
        t.offer(ranked(0.5, 0, &[0.0, 0.0]));
        t.offer(ranked(0.7, 1, &[0.05, 0.0])); // within 0.1 of the first: displaces it
        t.offer(ranked(0.6, 2, &[0.0, 0.05])); // duplicate of the kept better one: dropped
        t.offer(ranked(0.4, 3, &[5.0, 0.0])); // distinct
        let keys: Vec<u64> = t.into_vec().iter().map(|r| r.key).collect();
        assert_eq!(keys, vec![1, 3]);
    }

    #[test]
    fn merge_order_does_not_matter_for_distinct_items() {
        let items = [(0.3, 0, 0.0), (0.8, 1, 1.0), (0.5, 2, 2.0), (0.8, 3, 3.0)];
        let mut a = TopList::new(3, 0.01);
        let mut b = TopList::new(3, 0.01);
        for &(s, k, x) in &items {
            a.offer(ranked(s, k, &[x, x]));
        }
        for &(s, k, x) in items.iter().rev() {
            b.offer(ranked(s, k, &[x, x]));
        }
        let ka: Vec<u64> = a.into_vec().iter().map(|r| r.key).collect();
        let kb: Vec<u64> = b.into_vec().iter().map(|r| r.key).collect();
        assert_eq!(ka, vec![1, 3, 2]);
        assert_eq!(ka, kb);
    }
}
