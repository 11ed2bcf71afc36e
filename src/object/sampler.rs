//! Walker's alias table: picks a triangle with probability proportional to
//! its area in O(1), so streaming samples cost a few random numbers each.

use rand::{Rng, RngExt};

/// Area-proportional index sampler.
#[derive(Clone, Debug)]
pub struct AliasTable {
    /// Per bucket: the probability of keeping it, else its alias (one cache line).
    buckets: Vec<(f64, u32)>,
}

impl AliasTable {
    /// Builds the table for non-negative `weights` with a positive sum.
    pub fn new(weights: &[f64]) -> Self {
        let n = weights.len();
        let total: f64 = weights.iter().sum();
        let mut prob: Vec<f64> = weights.iter().map(|w| w * n as f64 / total).collect();
        let mut alias: Vec<u32> = (0..n as u32).collect();
        let (mut small, mut large): (Vec<u32>, Vec<u32>) =
            (0..n as u32).partition(|&i| prob[i as usize] < 1.0);
        while let (Some(s), Some(&l)) = (small.pop(), large.last()) {
            alias[s as usize] = l;
            prob[l as usize] -= 1.0 - prob[s as usize];
            if prob[l as usize] < 1.0 {
                large.pop();
                small.push(l);
            }
        }
        // Round-off leftovers are full buckets.
        for i in small.into_iter().chain(large) {
            prob[i as usize] = 1.0;
        }
        AliasTable {
            buckets: prob.into_iter().zip(alias).collect(),
        }
    }

    /// Draws an index.
    #[inline]
    pub fn sample(&self, rng: &mut impl Rng) -> usize {
        let (bucket, coin) = self.draw(rng);
        self.resolve(bucket, coin)
    }

    /// The random part of [`sample`](Self::sample): a bucket and a coin.
    #[inline]
    pub fn draw(&self, rng: &mut impl Rng) -> (usize, f64) {
        let n = self.buckets.len() as u64;
        let bucket = ((rng.next_u64() as u128 * n as u128) >> 64) as usize;
        (bucket, rng.random::<f64>())
    }

    /// The table lookup of [`sample`](Self::sample).
    #[inline]
    pub fn resolve(&self, bucket: usize, coin: f64) -> usize {
        let (keep, alias) = self.buckets[bucket];
        if coin < keep { bucket } else { alias as usize }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.buckets.capacity() * 16
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn frequencies_follow_weights() {
        let w = [1.0, 0.0, 3.0, 6.0];
        let t = AliasTable::new(&w);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut c = [0usize; 4];
        let n = 200_000;
        for _ in 0..n {
            c[t.sample(&mut rng)] += 1;
        }
        assert_eq!(c[1], 0);
        for k in [0, 2, 3] {
            let p = c[k] as f64 / n as f64;
            assert!((p - w[k] / 10.0).abs() < 0.005, "{k}: {p}");
        }
    }
}
