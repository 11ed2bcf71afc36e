//! Finger efforts from the force core: each finger's effort is the magnitude of the
//! force it exerts on the object (`Evaluation::fingers()[i].force`), checked against
//! the hand's largest force per finger.

use super::collision::Rejection;
use super::description::HandDescription;
use super::palm::PalmGrasp;
use crate::force::Evaluation;

/// One effort (N) per contact, in contact order: `|F_i|` of the force core's solution.
/// Non-finite values (never produced by `force::evaluate`) become 0.
pub fn contact_efforts(evaluation: &Evaluation) -> Vec<f64> {
    evaluation
        .fingers()
        .iter()
        .map(|f| {
            let n = f.force.norm();
            if n.is_finite() { n } else { 0.0 }
        })
        .collect()
}

/// One effort (N) per finger of a multi-finger hand, in the description's finger
/// order: the effort of the contact assigned to it, 0 for an unused finger.
pub fn finger_efforts(grasp: &PalmGrasp, contact_efforts: &[f64], fingers: usize) -> Vec<f64> {
    let mut out = vec![0.0; fingers];
    for t in &grasp.targets {
        if let (Some(slot), Some(e)) = (out.get_mut(t.finger), contact_efforts.get(t.contact)) {
            *slot = *e;
        }
    }
    out
}

/// `force_limit` when some effort exceeds the hand's `max_force`.
pub fn check_efforts(desc: &HandDescription, efforts: &[f64]) -> Result<(), Rejection> {
    match efforts
        .iter()
        .enumerate()
        .find(|(_, e)| e.is_nan() || **e > desc.max_force)
    {
        Some((finger, &force)) => Err(Rejection::ForceLimit { finger, force }),
        None => Ok(()),
    }
}
