//! What to relax when no grasp survived: the reasons that removed candidates, largest
//! first, each with the nearest miss and the request field to change.

use super::constraints::{Rejection, Rejections};
use super::params::{Hand, Settings};
use crate::scene::Placed;

/// A sentence naming the binding constraints, or `None` when nothing was rejected (no
/// candidate could be generated at all, which the caller words itself).
pub fn explain(
    rejections: &Rejections,
    hand: &Hand,
    settings: &Settings,
    generated: u64,
    scene: Option<&Placed>,
) -> String {
    let mut reasons: Vec<(Rejection, u64)> = Rejection::ALL
        .iter()
        .map(|&r| (r, rejections.count(r)))
        .filter(|&(_, c)| c > 0)
        .collect();
    if reasons.is_empty() {
        return format!(
            "no candidate contact set could be placed on the object ({generated} generated); \
             raise search.candidates or try search.strategy \"uniform\""
        );
    }
    reasons.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.as_str().cmp(b.0.as_str())));
    let parts: Vec<String> = reasons
        .iter()
        .map(|&(r, c)| {
            format!(
                "{} removed {c} ({})",
                r.as_str(),
                advice(r, rejections, hand, settings, scene)
            )
        })
        .collect();
    format!(
        "no grasp survived {generated} candidates: {}",
        parts.join("; ")
    )
}

fn advice(
    reason: Rejection,
    r: &Rejections,
    hand: &Hand,
    settings: &Settings,
    scene: Option<&Placed>,
) -> String {
    let blocker = match (r.most_blocking(), scene) {
        (Some((i, c)), Some(s)) => format!("'{}' refused the most poses ({c})", s.label(i)),
        _ => "an obstacle".to_owned(),
    };
    let clearance = scene.map_or(0.0, Placed::clearance);
    let (lo, hi) = hand.aperture.unwrap_or((0.0, 0.0));
    // A hand model fixes the finger count: only a bare search can add fingers.
    let more_fingers = if hand.aperture.is_none() {
        " or add fingers"
    } else {
        ""
    };
    let soft = hand.contact.gamma() > 0.0;
    match reason {
        Rejection::Aperture => match (r.narrowest_over_aperture, r.widest_under_aperture) {
            (Some(s), _) => format!(
                "the narrowest span found was {s:.6} m and the hand opens {lo:.6}..{hi:.6} m; \
                 grasp a narrower part of the object or use a hand with a wider stroke"
            ),
            (None, Some(s)) => format!(
                "the widest span found was {s:.6} m and the hand closes no further than {lo:.6} m"
            ),
            (None, None) => format!("the hand opens {lo:.6}..{hi:.6} m"),
        },
        Rejection::MinScore => match r.best_score_below {
            Some(s) => format!(
                "the best scored {s:.4} against filters.min_score {:.4}; lower filters.min_score",
                settings.min_score.unwrap_or(0.0)
            ),
            None => "lower filters.min_score".into(),
        },
        Rejection::Approach => {
            "no hand pose approached from inside filters.approach_cone; widen its half_angle_deg \
             or turn its axis"
                .into()
        }
        Rejection::Workspace => {
            "the hand's origin fell outside filters.workspace; enlarge the box or check \
             object_pose"
                .into()
        }
        Rejection::Reach => {
            "a contact lay outside every fingertip's workspace (or its pad would pull); \
             check the hand's fingertips"
                .into()
        }
        Rejection::Collision => {
            "every approach tried put a finger or the palm into the object; the contacts sit \
             where the hand cannot reach, as inside a cavity or behind a handle"
                .into()
        }
        Rejection::KeepOut => "contacts fell in a keep-out half-space; check hand.keep_out".into(),
        Rejection::EdgeContact => {
            "where the hand closed, a pad or fingertip hung over an edge of the object (less \
             than hand.min_pad_overlap of it over the object); lower hand.min_pad_overlap, or \
             use a hand with smaller pads or tips"
                .into()
        }
        Rejection::InferredSurface => {
            "a contact fell on surface the camera did not see (the reconstruction inferred \
             it); add a view from another side, or set search.contacts_on to \"any\" to \
             grasp the inferred surface too"
                .into()
        }
        Rejection::SceneCollision => format!(
            "the hand at its pre-grasp opening came within scene.clearance ({clearance:.4} m) \
             of an obstacle; {blocker}: check the scene's poses, lower scene.clearance, or \
             leave the hand more room"
        ),
        Rejection::ApproachBlocked => format!(
            "the straight approach passed an obstacle; {blocker}: shorten \
             pre_grasp_approach.desired_distance or approach from another side \
             (filters.approach_cone)"
        ),
        Rejection::RetreatBlocked => format!(
            "the retreat with the object held ran into an obstacle; {blocker}: shorten \
             post_grasp_retreat.desired_distance or approach from a side the object can leave by"
        ),
        Rejection::TooClose => match r.widest_spacing {
            Some(s) => format!("the best spacing found was {s:.6} m; lower hand.min_spacing"),
            None => "lower hand.min_spacing".into(),
        },
        Rejection::TooWide => match r.narrowest_span {
            Some(s) => format!(
                "the narrowest span found was {s:.6} m against hand.max_span {:.6} m; \
                 raise hand.max_span{more_fingers}",
                hand.max_span.unwrap_or(0.0)
            ),
            None => "raise hand.max_span".into(),
        },
        Rejection::IllPosed => {
            "coincident contacts or a contact at the centroid; raise hand.min_spacing".into()
        }
        Rejection::Infeasible if hand.fingers_max == 2 && !soft => {
            "two point contacts resist no moment about the line between them, so under gravity \
             only chords through the vertical of the centre of mass hold; use soft pads \
             (hand.contact_model \"soft\" with hand.torsion_gamma), which resist a twist about \
             the normal, or raise search.candidates"
                .into()
        }
        Rejection::Infeasible if hand.fingers_max == 2 => format!(
            "the pads' torsion (gamma {:.6} m) could not carry the load's moment about the line \
             between them; grasp nearer the centre of mass or raise search.candidates",
            hand.contact.gamma()
        ),
        Rejection::Infeasible => format!(
            "the contacts cannot resist the load's moment; try search.strategy \"axis\"{more_fingers}"
        ),
        Rejection::NotForceClosure => {
            "the contacts could not resist every wrench (Ferrari-Canny ε = 0); raise hand.mu, \
             use soft pads or raise search.candidates"
                .into()
        }
        Rejection::Unstable => {
            "two point contacts held the load only by balancing, with the centre of mass above \
             the line between them (an inverted pendulum); use soft pads \
             (hand.contact_model \"soft\") or raise search.candidates to find chords below it"
                .into()
        }
        Rejection::InteractionFailed => "no interaction forces met the friction bounds".into(),
        Rejection::Slips => match r.least_mu_needed {
            Some(m) => format!(
                "on the true normals the best needed mu {m:.4} against hand.mu {:.4}; \
                 raise hand.safety (now {}: forces built for a lower design mu squeeze harder \
                 and tolerate normals that differ from the postulated ones) or raise \
                 hand.mu{more_fingers}",
                hand.mu, hand.safety
            ),
            None => format!("raise hand.safety or hand.mu{more_fingers}"),
        },
        Rejection::ForceLimit => match r.least_force_needed {
            Some(f) => format!(
                "the gentlest needed {f:.3} N against hand.max_finger_force {:.3} N; \
                 raise hand.max_finger_force or hand.mu",
                hand.max_finger_force.unwrap_or(0.0)
            ),
            None => "raise hand.max_finger_force".into(),
        },
    }
}
