//! Why the pose check refused a pose, in words: the hand's [`Rejection`] as the status
//! and reason of a [`PoseStatus`] verdict.

use crate::hand::collision::{Part, Rejection};
use crate::hand::{HandDescription, Motions};
use crate::scene::Placed;
use crate::search::verdict::PoseStatus;

/// The status and reason of a pose the hand model refused with `r`.
pub fn refusal(
    r: &Rejection,
    h: &HandDescription,
    scene: Option<&Placed>,
    motions: &Motions,
) -> (PoseStatus, String) {
    let part = |p: &Part| match p {
        Part::Palm => "the palm".to_owned(),
        Part::Finger(f) => format!("finger {f}"),
    };
    match r {
        Rejection::Aperture { width } if *width >= h.max_aperture => (
            PoseStatus::Aperture,
            format!(
                "the object is wider along the closing axis than the {:.6} m {} opens",
                h.max_aperture, h.name
            ),
        ),
        Rejection::Aperture { width } => (
            PoseStatus::Aperture,
            format!(
                "the grasp needs an opening of {width:.6} m; {} opens {:.6}..{:.6} m",
                h.name, h.min_aperture, h.max_aperture
            ),
        ),
        Rejection::Collision { part: p } => (
            PoseStatus::Collision,
            format!("{} intersects the object", part(p)),
        ),
        Rejection::KeepOut { part: p, plane } => (
            PoseStatus::Collision,
            format!("{} enters keep_out {plane}", part(p)),
        ),
        Rejection::Workspace | Rejection::Fingers { .. } => (
            PoseStatus::Reach,
            "some contact lies outside every free fingertip's workspace, beyond what its joints \
                 reach, or where its pad would pull"
                .to_owned(),
        ),
        Rejection::ForceLimit { finger, force } => (
            PoseStatus::ForceLimit,
            format!(
                "finger {finger} needs {force:.3} N against max_force {:.3} N",
                h.max_force
            ),
        ),
        Rejection::Scene { part: p, obstacle } => (
            PoseStatus::SceneCollision,
            format!(
                "{} comes within the scene's clearance ({:.4} m) of {}",
                part(p),
                scene.map_or(0.0, Placed::clearance),
                named(scene, *obstacle)
            ),
        ),
        Rejection::ApproachBlocked { part: p, obstacle } => (
            PoseStatus::ApproachBlocked,
            format!(
                "on the {:.4} m approach {} comes within the scene's clearance of {}",
                motions.pre_grasp_approach().desired_distance,
                part(p),
                named(scene, *obstacle)
            ),
        ),
        Rejection::RetreatBlocked { part: p, obstacle } => (
            PoseStatus::RetreatBlocked,
            format!(
                "on the {:.4} m retreat {} {}",
                motions.post_grasp_retreat().desired_distance,
                p.as_ref().map_or("the held object".to_owned(), |p| part(p)),
                match p {
                    Some(_) => format!(
                        "comes within the scene's clearance of {}",
                        named(scene, *obstacle)
                    ),
                    None => format!("runs into {}", named(scene, *obstacle)),
                }
            ),
        ),
        Rejection::Approach | Rejection::Degenerate => (
            PoseStatus::Infeasible,
            "the pose defines no grasp".to_owned(),
        ),
    }
}

/// An obstacle as a reason names it.
fn named(scene: Option<&Placed>, index: usize) -> String {
    scene.map_or_else(
        || format!("obstacle {index}"),
        |s| format!("'{}'", s.label(index)),
    )
}
