//! Normals of a cloud: the direction of least spread of each point's neighbourhood
//! (PCA over the k nearest), oriented toward the camera, or, for a cloud merged from
//! several cameras, consistently outward by propagation along a minimum spanning tree
//! of the neighbour graph (Hoppe et al., SIGGRAPH 1992), as PCL and Open3D do.

use super::neighbours::Neighbours;
use crate::force::Vec3;
use nalgebra::{Matrix3, SymmetricEigen};
use rayon::prelude::*;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Neighbours in each point's plane fit.
const NORMAL_K: usize = 16;
/// Neighbours joined in the orientation graph.
const GRAPH_K: usize = 8;

/// Each point's 16 nearest (itself first), found once for the normals and the
/// orientation graph.
pub fn neighbourhoods(points: &[Vec3], near: &Neighbours) -> Vec<Vec<(usize, f64)>> {
    points
        .par_iter()
        .map(|p| near.nearest(p, NORMAL_K))
        .collect()
}

/// The unoriented unit normal at each point: the eigenvector of the smallest
/// eigenvalue of its 16-neighbourhood's covariance.
pub fn estimate(points: &[Vec3], hoods: &[Vec<(usize, f64)>]) -> Vec<Vec3> {
    hoods
        .par_iter()
        .map(|n| {
            let c = n.iter().fold(Vec3::zeros(), |s, (i, _)| s + points[*i]) / n.len() as f64;
            let cov = n.iter().fold(Matrix3::zeros(), |m, (i, _)| {
                let d = points[*i] - c;
                m + d * d.transpose()
            });
            let eig = SymmetricEigen::new(cov);
            let k = eig.eigenvalues.imin();
            let v: Vec3 = eig.eigenvectors.column(k).into_owned();
            if v.norm() > 0.0 {
                v.normalize()
            } else {
                Vec3::z()
            }
        })
        .collect()
}

/// Turns each normal to face `eye` (the camera's origin).
pub fn toward(points: &[Vec3], normals: &mut [Vec3], eye: &Vec3) {
    for (n, p) in normals.iter_mut().zip(points) {
        if n.dot(&(eye - p)) < 0.0 {
            *n = -*n;
        }
    }
}

/// An edge of the orientation graph, cheapest first in a max-heap.
#[derive(PartialEq)]
struct Edge {
    cost: f64,
    to: usize,
    from: usize,
}
impl Eq for Edge {}
impl Ord for Edge {
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost
            .total_cmp(&self.cost)
            .then_with(|| o.to.cmp(&self.to))
            .then_with(|| o.from.cmp(&self.from))
    }
}
impl PartialOrd for Edge {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Orients `normals` consistently outward without a viewpoint: in each connected
/// piece of the 8-nearest-neighbour graph every normal takes the sign of its parent
/// along the tree of least turning (edge cost `1 − |nᵢ·nⱼ|`), from the point farthest
/// from the cloud's centre; then the piece is turned as a whole so that its normals
/// point away from the centre on balance (a single seed may be a stray point).
pub fn outward(points: &[Vec3], normals: &mut [Vec3], hoods: &[Vec<(usize, f64)>]) {
    let n = points.len();
    let graph: Vec<Vec<usize>> = hoods
        .iter()
        .map(|h| h.iter().take(GRAPH_K + 1).map(|(i, _)| *i).collect())
        .collect();
    let centre = points.iter().fold(Vec3::zeros(), |s, p| s + p) / n.max(1) as f64;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| {
        (points[b] - centre)
            .norm_squared()
            .total_cmp(&(points[a] - centre).norm_squared())
            .then(a.cmp(&b))
    });
    let mut done = vec![false; n];
    let mut heap = BinaryHeap::new();
    for &seed in &order {
        if done[seed] {
            continue;
        }
        done[seed] = true;
        let mut piece = vec![seed];
        push_edges(seed, &graph, normals, &done, &mut heap);
        while let Some(Edge { to, from, .. }) = heap.pop() {
            if done[to] {
                continue;
            }
            if normals[to].dot(&normals[from]) < 0.0 {
                normals[to] = -normals[to];
            }
            done[to] = true;
            piece.push(to);
            push_edges(to, &graph, normals, &done, &mut heap);
        }
        let balance: f64 = piece
            .iter()
            .map(|&i| normals[i].dot(&(points[i] - centre)))
            .sum();
        if balance < 0.0 {
            for &i in &piece {
                normals[i] = -normals[i];
            }
        }
    }
}

fn push_edges(
    from: usize,
    graph: &[Vec<usize>],
    normals: &[Vec3],
    done: &[bool],
    heap: &mut BinaryHeap<Edge>,
) {
    // The k-nearest graph is not symmetric; walking both ways would need the reverse
    // lists, and the forward ones already join every piece a camera's sampling makes.
    for &to in &graph[from] {
        if !done[to] {
            heap.push(Edge {
                cost: 1.0 - normals[from].dot(&normals[to]).abs(),
                to,
                from,
            });
        }
    }
}
