//! The scene of a search: the object and every returned grasp.

use super::{ContactGlyph, Painter, colours, hand_boxes, v3};
use crate::hand::{HandDescription, Pose};
use crate::object::PreparedObject;
use crate::scene::Scene;
use crate::wire::search::SearchResponse;
use nalgebra::Isometry3;
use serde_json::json;

/// The `.glb` of `response`, a search on `object` with the hand model `hand` (when it
/// named one), whose poses are in the frame where the object sits at `object_pose`.
pub fn search_scene(
    response: &SearchResponse,
    object: &PreparedObject,
    hand: Option<&HandDescription>,
    object_pose: &Isometry3<f64>,
    scene: Option<&Scene>,
) -> Result<Vec<u8>, String> {
    let largest = response
        .grasps
        .iter()
        .flat_map(|g| &g.contacts)
        .map(|c| v3(&c.force).norm())
        .fold(0.0, f64::max);
    let mut painter = Painter::new(object.bounding_radius(), largest);
    let axis = &response.wrench.axis;
    let direction = v3(&axis.direction);
    let object_node = painter.object(
        object,
        object_pose,
        Some(v3(&response.object.com)),
        (direction.norm() > 0.0).then(|| (v3(&axis.point), direction.normalize())),
    );
    let mut top = vec![object_node];
    let ok = colours::force_status(crate::force::Status::Ok);
    for g in &response.grasps {
        let glyphs: Vec<ContactGlyph> = g
            .contacts
            .iter()
            .map(|c| ContactGlyph {
                position: v3(&c.position),
                normal: Some(v3(&c.normal)),
                force: Some(v3(&c.force)),
                mu: response.hand.mu,
                usage: Some(c.friction_use),
            })
            .collect();
        let name = format!("grasp_{}", g.rank);
        let mut children = vec![painter.contacts(&name, object_pose, &glyphs, ok)];
        if let (Some(hp), Some(desc)) = (&g.hand_pose, hand) {
            let pose = Pose::from_wire(hp.pose.position, hp.pose.quaternion);
            let boxes = hand_boxes(desc, &pose, hp.width);
            children.push(painter.hand(&name, &boxes, &pose.iso, ok));
        }
        let extras = json!({
            "rank": g.rank,
            "score": g.score,
            "status": g.status,
            "strategy": g.strategy,
            "fingers": g.fingers,
            "scores": g.scores,
            "quality": g.quality,
            "max_finger_force": g.max_finger_force,
            "force_scale_m_per_n": painter.sizes.force_scale,
        });
        top.push(painter.group(name, children, extras));
    }
    if let Some(scene) = scene {
        let refused: Vec<u64> = response
            .stats
            .by_obstacle
            .iter()
            .map(|o| o.refused)
            .collect();
        let (lo, hi) = object.aabb();
        let centre = (object_pose * nalgebra::Point3::from((lo + hi) / 2.0)).coords;
        top.push(painter.obstacles(scene, &refused, &centre, 2.0 * object.bounding_radius()));
    }
    let frame_id = response
        .pose_frame
        .as_ref()
        .map_or("object", |f| f.frame_id.as_str());
    let extras = json!({
        "object": response.object.id,
        "grasps": response.grasps.len(),
        "hint": response.hint,
    });
    painter.finish(frame_id, top, extras)
}
