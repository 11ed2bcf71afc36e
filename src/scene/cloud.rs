//! A sensed point cloud, voxelised: one point (the cell's centre) per occupied cell of a
//! `voxel`-sized grid, grouped into bricks of `BRICK`³ cells so that a query visits
//! only the bricks near the box it asks about.
//!
//! Distances are conservative: an occupied cell counts as the ball around its centre
//! that holds the whole cell (radius `voxel·√3/2`), so every sensed point is at least
//! as far from the hand as the answer says, wherever in its cell it lay.
//!
//! Why not parry3d's `Voxels`: it answers intersection tests but not distances, and the
//! checks need "within the clearance" and the nearest distance (see `Cargo.toml`).

use super::distance::Piece;
use crate::force::Vec3;
use std::collections::HashMap;
use std::ops::Range;

/// Cells along a brick's edge.
const BRICK: i64 = 8;

/// A voxelised cloud, in its own frame.
#[derive(Clone, Debug)]
pub struct Cloud {
    voxel: f64,
    /// Cell centres, sorted by brick and then by cell: deterministic whatever the order
    /// the points came in.
    points: Vec<Vec3>,
    /// Each brick's points.
    bricks: HashMap<[i64; 3], Range<usize>>,
    /// The bricks in order, for whole-cloud scans.
    order: Vec<[i64; 3]>,
    aabb: (Vec3, Vec3),
}

impl Cloud {
    /// Voxelises `points` (finite, checked by the caller) at `voxel` metres (> 0).
    pub fn voxelise(points: impl IntoIterator<Item = Vec3>, voxel: f64) -> Cloud {
        let mut keys: Vec<([i64; 3], [i64; 3])> = points
            .into_iter()
            .map(|p| {
                let cell = [0, 1, 2].map(|k| (p[k] / voxel).floor() as i64);
                (cell.map(|c| c.div_euclid(BRICK)), cell)
            })
            .collect();
        keys.sort_unstable();
        keys.dedup();
        Cloud::from_cells(&keys, voxel)
    }

    fn from_cells(keys: &[([i64; 3], [i64; 3])], voxel: f64) -> Cloud {
        let mut bricks = HashMap::new();
        let mut order = Vec::new();
        let mut start = 0;
        for i in 1..=keys.len() {
            if i == keys.len() || keys[i].0 != keys[start].0 {
                bricks.insert(keys[start].0, start..i);
                order.push(keys[start].0);
                start = i;
            }
        }
        let points: Vec<Vec3> = keys
            .iter()
            .map(|(_, c)| {
                Vec3::new(c[0] as f64 + 0.5, c[1] as f64 + 0.5, c[2] as f64 + 0.5) * voxel
            })
            .collect();
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for p in &points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Cloud {
            voxel,
            points,
            bricks,
            order,
            aabb: (lo, hi),
        }
    }

    /// The voxel edge (m).
    pub fn voxel(&self) -> f64 {
        self.voxel
    }

    /// Occupied cells.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether no cell is occupied.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The cell centres, in their deterministic order.
    pub fn points(&self) -> &[Vec3] {
        &self.points
    }

    /// The radius of the ball around a cell's centre that holds the cell.
    pub fn cell_radius(&self) -> f64 {
        self.voxel * 3f64.sqrt() / 2.0
    }

    /// The bounding box of the occupied cells' balls; `None` when empty.
    pub fn aabb(&self) -> Option<(Vec3, Vec3)> {
        let r = Vec3::repeat(self.cell_radius());
        (!self.is_empty()).then(|| (self.aabb.0 - r, self.aabb.1 + r))
    }

    /// The same cloud without the points `drop` says to drop; `None` when it drops none
    /// (the caller keeps sharing this one). Only points inside `region` (cloud frame) are
    /// offered to `drop`.
    pub fn without(&self, region: (Vec3, Vec3), drop: impl Fn(&Vec3) -> bool) -> Option<Cloud> {
        let mut removed = vec![false; self.points.len()];
        let mut any = false;
        for range in self.bricks_in(region) {
            for i in range {
                let p = &self.points[i];
                if (0..3).all(|k| p[k] >= region.0[k] && p[k] <= region.1[k]) && drop(p) {
                    removed[i] = true;
                    any = true;
                }
            }
        }
        if !any {
            return None;
        }
        let keys: Vec<([i64; 3], [i64; 3])> = self
            .points
            .iter()
            .zip(&removed)
            .filter(|(_, r)| !**r)
            .map(|(p, _)| {
                let cell = [0, 1, 2].map(|k| (p[k] / self.voxel).floor() as i64);
                (cell.map(|c| c.div_euclid(BRICK)), cell)
            })
            .collect();
        Some(Cloud::from_cells(&keys, self.voxel))
    }

    /// The point ranges of the bricks meeting the box `region` (cloud frame).
    fn bricks_in(&self, region: (Vec3, Vec3)) -> Vec<Range<usize>> {
        let edge = self.voxel * BRICK as f64;
        let lo = [0, 1, 2].map(|k| (region.0[k] / edge).floor() as i64);
        let hi = [0, 1, 2].map(|k| (region.1[k] / edge).floor() as i64);
        let span: i64 = (0..3).map(|k| (hi[k] - lo[k] + 1).max(0)).product();
        if span > self.order.len() as i64 {
            // A region wider than the cloud: go through the bricks there are.
            return self
                .order
                .iter()
                .filter(|b| (0..3).all(|k| b[k] >= lo[k] && b[k] <= hi[k]))
                .map(|b| self.bricks[b].clone())
                .collect();
        }
        let mut out = Vec::new();
        for x in lo[0]..=hi[0] {
            for y in lo[1]..=hi[1] {
                for z in lo[2]..=hi[2] {
                    if let Some(r) = self.bricks.get(&[x, y, z]) {
                        out.push(r.clone());
                    }
                }
            }
        }
        out
    }

    /// The bricks meeting the box `region` (cloud frame): each brick's centre, the
    /// radius of the ball that holds it, and its cell centres.
    pub fn bricks_near(&self, region: (Vec3, Vec3)) -> impl Iterator<Item = (Vec3, f64, &[Vec3])> {
        let edge = self.voxel * BRICK as f64;
        let radius = edge * 3f64.sqrt() / 2.0;
        self.bricks_in(region).into_iter().map(move |r| {
            // Every point of a range lies in one brick: its cell gives the brick.
            let p = self.points[r.start];
            let b = [0, 1, 2].map(|k| ((p[k] / self.voxel).floor() as i64).div_euclid(BRICK));
            let centre = Vec3::new(b[0] as f64 + 0.5, b[1] as f64 + 0.5, b[2] as f64 + 0.5) * edge;
            (centre, radius, &self.points[r])
        })
    }

    /// Whether some occupied cell comes within `reach` of the box `piece` (cloud frame).
    pub fn within(&self, piece: &Piece, reach: f64) -> bool {
        let reach = reach + self.cell_radius();
        let (lo, hi) = piece.aabb(reach);
        self.bricks_in((lo, hi))
            .into_iter()
            .any(|r| self.points[r].iter().any(|p| piece.distance_to(p) < reach))
    }

    /// The least distance from the box `piece` (cloud frame) to an occupied cell (0
    /// when it reaches into one); `None` when the cloud is empty.
    pub fn nearest(&self, piece: &Piece) -> Option<f64> {
        let edge = self.voxel * BRICK as f64;
        let radius = piece.half.norm();
        let centre = piece.pose.translation.vector;
        let mut best: Option<f64> = None;
        for b in &self.order {
            // A lower bound for the brick: its box's distance from the piece's centre,
            // less the piece's half-diagonal.
            let blo = Vec3::new(b[0] as f64, b[1] as f64, b[2] as f64) * edge;
            let gap = (0..3)
                .map(|k| {
                    (blo[k] - centre[k])
                        .max(centre[k] - blo[k] - edge)
                        .max(0.0)
                        .powi(2)
                })
                .sum::<f64>()
                .sqrt();
            if best.is_some_and(|d| gap - radius >= d) {
                continue;
            }
            for p in &self.points[self.bricks[b].clone()] {
                let d = piece.distance_to(p);
                if best.is_none_or(|b| d < b) {
                    best = Some(d);
                }
            }
        }
        best.map(|d| (d - self.cell_radius()).max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Isometry3;

    #[test]
    fn points_in_one_cell_become_its_centre_once() {
        let c = Cloud::voxelise(
            [
                Vec3::new(0.001, 0.001, 0.001),
                Vec3::new(0.004, 0.002, 0.0049),
                Vec3::new(0.006, 0.0, 0.0),
            ],
            0.005,
        );
        assert_eq!(c.len(), 2);
        assert!((c.points()[0] - Vec3::new(0.0025, 0.0025, 0.0025)).norm() < 1e-12);
    }

    #[test]
    fn the_order_of_the_points_does_not_matter() {
        let pts: Vec<Vec3> = (0..500)
            .map(|i| {
                let t = i as f64 * 0.37;
                Vec3::new(t.sin() * 0.2, t.cos() * 0.3, (t * 0.1).sin() * -0.1)
            })
            .collect();
        let a = Cloud::voxelise(pts.iter().copied(), 0.004);
        let b = Cloud::voxelise(pts.iter().rev().copied(), 0.004);
        assert_eq!(a.points(), b.points());
    }

    #[test]
    fn within_and_nearest_agree_with_a_brute_force_scan() {
        let pts: Vec<Vec3> = (0..3000)
            .map(|i| {
                let t = i as f64 * 0.7131;
                Vec3::new(
                    (t * 1.3).sin() * 0.3,
                    (t * 0.7).cos() * 0.3,
                    (t * 0.3).sin() * 0.3,
                )
            })
            .collect();
        let cloud = Cloud::voxelise(pts.iter().copied(), 0.005);
        let r = cloud.cell_radius();
        for k in 0..20 {
            let a = k as f64 * 0.31;
            let piece = Piece {
                pose: Isometry3::new(
                    Vec3::new(
                        a.sin() * 0.2,
                        a.cos() * 0.1,
                        0.05 * (k as f64 - 10.0) / 10.0,
                    ),
                    Vec3::new(0.3 * a, 0.2, -0.1 * a),
                ),
                half: Vec3::new(0.01, 0.02, 0.04),
            };
            let brute = cloud
                .points()
                .iter()
                .map(|p| piece.distance_to(p))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(cloud.nearest(&piece), Some((brute - r).max(0.0)));
            for reach in [0.001, 0.01, 0.05] {
                assert_eq!(
                    cloud.within(&piece, reach),
                    brute < reach + r,
                    "{k} {reach}"
                );
            }
            // Conservative: no sensed point is nearer than the answer, wherever in its
            // cell it lay.
            let raw = pts
                .iter()
                .map(|p| piece.distance_to(p))
                .fold(f64::INFINITY, f64::min);
            assert!(raw >= cloud.nearest(&piece).unwrap() - 1e-12, "{k}: {raw}");
        }
    }
}
