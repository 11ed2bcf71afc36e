//! Validating a pose-check request: the request as a whole, the settings every pose
//! shares, and each pose, turned into the object frame the check runs in.

use super::MAX_POSES;
use super::request::{PoseCandidate, PoseEvaluateRequest};
use crate::force::{ContactModel, Real, Vec3};
use crate::hand::description::torsion_gamma;
use crate::hand::{HandDescription, HandKind, Pose};
use crate::object::{HalfSpace, PreparedObject};
use crate::search::TaskLoad;
use crate::search::verify::DEFAULT_CLEARANCE;
use crate::wire::check::isometry_at;
use crate::wire::check::{finite, finite_vec3, positive};
use crate::wire::contact::resolve_model;
use crate::wire::error::{WireError, parse_object};
use crate::wire::quality::QualityPlan;
use crate::wire::search::gripper::Frame;
use crate::wire::search::{DEFAULT_SAFETY, keep_out};

/// Parses a pose-check request and bounds its number of poses.
pub fn parse(bytes: &[u8]) -> Result<PoseEvaluateRequest, WireError> {
    let mut req: PoseEvaluateRequest = parse_object(bytes, "a pose check")?;
    // `{"gripper": <id or description>}`, the search's form, names the hand as the id
    // or the description alone does.
    if let serde_json::Value::Object(fields) = &req.hand
        && fields.len() == 1
        && let Some(hand) = fields.get("gripper")
    {
        req.hand = hand.clone();
    }
    if req.poses.is_empty() {
        return Err(WireError::invalid("/poses", "give at least one pose"));
    }
    if req.poses.len() > MAX_POSES {
        return Err(WireError::too_large(
            "/poses",
            format!("at most {MAX_POSES} poses, got {}", req.poses.len()),
        ));
    }
    // Robust ε costs its samples at every pose: bound the product, not each factor,
    // so that a legal-looking request cannot hold a CPU slot for many seconds.
    if let Some(robust) = &req.quality.robust {
        let work = req.poses.len() as i64 * robust.samples.max(0);
        if work > MAX_ROBUST_EVALUATIONS {
            return Err(WireError::too_large(
                "/quality/robust/samples",
                format!(
                    "{} poses x {} robust samples is {work} evaluations of ε, over the \
                     {MAX_ROBUST_EVALUATIONS} one pose check takes: send fewer poses or \
                     fewer samples",
                    req.poses.len(),
                    robust.samples
                ),
            ));
        }
    }
    Ok(req)
}

/// The most robust ε evaluations (poses × `quality.robust.samples`) one pose check may
/// ask for: about 2 s of one core (0.1 ms each on a 2-core Zen 1).
pub const MAX_ROBUST_EVALUATIONS: i64 = 20_000;

/// What every pose of a request shares, validated.
pub struct Settings {
    /// Friction coefficient: the request's, else the hand's.
    pub mu: Real,
    /// Forces are built for `mu / safety`.
    pub safety: Real,
    /// Point or soft contacts, with the torsion length.
    pub contact: ContactModel,
    /// Pre-grasp clearance a side (m).
    pub clearance: Real,
    /// Half-spaces the hand keeps out of.
    pub keep_out: Vec<HalfSpace>,
    /// How the quality measures are taken.
    pub quality: QualityPlan,
    /// The least share of each jaw pad over the object.
    pub min_pad_overlap: Real,
    /// Whether a soft pad's torsion comes from its patch (no `torsion_gamma` given).
    pub patch_torsion: bool,
}

/// Validates the shared settings of `req` for `hand` on `object` under `task`, in the
/// order the fields are reported.
pub fn settings(
    req: &PoseEvaluateRequest,
    hand: &HandDescription,
    object: &PreparedObject,
    task: &TaskLoad,
) -> Result<Settings, WireError> {
    let mu = positive("/mu", req.mu.unwrap_or(hand.mu))?;
    let safety = positive("/safety", req.safety.unwrap_or(DEFAULT_SAFETY))?;
    let contact = resolve_model(
        "",
        req.contact_model,
        req.torsion_gamma,
        hand.contact_model(),
        hand.contact.patch_radius.map(|a| torsion_gamma(mu, a)),
        "torsion_gamma",
    )?;
    let clearance = finite("/clearance", req.clearance.unwrap_or(DEFAULT_CLEARANCE))?;
    if clearance < 0.0 {
        return Err(WireError::invalid(
            "/clearance",
            "must be 0 or more, metres",
        ));
    }
    let keep_out = keep_out(&req.keep_out, "/keep_out")?;
    let quality = req.quality.plan_on(object, task)?;
    let min_pad_overlap =
        crate::wire::contact::min_pad_overlap("/min_pad_overlap", req.min_pad_overlap)?;
    Ok(Settings {
        mu,
        safety,
        contact,
        clearance,
        keep_out,
        quality,
        min_pad_overlap,
        patch_torsion: req.torsion_gamma.is_none(),
    })
}

/// One pose, validated: the hand's pose and a multi-finger hand's contacts, both in
/// the object frame.
pub struct PoseInput {
    /// The hand's pose in the object frame.
    pub pose: Pose,
    /// A multi-finger hand's contacts (object frame); `None` for a jaw.
    pub contacts: Option<Vec<Vec3>>,
}

/// Validates pose `i` of a request for `hand`, given in `frame`.
pub fn pose(
    i: usize,
    p: &PoseCandidate,
    hand: &HandDescription,
    frame: &Frame,
) -> Result<PoseInput, WireError> {
    let at = format!("/poses/{i}");
    if let Some(id) = &p.frame_id
        && *id != frame.frame_id
    {
        return Err(WireError::invalid(
            format!("{at}/frame_id"),
            if frame.frame_id == crate::wire::search::gripper::OBJECT_FRAME {
                format!(
                    "pose {i} is in frame {id:?} but this check has no object_pose, so its poses are in the object's frame: send the object_pose the search had (frame_id {id:?}) with them"
                )
            } else {
                format!(
                    "pose {i} is in frame {id:?} but this check's object_pose is in {:?}: send the object_pose the search had, or poses in {:?}",
                    frame.frame_id, frame.frame_id
                )
            },
        ));
    }
    let in_frame = isometry_at(&at, &p.position, &p.quaternion)?;
    if let Some(m) = &p.matrix {
        let given = nalgebra::Matrix4::from_fn(|r, c| m[r][c]);
        let gap = (given - in_frame.to_homogeneous()).abs().max();
        if !(gap <= 1e-6) {
            return Err(WireError::invalid(
                format!("{at}/matrix"),
                format!(
                    "disagrees with position and quaternion (by {gap:.3e}): send one pose, or leave matrix out"
                ),
            ));
        }
    }
    let to_object = frame.object_pose.inverse();
    let pose = Pose {
        iso: to_object * in_frame,
    };
    let contacts = match hand.kind {
        HandKind::ParallelJaw => {
            if p.contacts.is_some() {
                return Err(WireError::invalid(
                    format!("{at}/contacts"),
                    "a parallel jaw's contacts are where its pads close: leave contacts out",
                ));
            }
            None
        }
        HandKind::MultiFinger => {
            let Some(given) = &p.contacts else {
                return Err(WireError::invalid(
                    format!("{at}/contacts"),
                    "a multi-finger pose needs its fingertip contacts (planning frame)",
                ));
            };
            let count = hand.finger_count();
            if given.len() < 2 || given.len() > count {
                return Err(WireError::invalid(
                    format!("{at}/contacts"),
                    format!(
                        "give 2..={count} contacts for {}, got {}",
                        hand.name,
                        given.len()
                    ),
                ));
            }
            let mut points = Vec::with_capacity(given.len());
            for (k, c) in given.iter().enumerate() {
                let q = finite_vec3(&format!("{at}/contacts/{k}"), c)?;
                points.push((to_object * nalgebra::Point3::from(q)).coords);
            }
            Some(points)
        }
    };
    Ok(PoseInput { pose, contacts })
}
