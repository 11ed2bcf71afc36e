//! Values that parse and pass validation but are almost surely a mistake of units or
//! frames, said out loud: each [`Warning`] names the field (a JSON pointer) and the
//! likely fix. Answers carry them in `warnings`, beside their `status`; an empty list
//! is left out, so an answer without a doubt is the same bytes as before.
//!
//! - A contact projected onto the object from farther than [`FAR_SHARE`] of the
//!   object's size (its bounding box's diagonal) is warned of; from farther than the
//!   size itself ([`REFUSE_SHARE`]) it is no contact on that object and is refused.
//! - A hand length over [`HAND_LENGTH_LIMIT`] looks like millimetres.
//! - A load whose weight, held by friction, needs more than [`FORCE_SHARE`] times the
//!   hand's force limit at every finger looks like grams.

use crate::hand::HandDescription;
use crate::wire::WireError;
use crate::wire::search::LoadSpec;
use serde::{Deserialize, Serialize};

/// A doubt about a request that was answered anyway.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// The field (JSON pointer into the request).
    pub pointer: String,
    /// What looks wrong and the likely fix.
    pub detail: String,
}

/// A contact moved more than this share of the object's size is warned of.
pub const FAR_SHARE: f64 = 0.1;
/// A contact moved more than this share of the object's size is refused.
pub const REFUSE_SHARE: f64 = 1.0;
/// Hand lengths over this (m) look like millimetres: no gripper opens a metre.
pub const HAND_LENGTH_LIMIT: f64 = 1.0;
/// A load needing this many times the force limit at every finger looks like grams.
pub const FORCE_SHARE: f64 = 10.0;

/// The doubts about contacts that moved `distances[i]` (m) onto an object `size`
/// across (m), or the refusal of the first that moved farther than the object's size.
/// `pointer(i)` names contact `i`'s position field.
pub fn contact_distances(
    distances: &[Option<f64>],
    size: f64,
    pointer: impl Fn(usize) -> String,
) -> Result<Vec<Warning>, WireError> {
    let mut warnings = Vec::new();
    for (i, d) in distances.iter().enumerate() {
        let Some(d) = d.filter(|d| d.is_finite()) else {
            continue;
        };
        let says = format!(
            "contact {i} lies {d:.4} m from the object's surface, {:.0}% of the object's {size:.4} m size: \
             positions are in metres{}",
            100.0 * d / size,
            if d > 100.0 * size {
                " (these look like millimetres)"
            } else {
                ", in the object's frame"
            }
        );
        if d > REFUSE_SHARE * size {
            return Err(WireError::invalid(
                pointer(i),
                format!("{says}; a contact this far is not on the object"),
            ));
        }
        if d > FAR_SHARE * size {
            warnings.push(Warning {
                pointer: pointer(i),
                detail: format!("{says}; it was moved onto the surface"),
            });
        }
    }
    Ok(warnings)
}

/// The doubts about a hand description's lengths (`at`: the description's pointer).
pub fn hand_lengths(hand: &HandDescription, at: &str) -> Vec<Warning> {
    let lengths = [
        ("max_aperture", hand.max_aperture),
        ("min_aperture", hand.min_aperture),
        ("finger_width", hand.finger_width),
        ("finger_depth", hand.finger_depth),
        ("finger_thickness", hand.finger_thickness),
        ("pad_length", hand.pad_length),
        ("palm/x", hand.palm.x),
        ("palm/y", hand.palm.y),
        ("palm/z", hand.palm.z),
    ];
    lengths
        .into_iter()
        .filter(|(_, v)| *v > HAND_LENGTH_LIMIT)
        .map(|(field, v)| Warning {
            pointer: format!("{at}/{field}"),
            detail: format!(
                "{field} is {v} m, larger than any gripper: lengths are in metres ({v} mm is {})",
                v / 1000.0
            ),
        })
        .collect()
}

/// The doubt about `load.mass` (when given) under the load's gravity, held by friction
/// `mu` at `fingers` fingers of at most `max_force` N each.
pub fn load_mass(load: &LoadSpec, fingers: usize, mu: f64, max_force: f64) -> Option<Warning> {
    let mass = load.mass?;
    let weight = mass * nalgebra::Vector3::from(load.gravity).norm();
    let per_finger = weight / (fingers.max(1) as f64 * mu);
    if !(per_finger.is_finite() && max_force > 0.0 && per_finger > FORCE_SHARE * max_force) {
        return None;
    }
    Some(Warning {
        pointer: "/load/mass".to_owned(),
        detail: format!(
            "a {mass} kg load weighs {weight:.0} N: held by friction (mu {mu}) at {fingers} fingers that is \
             at least {per_finger:.0} N a finger, {:.0}x the hand's {max_force} N limit: masses are in \
             kilograms (did you mean {}?)",
            per_finger / max_force,
            mass / 1000.0
        ),
    })
}

/// The doubt about a hand pose whose TCP lies `distance` (m) from an object `size`
/// across, farther than the hand of `reach` (m) could touch it (`pointer`: the pose).
pub fn pose_distance(
    distance: f64,
    size: f64,
    reach: f64,
    index: usize,
    pointer: String,
) -> Option<Warning> {
    (distance.is_finite() && distance > size + reach).then(|| Warning {
        pointer,
        detail: format!(
            "pose {index} puts the hand {distance:.4} m from the object, beyond the object's {size:.4} m size \
             and the hand's {reach:.4} m reach: positions are in metres, in the frame of object_pose (a \
             search's poses come back in its object_pose's frame: send the same object_pose here)"
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn millimetre_contacts_on_a_metre_object_are_refused_and_near_misses_warned_of() {
        let at = |i: usize| format!("/contacts/{i}/position");
        let size = 0.125;
        let far = contact_distances(&[Some(0.0), Some(29.98)], size, at).unwrap_err();
        assert_eq!(far.pointer, "/contacts/1/position");
        assert!(
            far.message.contains("look like millimetres"),
            "{}",
            far.message
        );
        let near = contact_distances(&[Some(0.02), Some(0.001), None], size, at).unwrap();
        assert_eq!(near.len(), 1);
        assert_eq!(near[0].pointer, "/contacts/0/position");
    }

    #[test]
    fn a_350_kg_load_on_a_110_n_jaw_asks_for_grams() {
        let load = |mass: f64| LoadSpec {
            mass: Some(mass),
            ..LoadSpec::default()
        };
        let w = load_mass(&load(350.0), 2, 0.5, 110.0).unwrap();
        assert_eq!(w.pointer, "/load/mass");
        assert!(w.detail.contains("did you mean 0.35?"), "{}", w.detail);
        assert!(load_mass(&load(0.35), 2, 0.5, 110.0).is_none());
        assert!(load_mass(&LoadSpec::default(), 2, 0.5, 110.0).is_none());
    }
}
