//! How much of a grasp survives the robot's error (docs/search.md, "Robustness"): a
//! jaw's hand pose moved by a sampled placement error, then checked as a planner's pose
//! is (`POST /v1/evaluate` with `poses`: close the jaw, find the contacts and their
//! patches, run the force core, apply the limits). The robustness is the share of
//! samples that still hold.
//!
//! The error is drawn along the TCP's axes: the TCP moves by a normal offset of
//! `position` per axis and turns about itself by a rotation vector normal with
//! `rotation_deg` per axis, as Dex-Net's robust metrics perturb a gripper pose. Each
//! grasp draws from its own seeded stream, so the share is the same whatever the
//! thread count and whatever the planning frame.

use super::gripper::{Gripper, JAW_CLEARANCE};
use super::params::PoseNoise;
use super::problem::Problem;
use super::verify::{PoseCheck, PoseStatus};
use crate::force::{Options, Real, Vec3};
use crate::hand::Pose;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// The pose check a search's jaw grasps are re-checked with: the search's object,
/// load, friction, pads, keep-outs and scene.
pub fn pose_check<'a>(
    problem: &Problem<'a>,
    gripper: &'a Gripper,
    options: Options,
) -> PoseCheck<'a> {
    PoseCheck {
        object: problem.object,
        hand: &gripper.description,
        load: problem.load,
        mu: problem.hand.mu,
        contact: problem.hand.contact,
        patch_torsion: problem.hand.patch_torsion,
        min_pad_overlap: gripper.jaw.min_pad_overlap,
        stability: problem.stability,
        options,
        keep_out: &problem.hand.keep_out,
        clearance: gripper.jaw.open_clearance.unwrap_or(JAW_CLEARANCE),
        scene: problem.scene,
        motions: gripper.jaw.motions,
        frame: gripper.object_pose,
    }
}

/// `tcp` (`T_obj_tcp`) moved by one draw of `noise`, drawn along the TCP's own axes
/// (the noise is isotropic, so this is the same distribution as along the planning
/// frame's, and the draws move with the grasp when the planning frame turns).
pub fn perturbed<R: Rng>(tcp: &Pose, noise: &PoseNoise, rng: &mut R) -> Pose {
    let mut normal = || -> Real { StandardNormal.sample(rng) };
    let offset = Vec3::new(normal(), normal(), normal()) * noise.position;
    let turn = Vec3::new(normal(), normal(), normal()) * noise.rotation_deg.to_radians();
    let error = Isometry3::from_parts(
        Translation3::from(offset),
        UnitQuaternion::from_scaled_axis(turn),
    );
    Pose {
        iso: tcp.iso * error,
    }
}

/// The share of `noise.samples` perturbations of `tcp` (`T_obj_tcp`) that `check`
/// finds holding.
pub fn share_that_holds<R: Rng>(
    check: &PoseCheck<'_>,
    tcp: &Pose,
    noise: &PoseNoise,
    rng: &mut R,
) -> Real {
    let samples = noise.samples.max(1);
    let held = (0..samples)
        .filter(|_| check.jaw_status(&perturbed(tcp, noise, rng)) == PoseStatus::Ok)
        .count();
    held as Real / samples as Real
}
