//! The scenes of `POST /v1/evaluate`: one contact set, or a hand's poses checked.

use super::{ContactGlyph, Painter, colours, hand_boxes, v3};
use crate::force::Vec3;
use crate::hand::{HandDescription, Pose};
use crate::object::PreparedObject;
use crate::wire::evaluate::{EvaluateRequest, EvaluateResponse};
use crate::wire::poses::{PoseEvaluateRequest, PoseEvaluateResponse};
use nalgebra::Isometry3;
use serde_json::json;

/// The `.glb` of one evaluated contact set: its contacts (projected onto `object`
/// when the request named one), forces and friction cones, coloured by the status.
pub fn contacts_scene(
    request: &EvaluateRequest,
    response: &EvaluateResponse,
    object: Option<&PreparedObject>,
) -> Result<Vec<u8>, String> {
    let projections = response.projections.as_deref().unwrap_or(&[]);
    let glyphs: Vec<ContactGlyph> = request
        .contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let projected = projections.get(i);
            let finger = response.fingers.get(i);
            ContactGlyph {
                position: projected
                    .and_then(|p| p.position)
                    .map_or_else(|| v3(&c.position), |p| v3(&p)),
                normal: projected
                    .and_then(|p| p.normal)
                    .or(c.normal)
                    .map(|n| v3(&n)),
                force: finger.map(|f| v3(&f.force)),
                mu: c.mu,
                usage: finger.and_then(|f| f.friction_use),
            }
        })
        .collect();
    let largest = response.max_finger_force;
    let centroid = glyphs.iter().map(|g| g.position).sum::<Vec3>() / glyphs.len().max(1) as f64;
    let spread = glyphs
        .iter()
        .map(|g| (g.position - centroid).norm())
        .fold(0.0, f64::max);
    let radius = object.map_or(spread, PreparedObject::bounding_radius);
    let mut painter = Painter::new(radius, largest);
    let mut top = Vec::new();
    if let Some(obj) = object {
        let axis = response.wrench_axis.as_ref().and_then(|a| {
            let d = v3(&a.direction);
            (d.norm() > 0.0).then(|| (v3(&a.point), d.normalize()))
        });
        top.push(painter.object(obj, &Isometry3::identity(), obj.com, axis));
    }
    let status = colours::force_status(response.status);
    let contacts = painter.contacts("contact_set", &Isometry3::identity(), &glyphs, status);
    let extras = json!({
        "status": response.status,
        "reason": response.reason,
        "max_finger_force": response.max_finger_force,
        "max_interaction": response.max_interaction,
        "force_scale_m_per_n": painter.sizes.force_scale,
    });
    top.push(painter.group("contact_set".to_owned(), vec![contacts], extras));
    let root_extras = json!({"object": response.object});
    painter.finish("object", top, root_extras)
}

/// The `.glb` of a pose check: the object at `object_pose` and, for every pose, the
/// hand's boxes there, its contacts, forces and cones, coloured by its verdict.
pub fn poses_scene(
    request: &PoseEvaluateRequest,
    response: &PoseEvaluateResponse,
    object: &PreparedObject,
    hand: &HandDescription,
    object_pose: &Isometry3<f64>,
    scene: Option<&crate::scene::Scene>,
) -> Result<Vec<u8>, String> {
    let largest = response
        .results
        .iter()
        .flat_map(|r| &r.verdict.contacts)
        .filter_map(|c| c.force.map(|f| v3(&f).norm()))
        .fold(0.0, f64::max);
    let mu = request.mu.unwrap_or(hand.mu);
    let mut painter = Painter::new(object.bounding_radius(), largest);
    let mut top = vec![painter.object(object, object_pose, object.com, None)];
    for (result, candidate) in response.results.iter().zip(&request.poses) {
        let status = colours::pose_status(result.verdict.status);
        let name = format!("pose_{}", result.index);
        let glyphs: Vec<ContactGlyph> = result
            .verdict
            .contacts
            .iter()
            .map(|c| ContactGlyph {
                position: v3(&c.position),
                normal: Some(v3(&c.normal)),
                force: c.force.map(|f| v3(&f)),
                mu,
                usage: c.friction_use,
            })
            .collect();
        // Contacts and poses are both in the planning frame.
        let mut children = vec![painter.contacts(&name, &Isometry3::identity(), &glyphs, status)];
        let pose = Pose::from_wire(candidate.position, candidate.quaternion);
        // A jaw refused before it closed is drawn fully open.
        let boxes = hand_boxes(
            hand,
            &pose,
            result.verdict.width.unwrap_or(hand.max_aperture),
        );
        children.push(painter.hand(&name, &boxes, &pose.iso, status));
        let extras = json!({
            "index": result.index,
            "status": result.verdict.status,
            "reason": result.verdict.reason,
            "width": result.verdict.width,
            "efforts": result.verdict.efforts,
            "max_finger_force": result.verdict.max_finger_force,
            "quality": result.quality,
            "force_scale_m_per_n": painter.sizes.force_scale,
        });
        top.push(painter.group(name, children, extras));
    }
    let frame_id = response.pose_frame.frame_id.clone();
    if let Some(scene) = scene {
        let (lo, hi) = object.aabb();
        let centre = (object_pose * nalgebra::Point3::from((lo + hi) / 2.0)).coords;
        top.push(painter.obstacles(scene, &[], &centre, 2.0 * object.bounding_radius()));
    }
    let extras =
        json!({"object": response.object, "hand": response.hand, "counts": response.counts});
    painter.finish(&frame_id, top, extras)
}
