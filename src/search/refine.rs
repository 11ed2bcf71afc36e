//! Local refinement: move one contact at a time over the surface and keep the move when
//! the grasp stays valid (with a hand model: still has a hand pose) and its combined
//! score improves.

use super::assess::Judge;
use super::candidates::{ContactSet, Geometry};
use super::constraints::{Refusal, Rejections};
use super::gripper::HandPlan;
use super::rank::Ranked;
use crate::force::{Evaluation, Real, Vec3};
use crate::object::PreparedObject;
use rand::{Rng, RngExt};

/// Moves tried per refined candidate.
pub const MOVES: usize = 24;
/// First step length as a fraction of the object's bounding radius.
const FIRST_STEP: Real = 0.05;
/// Step shrink after a rejected move.
const SHRINK: Real = 0.7;

/// Refines `candidate` in place with `MOVES` tries drawn from `rng`; returns how many
/// moves were kept. `pose_of` plans the hand pose of a moved set (`Ok(None)` without
/// a hand model); a move without a pose is not kept.
pub fn refine(
    candidate: &mut Ranked,
    object: &PreparedObject,
    judge: &Judge<'_>,
    pose_of: &(dyn Fn(&ContactSet) -> Result<Option<HandPlan>, Refusal> + Sync),
    geometry: &Geometry,
    rng: &mut impl Rng,
) -> usize {
    let radius = geometry.radius;
    let n = candidate.contacts.len();
    let mut step = FIRST_STEP * radius;
    let mut kept = 0;
    let mut rejections = Rejections::default();
    let mut scratch = Evaluation::default();
    let mut evaluated = 0;
    for m in 0..MOVES {
        let finger = m % n;
        let here = candidate.contacts[finger];
        let offset = tangent_step(&here.normal, step, rng);
        let moved = object.project(&(here.position + offset));
        if object.on_crease(&moved)
            || (geometry.observed_only && object.face_observed(moved.face) == Some(false))
        {
            // No normal on a crease edge: not a contact; nor off what the camera saw,
            // under `contacts_on = observed`.
            step *= SHRINK;
            continue;
        }
        let mut trial: ContactSet = candidate.contacts.clone();
        trial[finger] = moved;
        let better = judge
            .score(&trial, &mut scratch, &mut rejections, &mut evaluated)
            .filter(|&score| score > candidate.score);
        match better.map(|score| (score, pose_of(&trial))) {
            Some((score, Ok(plan))) => {
                candidate.contacts = trial;
                candidate.score = score;
                candidate.refined = true;
                candidate.plan = plan;
                kept += 1;
            }
            _ => step *= SHRINK,
        }
    }
    kept
}

/// A random vector of length `step` in the plane perpendicular to `normal`.
fn tangent_step(normal: &Vec3, step: Real, rng: &mut impl Rng) -> Vec3 {
    let helper = if normal.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let a = normal.cross(&helper).normalize();
    let b = normal.cross(&a);
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    (a * angle.cos() + b * angle.sin()) * step
}
