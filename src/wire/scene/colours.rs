//! The colours of a scene (linear RGBA; README "Scenes" lists them).

use crate::force::Status;
use crate::wire::poses::PoseStatus;

/// The object's surface.
pub const OBJECT: [f32; 4] = [0.62, 0.64, 0.68, 1.0];
/// The surface of an object from a cloud that no point saw: inferred, not measured.
pub const INFERRED: [f32; 4] = [0.93, 0.66, 0.32, 1.0];
/// The centre-of-mass marker.
pub const COM: [f32; 4] = [0.75, 0.1, 0.85, 1.0];
/// The load's wrench axis.
pub const WRENCH_AXIS: [f32; 4] = [0.1, 0.35, 0.95, 1.0];
/// The TCP triad's X, Y and Z.
pub const AXES: [[f32; 4]; 3] = [
    [0.9, 0.1, 0.1, 1.0],
    [0.1, 0.8, 0.1, 1.0],
    [0.15, 0.3, 1.0, 1.0],
];
/// A grasp or pose that holds.
pub const OK: [f32; 4] = [0.15, 0.7, 0.25, 1.0];
/// Refused for a reason of geometry: collision, aperture, reach.
pub const REFUSED: [f32; 4] = [0.95, 0.5, 0.1, 1.0];
/// Refused for a reason of force: slips, force limit, no solution.
pub const FAILED: [f32; 4] = [0.85, 0.1, 0.1, 1.0];
/// Balances but does not hold (two point contacts below the centre of mass).
pub const UNSTABLE: [f32; 4] = [0.95, 0.8, 0.1, 1.0];

/// A scene's obstacles (translucent: the grasp inside a bin stays visible).
pub const OBSTACLE: [f32; 4] = [0.55, 0.5, 0.45, 0.3];
/// A sensed cloud's points.
pub const OBSTACLE_POINTS: [f32; 4] = [0.2, 0.45, 0.75, 1.0];

/// How opaque a friction cone is.
pub const CONE_ALPHA: f32 = 0.3;
/// How opaque the hand's boxes are.
pub const HAND_ALPHA: f32 = 0.45;

/// `rgba` with alpha `alpha`.
pub fn with_alpha(rgba: [f32; 4], alpha: f32) -> [f32; 4] {
    [rgba[0], rgba[1], rgba[2], alpha]
}

/// The friction-use gradient, rounded to tenths so that a scene has few materials:
/// green with margin (0), through yellow (0.5), to red at the limit (1); past the limit
/// or with no compressive force, dark purple. Answers the bin's name and colour.
pub fn friction_use(usage: Option<f64>) -> (String, [f32; 4]) {
    const MARGIN: [f32; 3] = [0.1, 0.75, 0.2];
    const HALF: [f32; 3] = [0.95, 0.85, 0.1];
    const LIMIT: [f32; 3] = [0.85, 0.1, 0.1];
    let Some(u) = usage.filter(|u| u.is_finite() && *u <= 1.0 + 1e-9) else {
        return ("friction_use_over".to_owned(), [0.45, 0.05, 0.4, 1.0]);
    };
    let bin = (u.max(0.0) * 10.0).round() / 10.0;
    let t = bin as f32;
    let (a, b, s) = if t <= 0.5 {
        (MARGIN, HALF, t / 0.5)
    } else {
        (HALF, LIMIT, (t - 0.5) / 0.5)
    };
    let mix = |k: usize| a[k] + (b[k] - a[k]) * s;
    (
        format!("friction_use_{bin:.1}"),
        [mix(0), mix(1), mix(2), 1.0],
    )
}

/// The material name and colour of an evaluation's status.
pub fn force_status(status: Status) -> (&'static str, [f32; 4]) {
    match status {
        Status::Ok => ("status_ok", OK),
        Status::Infeasible => ("status_infeasible", FAILED),
        Status::IllPosed => ("status_ill_posed", FAILED),
        Status::InteractionFailed => ("status_interaction_failed", REFUSED),
    }
}

/// The material name and colour of a pose check's verdict.
pub fn pose_status(status: PoseStatus) -> (&'static str, [f32; 4]) {
    match status {
        PoseStatus::Ok => ("status_ok", OK),
        PoseStatus::Collision => ("status_collision", REFUSED),
        PoseStatus::EdgeContact => ("status_edge_contact", REFUSED),
        PoseStatus::Aperture => ("status_aperture", REFUSED),
        PoseStatus::Reach => ("status_reach", REFUSED),
        PoseStatus::SceneCollision => ("status_scene_collision", REFUSED),
        PoseStatus::ApproachBlocked => ("status_approach_blocked", REFUSED),
        PoseStatus::RetreatBlocked => ("status_retreat_blocked", REFUSED),
        PoseStatus::Unstable => ("status_unstable", UNSTABLE),
        PoseStatus::Slips => ("status_slips", FAILED),
        PoseStatus::ForceLimit => ("status_force_limit", FAILED),
        PoseStatus::Infeasible => ("status_infeasible", FAILED),
    }
}

#[cfg(test)]
mod tests {
    use super::friction_use;

    #[test]
    fn the_gradient_runs_from_green_to_red() {
        let (n0, c0) = friction_use(Some(0.0));
        let (n1, c1) = friction_use(Some(1.0));
        assert_eq!(
            (n0.as_str(), n1.as_str()),
            ("friction_use_0.0", "friction_use_1.0")
        );
        assert!(c0[1] > c0[0] && c1[0] > c1[1], "{c0:?} {c1:?}");
        assert_eq!(friction_use(Some(1.3)).0, "friction_use_over");
        assert_eq!(friction_use(None).0, "friction_use_over");
        assert_eq!(friction_use(Some(0.44)).0, "friction_use_0.4");
    }
}
