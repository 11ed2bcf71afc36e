//! What to relax when no grasp survived: the reasons that removed candidates, largest
//! first, each with the nearest miss and the request field to change.

use super::constraints::{Rejection, Rejections};
use super::params::Hand;

/// A sentence naming the binding constraints, or `None` when nothing was rejected (no
/// candidate could be generated at all, which the caller words itself).
pub fn explain(rejections: &Rejections, hand: &Hand, generated: u64) -> String {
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
                advice(r, rejections, hand)
            )
        })
        .collect();
    format!(
        "no grasp survived {generated} candidates: {}",
        parts.join("; ")
    )
}

fn advice(reason: Rejection, r: &Rejections, hand: &Hand) -> String {
    match reason {
        Rejection::KeepOut => "contacts fell in a keep-out half-space; check hand.keep_out".into(),
        Rejection::TooClose => match r.widest_spacing {
            Some(s) => format!("the best spacing found was {s:.6} m; lower hand.min_spacing"),
            None => "lower hand.min_spacing".into(),
        },
        Rejection::TooWide => match r.narrowest_span {
            Some(s) => format!(
                "the narrowest span found was {s:.6} m against hand.max_span {:.6} m; \
                 raise hand.max_span or use more fingers",
                hand.max_span.unwrap_or(0.0)
            ),
            None => "raise hand.max_span".into(),
        },
        Rejection::IllPosed => {
            "coincident contacts or a contact at the centroid; raise hand.min_spacing".into()
        }
        Rejection::Infeasible => {
            "the contacts cannot resist the load's moment; add fingers or try search.strategy \"axis\""
                .into()
        }
        Rejection::InteractionFailed => "no interaction forces met the friction bounds".into(),
        Rejection::Slips => match r.least_mu_needed {
            Some(m) => format!(
                "on the true normals the best needed mu {m:.4} against hand.mu {:.4}; \
                 raise hand.safety (now {}: forces built for a lower design mu squeeze harder \
                 and tolerate normals that differ from the postulated ones), raise hand.mu \
                 or add fingers",
                hand.mu, hand.safety
            ),
            None => "raise hand.safety, raise hand.mu or add fingers".into(),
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
