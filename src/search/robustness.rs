//! How much of a grasp survives the robot's error (docs/search.md, "Robustness"): a
//! jaw's hand pose moved by a sampled placement error, then checked as a planner's pose
//! is (`POST /v1/evaluate` with `poses`: close the jaw, find the contacts and their
//! patches, run the force core, apply the limits). The robustness is the share of
//! samples that still hold ([`super::finalists`] checks them only as far as the ranking
//! needs).
//!
//! The error is drawn along the TCP's axes: the TCP moves by a normal offset of
//! `position` per axis and turns about itself by a rotation vector normal with
//! `rotation_deg` per axis, as Dex-Net's robust metrics perturb a gripper pose; the
//! draws are Latin-hypercube stratified ([`draws`]). Each
//! grasp draws from its own seeded stream, so the share is the same whatever the
//! thread count and whatever the planning frame.

use super::gripper::{Gripper, JAW_CLEARANCE};
use super::params::PoseNoise;
use super::problem::Problem;
use super::verify::PoseCheck;
use crate::force::{Options, Real, Vec3};
use crate::hand::Pose;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use rand::seq::SliceRandom;
use rand::{Rng, RngExt};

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
        links: gripper.links.as_deref(),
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

/// `tcp` (`T_obj_tcp`) moved by the error `draw` (six standard normal values: the
/// offset then the rotation vector, in units of `noise`), along the TCP's own axes (the
/// noise is isotropic, so this is the distribution along the planning frame's, and the
/// draws move with the grasp when the planning frame turns).
pub fn perturbed(tcp: &Pose, noise: &PoseNoise, draw: &[Real; 6]) -> Pose {
    let offset = Vec3::new(draw[0], draw[1], draw[2]) * noise.position;
    let turn = Vec3::new(draw[3], draw[4], draw[5]) * noise.rotation_deg.to_radians();
    let error = Isometry3::from_parts(
        Translation3::from(offset),
        UnitQuaternion::from_scaled_axis(turn),
    );
    Pose {
        iso: tcp.iso * error,
    }
}

/// `samples` draws of six standard normal values, Latin-hypercube stratified: along
/// each of the six axes every one of `samples` equal-probability strata holds exactly
/// one draw (placed at random within it, the strata matched at random across axes).
/// Whether a grasp holds turns mostly on one or two directions of error (the offset
/// across an edge, the tilt that lifts a pad), and stratifying them makes 32 draws
/// estimate the share about as well as a few hundred independent ones would.
pub fn draws<R: Rng>(samples: usize, rng: &mut R) -> Vec<[Real; 6]> {
    let mut out = vec![[0.0; 6]; samples];
    let mut order: Vec<usize> = (0..samples).collect();
    for axis in 0..6 {
        order.shuffle(rng);
        for (draw, &stratum) in out.iter_mut().zip(&order) {
            let u = (stratum as Real + rng.random::<Real>()) / samples as Real;
            draw[axis] = normal_quantile(u);
        }
    }
    out
}

/// The standard normal quantile `Φ⁻¹(p)`, `p` in (0, 1): Acklam's rational
/// approximation (relative error below 1.2e-9), ample for drawing pose errors.
fn normal_quantile(p: Real) -> Real {
    const A: [Real; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.383577518672690e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [Real; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [Real; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [Real; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    let tail = |q: Real| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.02425 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_quantile_inverts_the_normal_distribution() {
        // Φ(1.959963985) = 0.975, Φ(-2.326347874) = 0.01, Φ(0) = 0.5.
        assert!((normal_quantile(0.975) - 1.959963985).abs() < 1e-8);
        assert!((normal_quantile(0.01) + 2.326347874).abs() < 1e-8);
        assert!(normal_quantile(0.5).abs() < 1e-12);
    }

    #[test]
    fn each_axis_has_one_draw_in_each_stratum() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let n = 32;
        let all = draws(n, &mut rng);
        for axis in 0..6 {
            let mut seen = vec![false; n];
            for d in &all {
                // The stratum: how many of the strata's lower bounds lie below it.
                let k = (1..n)
                    .filter(|&j| normal_quantile(j as f64 / n as f64) <= d[axis])
                    .count();
                assert!(!seen[k], "axis {axis}: two draws in stratum {k}");
                seen[k] = true;
            }
        }
    }
}
