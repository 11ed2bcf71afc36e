//! What the hand must stay out of besides the object: the keep-out half-spaces and a
//! placed scene ([`crate::scene`]), and the scene's three checks of a hand pose.
//!
//! A pose is refused when any of these comes within the scene's clearance of an
//! obstacle, checked in this order:
//! 1. `scene_collision`: the hand at its pre-grasp opening (a jaw's fingers swept over
//!    their closing stroke, the palm; a multi-finger hand's palm and finger boxes);
//! 2. `approach_blocked`: the same pieces swept back along the approach axis over
//!    `pre_grasp_approach.desired_distance` (the straight approach);
//! 3. `retreat_blocked`: the hand closed on the object, swept along the retreat over
//!    `post_grasp_retreat.desired_distance`, and the object it holds, moved as far.
//!
//! A jaw's pieces and a palm are boxes aligned with the hand's frame, so a piece swept
//! along the approach axis is again a box: those sweeps are exact, not sampled. A
//! finger link turned in the hand's frame ([`super::links`]) is swept as the box of the
//! hand's axes that holds it: a bound, never a miss.

use super::collision::{HandBox, Rejection};
use super::pose::Motions;
use crate::force::Vec3;
use crate::object::{HalfSpace, PreparedObject};
use crate::scene::{Piece, Placed};
use nalgebra::UnitQuaternion;

/// The world the hand moves in.
#[derive(Clone, Copy)]
pub struct Surroundings<'a> {
    /// Half-spaces no part of the hand may enter.
    pub keep_out: &'a [HalfSpace],
    /// The scene around the object, placed in its frame.
    pub scene: Option<&'a Placed>,
    /// The approach and retreat distances the scene checks sweep over.
    pub motions: Motions,
}

impl<'a> Surroundings<'a> {
    /// Keep-outs alone, no scene.
    pub fn keep_out(keep_out: &'a [HalfSpace]) -> Surroundings<'a> {
        Surroundings {
            keep_out,
            scene: None,
            motions: Motions::default(),
        }
    }

    /// The scene's checks of a pose whose pieces at the pre-grasp opening are `open`
    /// and, closed on the object, `closed` (the first of each aligned with the hand's
    /// frame, whose +Z is the approach).
    pub fn clear(
        &self,
        object: &PreparedObject,
        open: &[HandBox],
        closed: &[HandBox],
    ) -> Result<(), Rejection> {
        self.clear_hand(open, closed)?;
        self.clear_held(object, closed)
    }

    /// Checks 1 and 2, and 3 for the hand alone.
    fn clear_hand(&self, open: &[HandBox], closed: &[HandBox]) -> Result<(), Rejection> {
        let Some(scene) = self.scene else {
            return Ok(());
        };
        let pieces: Vec<Piece> = open.iter().map(|b| piece(b, 0.0)).collect();
        if let Some((k, obstacle)) = scene.blocked(&pieces) {
            return Err(Rejection::Scene {
                part: open[k].part,
                obstacle,
            });
        }
        let hand = open.first().map(|b| b.pose.iso.rotation);
        let approach = self.motions.pre_grasp_approach().desired_distance;
        let swept: Vec<Piece> = open.iter().map(|b| swept_back(b, hand, approach)).collect();
        if let Some((k, obstacle)) = scene.blocked(&swept) {
            return Err(Rejection::ApproachBlocked {
                part: open[k].part,
                obstacle,
            });
        }
        let retreat = self.motions.post_grasp_retreat().desired_distance;
        let swept: Vec<Piece> = closed
            .iter()
            .map(|b| swept_back(b, hand, retreat))
            .collect();
        if let Some((k, obstacle)) = scene.blocked(&swept) {
            return Err(Rejection::RetreatBlocked {
                part: Some(closed[k].part),
                obstacle,
            });
        }
        Ok(())
    }

    /// Check 3 for the held object: moved with the hand over the retreat, it must not
    /// run into an obstacle.
    fn clear_held(&self, object: &PreparedObject, closed: &[HandBox]) -> Result<(), Rejection> {
        let Some(scene) = self.scene else {
            return Ok(());
        };
        let retreat = self.motions.post_grasp_retreat().desired_distance;
        if let Some(first) = closed.first() {
            let back = -first.pose.approach() * retreat;
            if let Some(obstacle) = scene.retreat_blocked(object, &back) {
                return Err(Rejection::RetreatBlocked {
                    part: None,
                    obstacle,
                });
            }
        }
        Ok(())
    }

    /// The nearest obstacle to the hand at its pre-grasp opening: distance and index.
    pub fn nearest(&self, open: &[HandBox]) -> Option<(f64, usize)> {
        let pieces: Vec<Piece> = open.iter().map(|b| piece(b, 0.0)).collect();
        self.scene?.nearest(&pieces)
    }
}

/// Box `b` swept back along the hand's -Z (`hand`, the rotation of its first piece) by
/// `back` metres: `b` itself when aligned with the hand, else the box of the hand's
/// axes around it.
fn swept_back(b: &HandBox, hand: Option<UnitQuaternion<f64>>, back: f64) -> Piece {
    match hand {
        Some(r) if r != b.pose.iso.rotation => {
            let within = (r.inverse() * b.pose.iso.rotation).to_rotation_matrix();
            let aligned = HandBox {
                part: b.part,
                pose: super::pose::Pose {
                    iso: nalgebra::Isometry3::from_parts(b.pose.iso.translation, r),
                },
                half: within.matrix().abs() * b.half,
            };
            piece(&aligned, back)
        }
        _ => piece(b, back),
    }
}

/// Box `b` swept back along its own -Z by `back` metres, as a [`Piece`].
pub fn piece(b: &HandBox, back: f64) -> Piece {
    let mut pose = b.pose.iso;
    let z: Vec3 = pose.rotation * Vec3::z();
    pose.translation.vector -= z * (back / 2.0);
    Piece {
        pose,
        half: b.half + Vec3::new(0.0, 0.0, back / 2.0),
    }
}
