//! The hand model of a search request and its pose filters: `hand.gripper`,
//! `object_pose` and `filters`, validated into the engine's [`search::Gripper`].

use super::request::{FiltersSpec, ObjectPoseSpec, SearchRequest};
use crate::force::{Real, Vec3};
use crate::hand::jaw::ApproachCone;
use crate::hand::{HandDescription, JawOptions, PalmOptions};
use crate::search::{self, PoseNms, TaskLoad};
use crate::wire::check::{finite, finite_vec3, isometry_at, positive};
use crate::wire::error::WireError;
use nalgebra::Isometry3;
use std::sync::Arc;

/// The frame of poses when a request has no `object_pose`: the object's own.
pub const OBJECT_FRAME: &str = "object";

/// The frame hand poses are answered in.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// `header.frame_id` of every pose: `object_pose.frame_id`, or `"object"`.
    pub frame_id: String,
    /// The object's pose in that frame (identity without `object_pose`).
    pub object_pose: Isometry3<Real>,
}

/// The answer frame of `object_pose`.
pub fn frame(pose: Option<&ObjectPoseSpec>) -> Result<Frame, WireError> {
    let Some(p) = pose else {
        return Ok(Frame {
            frame_id: OBJECT_FRAME.into(),
            object_pose: Isometry3::identity(),
        });
    };
    if p.frame_id.trim().is_empty() {
        return Err(WireError::invalid(
            "/object_pose/frame_id",
            "must name the planning frame, e.g. \"world\" or \"base_link\"",
        ));
    }
    Ok(Frame {
        frame_id: p.frame_id.clone(),
        object_pose: isometry_at("/object_pose", &p.position, &p.quaternion)?,
    })
}

/// The hand model `gripper` (at JSON pointer `at`) holds, validated, or `named`: the
/// hand its reference was looked up as (see `crate::service::lookup`).
pub fn resolve(
    gripper: Option<&serde_json::Value>,
    named: Option<HandDescription>,
    at: &str,
) -> Result<Option<HandDescription>, WireError> {
    match gripper {
        None => Ok(None),
        Some(serde_json::Value::String(_)) => Ok(named),
        Some(value @ serde_json::Value::Object(_)) => HandDescription::from_value(value.clone())
            .map(Some)
            .map_err(|e| e.nested_in(at)),
        Some(_) => Err(WireError::malformed(
            at,
            "must be a hand reference (\"builtin:robotiq-2f-85\", a stored hand's id) or a hand description object",
        )),
    }
}

/// The engine's hand model with its filters, or `None` without `hand.gripper` (then
/// the pose filters are refused: they filter poses, which need a hand).
pub fn gripper(
    request: &SearchRequest,
    model: Option<HandDescription>,
    frame: &Frame,
    task: &TaskLoad,
) -> Result<Option<search::Gripper>, WireError> {
    let f = &request.filters;
    let Some(description) = model else {
        let needs = [
            ("/filters/approach_cone", f.approach_cone.is_some()),
            ("/filters/workspace", f.workspace.is_some()),
            ("/filters/pose_nms", f.pose_nms.is_some()),
        ];
        if let Some((at, _)) = needs.iter().find(|(_, given)| *given) {
            return Err(WireError::invalid(
                *at,
                "filters hand poses, so it needs a hand model: give hand.gripper",
            ));
        }
        return Ok(None);
    };
    let approach_cone = f
        .approach_cone
        .map(|c| {
            let axis = finite_vec3("/filters/approach_cone/axis", &c.axis)?;
            if axis.norm() == 0.0 {
                return Err(WireError::invalid(
                    "/filters/approach_cone/axis",
                    "must not be the zero vector",
                ));
            }
            let half = finite("/filters/approach_cone/half_angle_deg", c.half_angle_deg)?;
            if !(half > 0.0 && half <= 180.0) {
                return Err(WireError::invalid(
                    "/filters/approach_cone/half_angle_deg",
                    format!("must be in (0, 180] degrees, got {half}"),
                ));
            }
            Ok(ApproachCone {
                axis: axis.normalize(),
                half_angle_deg: half,
            })
        })
        .transpose()?;
    let workspace = f
        .workspace
        .map(|b| {
            let lo = finite_vec3("/filters/workspace/min", &b.min)?;
            let hi = finite_vec3("/filters/workspace/max", &b.max)?;
            match (0..3).find(|&k| lo[k] > hi[k]) {
                Some(k) => Err(WireError::invalid(
                    format!("/filters/workspace/min/{k}"),
                    format!("must be <= max[{k}] ({}), got {}", hi[k], lo[k]),
                )),
                None => Ok((lo, hi)),
            }
        })
        .transpose()?;
    // Without a cone, approach along gravity first (from above, as off a table).
    let hint = if task.gravity.norm() > 0.0 {
        task.gravity.normalize()
    } else {
        -Vec3::z()
    };
    let min_pad_overlap = crate::wire::contact::min_pad_overlap(
        "/hand/min_pad_overlap",
        request.hand.min_pad_overlap,
    )?;
    let links = crate::wire::hand::finger_links(&description, "/hand/gripper")?.map(Arc::new);
    Ok(Some(search::Gripper {
        description,
        links,
        jaw: JawOptions {
            min_pad_overlap,
            ..JawOptions::default()
        },
        palm: PalmOptions::default(),
        object_pose: frame.object_pose,
        hint,
        approach_cone,
        workspace,
    }))
}

/// `filters.min_score`, checked.
pub fn min_score(f: &FiltersSpec) -> Result<Option<Real>, WireError> {
    f.min_score
        .map(|m| finite("/filters/min_score", m))
        .transpose()
}

/// `filters.pose_nms`, checked (it needs a hand model: see [`gripper`]).
pub fn pose_nms(f: &FiltersSpec, has_gripper: bool) -> Result<Option<PoseNms>, WireError> {
    if !has_gripper {
        return Ok(None);
    }
    f.pose_nms
        .map(|n| {
            Ok(PoseNms {
                translation: positive("/filters/pose_nms/translation", n.translation)?,
                rotation_deg: positive("/filters/pose_nms/rotation_deg", n.rotation_deg)?,
            })
        })
        .transpose()
}
