//! Nearest-neighbour queries over a cloud (a k-d tree from `kiddo`), and what is built
//! from them: the point spacing, statistical outlier removal and the distance from any
//! place to the nearest point.

use crate::force::Vec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use std::num::NonZero;

/// Points and their k-d tree.
pub struct Neighbours {
    tree: ImmutableKdTree<f64, 3>,
}

impl Neighbours {
    /// Builds the tree over `points` (finite; at most `u32::MAX` of them).
    pub fn new(points: &[Vec3]) -> Neighbours {
        let rows: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        // The only construction error is more items than a u32 counts, which the
        // upload's size limit rules out long before.
        let tree = ImmutableKdTree::new_from_slice(&rows)
            .unwrap_or_else(|_| ImmutableKdTree::new_from_slice(&[]).expect("empty tree"));
        Neighbours { tree }
    }

    /// The `k` nearest points to `q` (itself included when `q` is a point), nearest
    /// first, as `(index, squared distance)`.
    pub fn nearest(&self, q: &Vec3, k: usize) -> Vec<(usize, f64)> {
        let Some(k) = NonZero::new(k) else {
            return Vec::new();
        };
        self.tree
            .query(&[q.x, q.y, q.z])
            .nearest_n::<SquaredEuclidean<f64>>(k)
            .execute()
            .into_iter()
            .map(|r| (r.item as usize, r.distance))
            .collect()
    }

    /// The nearest point to `q` and its distance.
    pub fn nearest_one(&self, q: &Vec3) -> (usize, f64) {
        let r = self
            .tree
            .query(&[q.x, q.y, q.z])
            .nearest_one::<SquaredEuclidean<f64>>()
            .execute();
        (r.item as usize, r.distance.sqrt())
    }
}

/// The median distance from a point to its nearest other point, over at most 4,096
/// points taken at an even stride (deterministic).
pub fn spacing(points: &[Vec3], near: &Neighbours) -> f64 {
    let stride = points.len().div_ceil(4096).max(1);
    let mut d: Vec<f64> = points
        .par_iter()
        .step_by(stride)
        .map(|p| near.nearest(p, 2).get(1).map_or(0.0, |n| n.1.sqrt()))
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(0.0)
}

/// Neighbours in the outlier test.
const OUTLIER_K: usize = 16;
/// A point is an outlier when its mean distance to its neighbours is more than this
/// many standard deviations above the cloud's mean (PCL's `StatisticalOutlierRemoval`
/// with `meanK` 16 and `stddevMulThresh` 2).
const OUTLIER_SIGMAS: f64 = 2.0;

/// Which points the statistical outlier test keeps: a point whose mean distance to its
/// 16 nearest neighbours lies more than 2 σ above the mean over the cloud goes.
pub fn inliers(points: &[Vec3], near: &Neighbours) -> Vec<bool> {
    let mean_dist: Vec<f64> = points
        .par_iter()
        .map(|p| {
            let n = near.nearest(p, OUTLIER_K + 1);
            let others = n.iter().skip(1);
            let count = others.len().max(1) as f64;
            others.map(|(_, d2)| d2.sqrt()).sum::<f64>() / count
        })
        .collect();
    let n = mean_dist.len().max(1) as f64;
    let mean = mean_dist.iter().sum::<f64>() / n;
    let var = mean_dist.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / n;
    let limit = mean + OUTLIER_SIGMAS * var.sqrt();
    mean_dist.iter().map(|&d| d <= limit).collect()
}
