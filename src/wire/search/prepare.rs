//! Validating a search request into the engine's inputs; every error names its field.

use super::SearchLimits;
use super::request::{DEFAULT_SAFETY, Fingers, HalfSpaceSpec, LoadSpec, SearchRequest};
use crate::force::ContactModel;
use crate::force::Vec3;
use crate::hand::HandDescription;
use crate::object::PreparedObject;
use crate::search::{self, HalfSpace, Hand, Settings, TaskLoad};
use crate::wire::check::{finite, finite_vec3, positive};
use crate::wire::contact::resolve_model;
use crate::wire::error::{WireError, parse_object};
use crate::wire::plausible;
use crate::wire::quality::QualityPlan;

/// Parses a search request; a JSON or type error names the field. A `hand` that is a
/// hand description itself (it has a `type` and no `gripper`) is read as
/// `{"gripper": <description>}`, so every form a pose check takes works here too.
pub fn parse_request(bytes: &[u8]) -> Result<SearchRequest, WireError> {
    // A description always has a "type": without one anywhere, nothing to look at. A
    // body that is not JSON is left to the typed read, whose error names the place.
    let described = bytes
        .windows(6)
        .any(|w| w == b"\"type\"")
        .then(|| parse_object::<serde_json::Value>(bytes, "a search request").ok())
        .flatten()
        .filter(|v| {
            v.get("hand")
                .is_some_and(|h| h.get("type").is_some() && h.get("gripper").is_none())
        });
    let Some(mut value) = described else {
        return parse_object(bytes, "a search request");
    };
    let hand = value["hand"].take();
    value["hand"] = serde_json::json!({ "gripper": hand });
    serde_path_to_error::deserialize(value).map_err(|e| {
        WireError::malformed(
            crate::wire::error::pointer_of(e.path()),
            e.into_inner().to_string(),
        )
    })
}

/// The engine's inputs for one request on one object.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub task: TaskLoad,
    pub hand: Hand,
    pub settings: Settings,
    /// The hand model and the pose filters, when the request names a gripper.
    pub gripper: Option<search::Gripper>,
    /// The frame every hand pose is answered in.
    pub frame: super::gripper::Frame,
    /// How the quality measures are taken.
    pub quality: QualityPlan,
    /// What looks like a mistake of units (`crate::wire::plausible`).
    pub warnings: Vec<crate::wire::plausible::Warning>,
}

impl SearchRequest {
    /// Validates the request against `object` and `limits` and builds the engine's
    /// inputs; `named_hand` is the hand a `hand.gripper` reference names, looked up.
    pub fn prepare(
        &self,
        object: &PreparedObject,
        limits: &SearchLimits,
        named_hand: Option<HandDescription>,
    ) -> Result<Prepared, WireError> {
        let frame = super::gripper::frame(self.object_pose.as_ref())?;
        let model =
            super::gripper::resolve(self.hand.gripper.as_ref(), named_hand, "/hand/gripper")?;
        let task = self.task_load(object)?;
        let hand = self.hand(model.as_ref())?;
        let warnings = self.warnings(model.as_ref(), &hand);
        let mut settings = self.settings(limits)?;
        let gripper = super::gripper::gripper(self, model, &frame, &task)?;
        settings.min_score = super::gripper::min_score(&self.filters)?;
        settings.pose_nms = super::gripper::pose_nms(&self.filters, gripper.is_some())?;
        let quality = self.quality.plan_on(object, &task)?;
        Ok(Prepared {
            task,
            hand,
            settings,
            gripper,
            frame,
            quality,
            warnings,
        })
    }

    /// The doubts about the hand model's lengths and a given mass against its forces.
    fn warnings(&self, model: Option<&HandDescription>, hand: &Hand) -> Vec<plausible::Warning> {
        let mut out = model.map_or_else(Vec::new, |m| plausible::hand_lengths(m, "/hand/gripper"));
        if let Some(max) = hand.max_finger_force {
            out.extend(plausible::load_mass(
                &self.load,
                hand.fingers_max,
                hand.mu,
                max,
            ));
        }
        out
    }

    fn task_load(&self, object: &PreparedObject) -> Result<TaskLoad, WireError> {
        task_load(&self.load, object)
    }

    /// The hand's limits; with a hand model its values are the defaults, and limits
    /// the request gives may only tighten its force limit.
    fn hand(&self, model: Option<&HandDescription>) -> Result<Hand, WireError> {
        let h = &self.hand;
        let range = |min: i64, max: i64| -> Result<(usize, usize), WireError> {
            let ok = |v: i64| {
                (search::params::MIN_FINGERS as i64..=search::params::MAX_FINGERS as i64)
                    .contains(&v)
            };
            if !ok(min) || !ok(max) {
                return Err(WireError::invalid(
                    "/hand/fingers",
                    format!("finger counts must be within 2..=10, got {min}..={max}"),
                ));
            }
            if min > max {
                return Err(WireError::invalid(
                    "/hand/fingers",
                    format!("min {min} is greater than max {max}"),
                ));
            }
            Ok((min as usize, max as usize))
        };
        let model_fingers = model.map(|m| m.finger_count() as i64);
        let fingers = h.fingers.unwrap_or(match model_fingers {
            Some(n) => Fingers::Count(n),
            None => super::request::DEFAULT_FINGERS,
        });
        let (fingers_min, fingers_max) = match fingers {
            Fingers::Count(n) => range(n, n)?,
            Fingers::Range { min, max } => range(min, max)?,
        };
        if let (Some(m), Some(n)) = (model, model_fingers) {
            let jaw = m.kind == crate::hand::HandKind::ParallelJaw;
            if (jaw && (fingers_min, fingers_max) != (2, 2)) || fingers_max as i64 > n {
                return Err(WireError::invalid(
                    "/hand/fingers",
                    format!(
                        "the hand model {:?} has {n} fingers{}, so it cannot make {fingers_min}..={fingers_max}-contact grasps",
                        m.name,
                        if jaw {
                            " (a parallel jaw: exactly 2 contacts)"
                        } else {
                            ""
                        }
                    ),
                ));
            }
        }
        let mu = positive(
            "/hand/mu",
            h.mu.or(model.map(|m| m.mu))
                .unwrap_or(super::request::DEFAULT_MU),
        )?;
        let safety = match (h.safety, h.design_mu) {
            (Some(_), Some(_)) => {
                return Err(WireError::invalid(
                    "/hand/design_mu",
                    "give hand.safety or hand.design_mu, not both (safety = mu / design_mu)",
                ));
            }
            (Some(s), None) => positive("/hand/safety", s)?,
            (None, Some(d)) => mu / positive("/hand/design_mu", d)?,
            (None, None) => DEFAULT_SAFETY,
        };
        let asked = h
            .max_finger_force
            .map(|f| positive("/hand/max_finger_force", f))
            .transpose()?;
        let max_finger_force = match (asked, model.map(|m| m.max_force)) {
            (Some(a), Some(m)) => Some(a.min(m)),
            (a, m) => Some(a.or(m).unwrap_or(super::request::DEFAULT_MAX_FINGER_FORCE)),
        };
        let min_spacing = match (h.min_spacing, model) {
            (Some(s), _) => finite("/hand/min_spacing", s)?,
            (None, Some(m)) if m.kind == crate::hand::HandKind::ParallelJaw => 0.0,
            (None, Some(m)) => m.finger_width,
            (None, None) => super::request::DEFAULT_MIN_SPACING,
        };
        let contact = resolve_model(
            "/hand",
            h.contact_model,
            h.torsion_gamma,
            model.map_or(ContactModel::Point, |m| m.contact_model()),
            model.and_then(|m| {
                m.contact
                    .patch_radius
                    .map(|a| crate::hand::description::torsion_gamma(mu, a))
            }),
            "torsion_gamma",
        )?;
        if min_spacing < 0.0 {
            return Err(WireError::invalid(
                "/hand/min_spacing",
                "must be 0 or more, metres",
            ));
        }
        let max_span = h
            .max_span
            .map(|s| positive("/hand/max_span", s))
            .transpose()?;
        let keep_out = keep_out(&h.keep_out, "/hand/keep_out")?;
        Ok(Hand {
            fingers_min,
            fingers_max,
            mu,
            contact,
            patch_torsion: h.torsion_gamma.is_none(),
            safety,
            max_finger_force,
            min_spacing,
            max_span,
            aperture: model.map(|m| (m.min_aperture, m.max_aperture)),
            keep_out,
        })
    }

    fn settings(&self, limits: &SearchLimits) -> Result<Settings, WireError> {
        let s = &self.search;
        if s.candidates < 1 {
            return Err(WireError::invalid(
                "/search/candidates",
                format!("must be at least 1, got {}", s.candidates),
            ));
        }
        if s.candidates as u64 > limits.max_candidates as u64 {
            return Err(WireError::too_large(
                "/search/candidates",
                format!(
                    "{} is over this server's limit of {}",
                    s.candidates, limits.max_candidates
                ),
            ));
        }
        if s.top_k < 1 || s.top_k as u64 > limits.max_top_k as u64 {
            return Err(WireError::invalid(
                "/search/top_k",
                format!("must be within 1..={}, got {}", limits.max_top_k, s.top_k),
            ));
        }
        let w = &s.weights;
        for (name, v) in [
            ("friction", w.friction),
            ("symmetry", w.symmetry),
            ("force", w.force),
            ("alignment", w.alignment),
            ("quality", w.quality),
            ("stability", w.stability),
            ("robustness", w.robustness),
        ] {
            if finite(&format!("/search/weights/{name}"), v)? < 0.0 {
                return Err(WireError::invalid(
                    format!("/search/weights/{name}"),
                    "must be 0 or more",
                ));
            }
        }
        if w.friction + w.symmetry + w.force + w.alignment + w.quality + w.stability <= 0.0 {
            return Err(WireError::invalid(
                "/search/weights",
                "at least one weight must be greater than 0",
            ));
        }
        let diversity = s
            .diversity
            .map(|d| positive("/search/diversity", d))
            .transpose()?;
        let noise = &s.pose_noise;
        let at = |f: &str| format!("/search/pose_noise/{f}");
        for (field, v) in [
            ("position", noise.position),
            ("rotation_deg", noise.rotation_deg),
        ] {
            if finite(&at(field), v)? < 0.0 {
                return Err(WireError::invalid(at(field), "must be 0 or more"));
            }
        }
        if !(1..=MAX_POSE_SAMPLES).contains(&noise.samples) {
            return Err(WireError::invalid(
                at("samples"),
                format!(
                    "must be within 1..={MAX_POSE_SAMPLES}, got {}",
                    noise.samples
                ),
            ));
        }
        let robustness = s.robustness.then_some(search::PoseNoise {
            position: noise.position,
            rotation_deg: noise.rotation_deg,
            samples: noise.samples as usize,
        });
        Ok(Settings {
            candidates: s.candidates as usize,
            seed: s.seed,
            top_k: s.top_k as usize,
            strategy: s.strategy,
            objective: s.objective,
            weights: s.weights,
            diversity,
            refine: s.refine,
            optimal: s.optimal,
            min_score: None,
            pose_nms: None,
            robustness,
            contacts_on: s.contacts_on,
        })
    }
}

/// The most perturbed poses `search.pose_noise.samples` may ask for a grasp: each is a
/// pose check.
pub const MAX_POSE_SAMPLES: i64 = 256;

/// The load of `l` on `object`: gravity on its mass at its centre of mass (either may
/// be overridden) plus the task wrench; every error names its field under `/load`.
pub(crate) fn task_load(l: &LoadSpec, object: &PreparedObject) -> Result<TaskLoad, WireError> {
    let gravity = finite_vec3("/load/gravity", &l.gravity)?;
    let force = finite_vec3("/load/force", &l.force)?;
    let point = finite_vec3("/load/point", &l.point)?;
    let couple = finite_vec3("/load/couple", &l.couple)?;
    // A mass or centre of mass given is checked even where zero gravity leaves it unused.
    let given_mass = l.mass.map(|m| positive("/load/mass", m)).transpose()?;
    let given_com = l.com.map(|c| finite_vec3("/load/com", &c)).transpose()?;
    let (mass, com) = if gravity == Vec3::zeros() {
        (0.0, Vec3::zeros())
    } else {
        let mass = match given_mass {
            Some(m) => m,
            None => object.mass.ok_or_else(|| {
                WireError::invalid(
                    "/load/mass",
                    "the object has no mass and gravity is not zero: give load.mass in kg, \
                     or set load.gravity to [0, 0, 0] for a task wrench alone",
                )
            })?,
        };
        let com = match given_com {
            Some(c) => c,
            None => object.com.ok_or_else(|| {
                WireError::invalid(
                    "/load/com",
                    "the object's centre of mass is unknown (an open mesh has no volume): \
                     give load.com in the object frame",
                )
            })?,
        };
        (mass, com)
    };
    let task = TaskLoad {
        gravity,
        mass,
        com,
        force,
        point,
        couple,
    };
    if task.supplied().force.norm() == 0.0 {
        return Err(WireError::invalid(
            "/load",
            search::SearchError::NoLoadForce.to_string(),
        ));
    }
    Ok(task)
}

/// Keep-out half-spaces, their normals made unit; errors name `{at}/{i}/...`.
pub(crate) fn keep_out(specs: &[HalfSpaceSpec], at: &str) -> Result<Vec<HalfSpace>, WireError> {
    let mut keep_out = Vec::with_capacity(specs.len());
    for (i, k) in specs.iter().enumerate() {
        let point = finite_vec3(&format!("{at}/{i}/point"), &k.point)?;
        let normal = finite_vec3(&format!("{at}/{i}/normal"), &k.normal)?;
        let len = normal.norm();
        if len == 0.0 {
            return Err(WireError::invalid(
                format!("{at}/{i}/normal"),
                "must not be zero",
            ));
        }
        keep_out.push(HalfSpace {
            point,
            normal: normal / len,
        });
    }
    Ok(keep_out)
}
