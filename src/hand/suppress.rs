//! Pose-level non-maximum suppression: of grasps whose poses are within a translation
//! and a rotation threshold of a better one, keep only the better.

use super::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};

/// Distance between two poses: `(translation in m, rotation angle in degrees)`. With
/// `jaw_symmetric`, a parallel jaw turned half a turn about its approach axis (the two
/// fingers swapped) counts as the same pose, as it is the same grasp.
pub fn pose_distance(a: &Pose, b: &Pose, jaw_symmetric: bool) -> (f64, f64) {
    let dt = (a.position() - b.position()).norm();
    let rel = a.iso.rotation.inverse() * b.iso.rotation;
    let mut angle = rel.angle();
    if jaw_symmetric {
        let flip = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
        angle = angle.min((rel * flip).angle());
    }
    (dt, angle.to_degrees())
}

/// Indices of the poses kept, in input order: `poses` must be sorted best first; a pose
/// is dropped when a kept one lies within `max_translation` (m) and `max_rotation_deg`.
pub fn suppress(
    poses: &[Pose],
    max_translation: f64,
    max_rotation_deg: f64,
    jaw_symmetric: bool,
) -> Vec<usize> {
    let mut kept: Vec<usize> = Vec::new();
    for (i, p) in poses.iter().enumerate() {
        let near = kept.iter().any(|&k| {
            let (dt, dr) = pose_distance(&poses[k], p, jaw_symmetric);
            dt <= max_translation && dr <= max_rotation_deg
        });
        if !near {
            kept.push(i);
        }
    }
    kept
}
