//! The unseen back of a one-camera cloud, completed by symmetry (Bohg et al., "Mind the
//! gap: robotic grasping under incomplete observation", ICRA 2011): most things a robot
//! picks up (cans, bottles, boxes, cartons) have a plane of symmetry, and one camera
//! sees one side of it.
//!
//! The plane faces the camera as squarely as it can while holding one of the points'
//! principal axes or one of the frame's axes (an upright part's axis is the planning
//! frame's z), or is square to the view. Its depth is the nearest one at which the mirrored points stay
//! consistent with what the camera saw: almost none of them may lie where the camera
//! saw empty space. A plane nearer than the true one folds the back in front of the
//! seen surface, where the camera saw through; a farther one is consistent too but
//! longer than the evidence needs. Of the orientations, the one whose mirror image
//! falls most on points that were seen wins: a can's top, seen whole, mirrors onto
//! itself in the plane through the can's axis, and onto nothing in a tilted one.
//! Mirrored points only shape the inferred surface: they never make a face observed
//! (docs/cloud.md, "The unseen back, by symmetry").

use super::neighbours::Neighbours;
use super::views::Eye;
use crate::force::Vec3;
use nalgebra::{Matrix3, SymmetricEigen};
use rayon::prelude::*;

/// At most this share of the mirrored points may lie where the camera saw empty space.
const CARVED_AT_MOST: f64 = 0.01;
/// At least this share of the mirrored points must land on seen points (within two
/// spacings) for the part to count as symmetric.
const FOLDED_AT_LEAST: f64 = 0.05;
/// Depths tried for the plane, from the points' median depth to past their farthest.
const STEPS: usize = 48;

/// The plane the points were mirrored in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// A point of it (m).
    pub point: Vec3,
    /// Its unit normal, away from the camera.
    pub normal: Vec3,
}

impl Plane {
    fn reflect_point(&self, p: &Vec3) -> Vec3 {
        p - self.normal * (2.0 * (p - self.point).dot(&self.normal))
    }

    fn reflect_direction(&self, n: &Vec3) -> Vec3 {
        n - self.normal * (2.0 * n.dot(&self.normal))
    }
}

/// The mirror images of `points` and `normals` (outward) in the plane, facing `eye`,
/// that `eye` agrees with and that folds the most points onto other seen points;
/// `None` when no plane is consistent or the points have no depth. `margin` is how far
/// in front of a seen surface a mirrored point must be to count as lying in seen-empty
/// space (the reconstruction's carving margin); `near` searches the points, `spacing`
/// is theirs.
pub fn complete(
    points: &[Vec3],
    normals: &[Vec3],
    near: &Neighbours,
    spacing: f64,
    eye: &Eye,
    margin: f64,
) -> Option<(Plane, Vec<Vec3>, Vec<Vec3>)> {
    let origin = eye.origin();
    let n = points.len().max(1) as f64;
    let centre = points.iter().fold(Vec3::zeros(), |s, p| s + p) / n;
    let view = (centre - origin).try_normalize(1e-12)?;
    // A symmetric part's plane holds its long axis (a can's, a bottle's): planes facing
    // the camera as squarely as they can while holding each principal axis of the
    // points or each axis of the frame, and the one square to the view.
    let cov = points.iter().fold(Matrix3::zeros(), |m, p| {
        let d = p - centre;
        m + d * d.transpose()
    }) / n;
    let axes = SymmetricEigen::new(cov).eigenvectors;
    let frame = [Vec3::x(), Vec3::y(), Vec3::z()];
    let mut facing: Vec<Vec3> = (0..3)
        .map(|k| axes.column(k).into_owned())
        .chain(frame)
        .filter_map(|a| (view - a * view.dot(&a)).try_normalize(0.2))
        .collect();
    facing.push(view);
    // Judged on a subsample: a couple of thousand points decide a share.
    let stride = (points.len() / 2000).max(1);
    let sample: Vec<Vec3> = points.iter().step_by(stride).copied().collect();
    let m = sample.len().max(1) as f64;
    let carved = |plane: &Plane| {
        sample
            .iter()
            .filter(|p| eye.carves(&plane.reflect_point(p), margin))
            .count() as f64
            / m
    };
    let close = 2.0 * spacing.max(1e-4);
    let folded = |plane: &Plane| {
        sample
            .par_iter()
            .filter(|p| near.nearest_one(&plane.reflect_point(p)).1 <= close)
            .count() as f64
            / m
    };
    let consistent = |normal: &Vec3| {
        let mut d: Vec<f64> = points.iter().map(|p| (p - origin).dot(normal)).collect();
        d.sort_by(f64::total_cmp);
        let (median, far) = (d[d.len() / 2], d[d.len() - 1]);
        let reach = far - d[0];
        if reach <= 0.0 {
            return None;
        }
        // From the median depth (a plane there folds half the points onto the seen
        // side) to a reach past the farthest point: the nearest consistent depth.
        (0..=STEPS)
            .map(|k| Plane {
                point: origin
                    + normal * (median + (far + reach - median) * k as f64 / STEPS as f64),
                normal: *normal,
            })
            .find(|plane| carved(plane) <= CARVED_AT_MOST)
    };
    let best = facing
        .par_iter()
        .filter_map(|normal| consistent(normal).map(|plane| (plane, folded(&plane))))
        .collect::<Vec<_>>()
        .into_iter()
        // The most points folded onto seen ones; the first such on a tie.
        .fold(None::<(Plane, f64)>, |best, (plane, f)| match best {
            Some((_, b)) if b >= f => best,
            _ => Some((plane, f)),
        });
    // Too little folds onto what was seen to call the part symmetric (a banana, a
    // drill): no completion, and the back stays the carved guess.
    let (plane, _) = best.filter(|(_, folded)| *folded >= FOLDED_AT_LEAST)?;
    let (mirrored, mirrored_normals): (Vec<Vec3>, Vec<Vec3>) = points
        .iter()
        .zip(normals)
        .map(|(p, n)| (plane.reflect_point(p), plane.reflect_direction(n)))
        .filter(|(p, _)| !eye.carves(p, margin))
        .unzip();
    Some((plane, mirrored, mirrored_normals))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What a camera up and to the side of a standing can sees: the near half of its
    /// wall and its whole top, with outward normals.
    fn seen_can(eye: &Vec3, radius: f64, height: f64) -> (Vec<Vec3>, Vec<Vec3>) {
        let (mut points, mut normals) = (Vec::new(), Vec::new());
        let step = 1.5e-3;
        let mut z = 0.0;
        while z <= height {
            for k in 0..360 {
                let a = (k as f64).to_radians();
                let n = Vec3::new(a.cos(), a.sin(), 0.0);
                let p = n * radius + Vec3::z() * z;
                if n.dot(&(eye - p)) > 0.0 {
                    points.push(p);
                    normals.push(n);
                }
            }
            z += step;
        }
        let mut r = step;
        while r < radius {
            for k in 0..((std::f64::consts::TAU * r / step) as usize).max(1) {
                let a = k as f64 * step / r;
                points.push(Vec3::new(r * a.cos(), r * a.sin(), height));
                normals.push(Vec3::z());
            }
            r += step;
        }
        (points, normals)
    }

    #[test]
    fn a_can_seen_from_one_side_is_mirrored_in_the_plane_through_its_axis() {
        let (radius, height) = (0.033, 0.1);
        let eye = Vec3::new(0.4, 0.15, 0.35);
        let (points, normals) = seen_can(&eye, radius, height);
        let near = Neighbours::new(&points);
        let spacing = super::super::neighbours::spacing(&points, &near);
        let camera = Eye::virtual_at(&eye, &points, spacing, 2.0);
        let (plane, mirrored, mirrored_normals) =
            complete(&points, &normals, &near, spacing, &camera, 4e-3).expect("a plane");
        // Upright, facing away from the camera, through the axis (within a few mm).
        assert!(plane.normal.z.abs() < 1e-9, "{plane:?}");
        let away = Vec3::new(-eye.x, -eye.y, 0.0).normalize();
        assert!(plane.normal.dot(&away) > 0.99, "{plane:?}");
        let offset = plane.point.x * plane.normal.x + plane.point.y * plane.normal.y;
        assert!(offset.abs() < 5e-3, "the plane is {offset} m off the axis");
        // The mirrored wall lies on the can, on its unseen side, with outward normals.
        let wall: Vec<_> = mirrored
            .iter()
            .zip(&mirrored_normals)
            .filter(|(p, _)| p.z < height - 1e-3)
            .collect();
        assert!(wall.len() > 1000);
        let mut unseen = 0;
        for (p, n) in &wall {
            let r = (p.x * p.x + p.y * p.y).sqrt();
            assert!((r - radius).abs() < 6e-3, "a mirrored point at radius {r}");
            assert!(n.dot(&Vec3::new(p.x, p.y, 0.0).normalize()) > 0.9);
            unseen += usize::from(Vec3::new(p.x, p.y, 0.0).dot(&(eye - *p)) < 0.0);
        }
        assert!(
            unseen * 10 > wall.len() * 8,
            "{unseen} of {} behind",
            wall.len()
        );
    }
}
