//! Validating a pose-check request and checking each pose.

use super::MAX_POSES;
use super::request::{PoseCandidate, PoseEvaluateRequest};
use super::response::{PoseContactOut, PoseEvaluateResponse, PoseResult, PoseStatus, WrenchOut};
use crate::force::{self, Contact, Interaction, Load, Method, Options, Real, Status};
use crate::force::{ContactModel, friction};
use crate::hand::close::{CloseFailure, close_jaw};
use crate::hand::collision::{Part, Rejection};
use crate::hand::description::torsion_gamma;
use crate::hand::effort::contact_efforts;
use crate::hand::palm::palm_at;
use crate::hand::{HandDescription, HandKind, Pose};
use crate::object::{HalfSpace, PreparedObject, SurfacePoint};
use crate::search::constraints::balances_only;
use crate::search::load::Stability;
use crate::search::score::com_above_line;
use crate::wire::check::{array, finite, finite_vec3, positive};
use crate::wire::contact::resolve_model;
use crate::wire::error::{WireError, parse_json};
use crate::wire::lookup::{self, Catalog, Failure};
use crate::wire::quality::{QualityPlan, projector};
use crate::wire::search::gripper::{Frame, frame, isometry_at, resolve};
use crate::wire::search::{DEFAULT_SAFETY, Form, keep_out, task_load};
use std::collections::BTreeMap;

/// Default pre-grasp clearance a side (m), as the search's jaw planning uses.
const DEFAULT_CLEARANCE: Real = crate::search::gripper::JAW_CLEARANCE;
/// Pads touch and conform to the object: only interpenetration deeper than this counts (m).
const PAD_GAP: Real = crate::hand::collision::PAD_COMPLIANCE;

/// What every pose of one request shares.
struct Checker<'a> {
    object: &'a PreparedObject,
    hand: &'a HandDescription,
    frame: &'a Frame,
    load: Load,
    mu: Real,
    contact: ContactModel,
    stability: Option<Stability>,
    options: Options,
    keep_out: &'a [HalfSpace],
    clearance: Real,
    quality: QualityPlan,
}

/// Parses, validates and checks every pose of one request.
pub fn run<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
) -> Result<PoseEvaluateResponse, Failure<C::Error>> {
    run_as(bytes, catalog, Form::Json).map(|(response, _)| response)
}

/// [`run`], with the scene of the answer when `form` asks for it.
pub fn run_as<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    form: Form,
) -> Result<(PoseEvaluateResponse, Option<Vec<u8>>), Failure<C::Error>> {
    let req: PoseEvaluateRequest = parse_json(bytes)?;
    if req.poses.is_empty() {
        return Err(WireError::invalid("/poses", "give at least one pose").into());
    }
    if req.poses.len() > MAX_POSES {
        return Err(WireError::too_large(
            "/poses",
            format!("at most {MAX_POSES} poses, got {}", req.poses.len()),
        )
        .into());
    }
    let frame = frame(req.object_pose.as_ref())?;
    let named = match &req.hand {
        serde_json::Value::String(reference) => Some(lookup::hand(catalog, reference, "/hand")?),
        _ => None,
    };
    let hand = resolve(Some(&req.hand), named, "/hand")?
        .ok_or_else(|| WireError::invalid("/hand", "a hand is required"))?;
    let object = lookup::object(catalog, &req.object, "/object")?;
    let task = task_load(&req.load, &object)?;
    let load = task.supplied();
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
        return Err(WireError::invalid("/clearance", "must be 0 or more, metres").into());
    }
    let keep_out = keep_out(&req.keep_out, "/keep_out")?;
    let quality = req.quality.plan_on(&object, &task)?;
    let checker = Checker {
        object: &object,
        hand: &hand,
        frame: &frame,
        load,
        mu,
        contact,
        stability: task.stability(),
        options: Options {
            method: Method::I,
            interaction: Interaction::Combinatorial,
            safety,
        },
        keep_out: &keep_out,
        clearance,
        quality,
    };
    let mut results = Vec::with_capacity(req.poses.len());
    for (i, p) in req.poses.iter().enumerate() {
        results.push(checker.check(i, p)?);
    }
    let mut counts = BTreeMap::new();
    for r in &results {
        *counts.entry(r.status).or_insert(0) += 1;
    }
    let response = PoseEvaluateResponse {
        object: object.id.clone(),
        hand: hand.name.clone(),
        pose_frame: crate::wire::search::response::pose_frame_out(&frame),
        quality: checker.quality.conventions(),
        wrench: WrenchOut {
            force: array(&load.force),
            moment: array(&load.couple),
        },
        results,
        counts,
    };
    let scene = match form {
        Form::Json => None,
        Form::Glb => Some(
            crate::wire::scene::poses_scene(&req, &response, &object, &hand, &frame.object_pose)
                .map_err(|e| Failure::Internal(format!("writing the scene: {e}")))?,
        ),
    };
    Ok((response, scene))
}

impl Checker<'_> {
    /// The verdict on pose `i`; `Err` only for a malformed pose.
    fn check(&self, i: usize, p: &PoseCandidate) -> Result<PoseResult, WireError> {
        let at = format!("/poses/{i}");
        let in_frame = isometry_at(&at, &p.position, &p.quaternion)?;
        let pose = Pose {
            iso: self.frame.object_pose.inverse() * in_frame,
        };
        let found = match self.hand.kind {
            HandKind::ParallelJaw => {
                if p.contacts.is_some() {
                    return Err(WireError::invalid(
                        format!("{at}/contacts"),
                        "a parallel jaw's contacts are where its pads close: leave contacts out",
                    ));
                }
                self.close(&pose)
            }
            HandKind::MultiFinger => self.reach(&at, p, &pose)?,
        };
        let (contacts, width, fingers) = match found {
            Ok(found) => found,
            Err((status, reason)) => return Ok(verdict(i, status, reason, None, &[])),
        };
        Ok(self.forces(i, &contacts, width, &fingers))
    }

    /// The jaw's contacts at `pose`, or the refusal.
    fn close(&self, pose: &Pose) -> Found {
        match close_jaw(
            self.hand,
            self.object,
            pose,
            self.clearance,
            PAD_GAP,
            self.keep_out,
        ) {
            Ok(c) => Ok((c.contacts.to_vec(), c.width, vec![0, 1])),
            Err(CloseFailure::NoContact(f)) => Err((
                PoseStatus::Infeasible,
                format!("finger {f} closes on nothing: the object is not between the pads"),
            )),
            Err(CloseFailure::OnCrease(f)) => Err((
                PoseStatus::Infeasible,
                format!("finger {f} meets the object on a crease edge, where no normal is defined"),
            )),
            Err(CloseFailure::Pose(r)) => Err(self.refusal(&r)),
        }
    }

    /// The multi-finger contacts of `p`, projected, with their fingers, or the refusal.
    fn reach(&self, at: &str, p: &PoseCandidate, pose: &Pose) -> Result<Found, WireError> {
        let Some(given) = &p.contacts else {
            return Err(WireError::invalid(
                format!("{at}/contacts"),
                "a multi-finger pose needs its fingertip contacts (planning frame)",
            ));
        };
        let count = self.hand.finger_count();
        if given.len() < 2 || given.len() > count {
            return Err(WireError::invalid(
                format!("{at}/contacts"),
                format!(
                    "give 2..={count} contacts for {}, got {}",
                    self.hand.name,
                    given.len()
                ),
            ));
        }
        let to_object = self.frame.object_pose.inverse();
        let mut contacts: Vec<SurfacePoint> = Vec::with_capacity(given.len());
        for (k, c) in given.iter().enumerate() {
            let q = finite_vec3(&format!("{at}/contacts/{k}"), c)?;
            contacts.push(
                self.object
                    .project(&(to_object * nalgebra::Point3::from(q)).coords),
            );
        }
        if let Some(k) = contacts.iter().position(|c| self.object.on_crease(c)) {
            return Ok(Err((
                PoseStatus::Infeasible,
                format!(
                    "contact {k} lies on a crease edge of the object, where no normal is defined"
                ),
            )));
        }
        Ok(
            match palm_at(self.hand, self.object, &contacts, pose, self.keep_out) {
                Ok(g) => {
                    let mut fingers = vec![0; contacts.len()];
                    for t in &g.targets {
                        fingers[t.contact] = t.finger;
                    }
                    Ok((contacts, g.span, fingers))
                }
                Err(r) => Err(self.refusal(&r)),
            },
        )
    }

    /// Status and reason of a pose refusal.
    fn refusal(&self, r: &Rejection) -> (PoseStatus, String) {
        let part = |p: &Part| match p {
            Part::Palm => "the palm".to_owned(),
            Part::Finger(f) => format!("finger {f}"),
        };
        let h = self.hand;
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
            Rejection::Collision { part: p } => {
                (PoseStatus::Collision, format!("{} intersects the object", part(p)))
            }
            Rejection::KeepOut { part: p, plane } => (
                PoseStatus::Collision,
                format!("{} enters keep_out {plane}", part(p)),
            ),
            Rejection::Workspace | Rejection::Fingers { .. } => (
                PoseStatus::Reach,
                "some contact lies outside every free fingertip's workspace (or its pad would pull)"
                    .to_owned(),
            ),
            Rejection::ForceLimit { finger, force } => (
                PoseStatus::ForceLimit,
                format!("finger {finger} needs {force:.3} N against max_force {:.3} N", h.max_force),
            ),
            Rejection::Approach | Rejection::Degenerate => {
                (PoseStatus::Infeasible, "the pose defines no grasp".to_owned())
            }
        }
    }

    /// Runs the force core on the contacts and gives the verdict.
    fn forces(
        &self,
        i: usize,
        contacts: &[SurfacePoint],
        width: Real,
        fingers: &[usize],
    ) -> PoseResult {
        let input: Vec<Contact> = contacts
            .iter()
            .map(|c| c.contact(self.mu, self.contact))
            .collect();
        let com_above = match (contacts, &self.stability) {
            ([a, b], Some(s)) => com_above_line(&a.position, &b.position, s),
            _ => None,
        };
        let e = force::evaluate(&input, &self.load, &self.options);
        let per_contact = contact_efforts(&e);
        let efforts = match self.hand.kind {
            HandKind::ParallelJaw => per_contact.clone(),
            HandKind::MultiFinger => {
                let mut out = vec![0.0; self.hand.finger_count()];
                for (c, &f) in fingers.iter().enumerate() {
                    if let (Some(slot), Some(v)) = (out.get_mut(f), per_contact.get(c)) {
                        *slot = *v;
                    }
                }
                out
            }
        };
        let rotation = self.frame.object_pose.rotation;
        let out: Vec<PoseContactOut> = contacts
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let finger = e.fingers().get(k);
                PoseContactOut {
                    finger: fingers[k],
                    position: array(
                        &(self.frame.object_pose * nalgebra::Point3::from(c.position)).coords,
                    ),
                    normal: array(&(rotation * c.normal)),
                    force: finger.map(|f| array(&(rotation * f.force))),
                    tan_phi_actual: finger.and_then(|f| f.tan_phi_actual),
                    torsion: finger.map(|f| f.torsion),
                    friction_use: finger.and_then(|f| {
                        friction::grip(
                            f.tan_phi_actual,
                            f.normal_force,
                            f.torsion,
                            self.mu,
                            self.contact.gamma(),
                        )
                        .usage
                    }),
                }
            })
            .collect();
        let (status, reason) = if e.status != Status::Ok {
            (
                PoseStatus::Infeasible,
                e.reason
                    .unwrap_or("the force problem has no solution")
                    .to_owned(),
            )
        } else if let Some((k, f)) = e
            .fingers()
            .iter()
            .enumerate()
            .find(|(_, f)| f.slips != Some(false))
        {
            let t = f.tan_phi_actual.unwrap_or(Real::INFINITY);
            (
                PoseStatus::Slips,
                match (t.is_finite(), f.torsion == 0.0) {
                    (true, true) => format!(
                        "finger {} needs mu {t:.4} on the true normal, has {:.4}",
                        fingers[k], self.mu
                    ),
                    (true, false) => format!(
                        "finger {} needs more than its friction limit on the true normal \
                         (tan phi {t:.4} at mu {:.4} with a torsion of {:.6} N·m)",
                        fingers[k], self.mu, f.torsion
                    ),
                    (false, _) => format!("finger {} would pull on the surface", fingers[k]),
                },
            )
        } else if e.max_finger_force > self.hand.max_force {
            (
                PoseStatus::ForceLimit,
                format!(
                    "a finger needs {:.3} N against max_force {:.3} N",
                    e.max_finger_force, self.hand.max_force
                ),
            )
        } else if balances_only(&self.contact, com_above) {
            (
                PoseStatus::Unstable,
                format!(
                    "the centre of mass sits {:.6} m above the line between the two point \
                     contacts: the grasp only balances (use soft pads: contact_model \"soft\")",
                    com_above.unwrap_or(0.0)
                ),
            )
        } else {
            (PoseStatus::Ok, String::new())
        };
        let mut r = verdict(i, status, reason, Some(width), &out);
        r.com_above_contact_line = com_above;
        r.quality = Some(self.quality.measure(&input, &projector(self.object)));
        r.efforts = efforts;
        r.max_finger_force = Some(e.max_finger_force).filter(|v| v.is_finite());
        r
    }
}

/// Contacts, width and each contact's finger; or a status and reason.
type Found = Result<(Vec<SurfacePoint>, Real, Vec<usize>), (PoseStatus, String)>;

fn verdict(
    index: usize,
    status: PoseStatus,
    reason: String,
    width: Option<Real>,
    contacts: &[PoseContactOut],
) -> PoseResult {
    PoseResult {
        index,
        status,
        reason: (status != PoseStatus::Ok).then_some(reason),
        width: width.filter(|w| w.is_finite()),
        contacts: contacts.to_vec(),
        efforts: Vec::new(),
        max_finger_force: None,
        com_above_contact_line: None,
        quality: None,
    }
}
