//! The search contract: `POST /v1/search` and `graspd search` take a [`SearchRequest`]
//! and answer a [`SearchResponse`].
//!
//! Frame and units: everything is in the object's frame, SI units (m, kg, N, N·m).
//! The response's `wrench` is what the fingers together must supply: `−m g` at the
//! centre of mass plus the task wrench, its moment taken about the object's origin.

use super::check::{finite, finite_vec3, positive};
use super::error::{WireError, parse_json};
use crate::force::{Real, Vec3};
use crate::object::PreparedObject;
use crate::search::{self, HalfSpace, Hand, Outcome, Settings, Strategy, TaskLoad, Weights};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Service-side bounds on a search request.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchLimits {
    /// Most candidates one request may ask for.
    pub max_candidates: usize,
    /// Most results one request may ask for.
    pub max_top_k: usize,
}

impl Default for SearchLimits {
    fn default() -> Self {
        SearchLimits {
            max_candidates: 200_000,
            max_top_k: 100,
        }
    }
}

/// A search request.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SearchRequest {
    /// `builtin:NAME` or a stored object's id.
    pub object: String,
    #[serde(default)]
    pub load: LoadSpec,
    #[serde(default)]
    pub hand: HandSpec,
    #[serde(default)]
    pub search: SearchSpec,
}

/// The load: gravity on the object's mass at its centre of mass, plus a task wrench the
/// fingers must supply (a thrust at a point, a couple).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// m/s²; default `[0, 0, -9.81]`. `[0, 0, 0]` for a task wrench alone.
    #[serde(default = "default_gravity")]
    pub gravity: [Real; 3],
    /// kg; overrides the object's.
    pub mass: Option<Real>,
    /// Centre of mass; overrides the object's.
    pub com: Option<[Real; 3]>,
    #[serde(default)]
    pub force: [Real; 3],
    #[serde(default)]
    pub point: [Real; 3],
    #[serde(default)]
    pub couple: [Real; 3],
}

fn default_gravity() -> [Real; 3] {
    [0.0, 0.0, -9.81]
}

impl Default for LoadSpec {
    fn default() -> Self {
        LoadSpec {
            gravity: default_gravity(),
            mass: None,
            com: None,
            force: [0.0; 3],
            point: [0.0; 3],
            couple: [0.0; 3],
        }
    }
}

/// A finger count, or a range of them.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum Fingers {
    Count(i64),
    Range { min: i64, max: i64 },
}

/// A keep-out half-space: `normal` points out of the forbidden region.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HalfSpaceSpec {
    pub point: [Real; 3],
    pub normal: [Real; 3],
}

/// The hand.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HandSpec {
    #[serde(default = "default_fingers")]
    pub fingers: Fingers,
    /// Real friction coefficient of the pads; default 0.5.
    #[serde(default = "default_mu")]
    pub mu: Real,
    /// Forces are built for `mu / safety`; default 1.5 (see [`DEFAULT_SAFETY`]).
    pub safety: Option<Real>,
    /// The friction coefficient the forces are built for, instead of `safety`
    /// (`safety = mu / design_mu`).
    pub design_mu: Option<Real>,
    pub max_finger_force: Option<Real>,
    #[serde(default)]
    pub min_spacing: Real,
    pub max_span: Option<Real>,
    #[serde(default)]
    pub keep_out: Vec<HalfSpaceSpec>,
}

fn default_fingers() -> Fingers {
    Fingers::Count(3)
}
fn default_mu() -> Real {
    0.5
}

/// The search's default safety factor. Kumar & Waldron build the forces so that the
/// tightest finger sits exactly at the design mu on its *postulated* normal; on a real
/// mesh the true normal differs, so with a factor of 1 almost every grasp but the
/// perfectly symmetric ones slips. 1.5 tolerates about 10° of misalignment at mu 0.5.
pub const DEFAULT_SAFETY: Real = 1.5;

fn one() -> Real {
    1.0
}

impl Default for HandSpec {
    fn default() -> Self {
        HandSpec {
            fingers: default_fingers(),
            mu: default_mu(),
            safety: None,
            design_mu: None,
            max_finger_force: None,
            min_spacing: 0.0,
            max_span: None,
            keep_out: Vec::new(),
        }
    }
}

/// Weights of the combined score; each >= 0, not all 0.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct WeightsSpec {
    #[serde(default = "one")]
    pub friction: Real,
    #[serde(default = "one")]
    pub symmetry: Real,
    #[serde(default = "one")]
    pub force: Real,
    #[serde(default = "one")]
    pub alignment: Real,
}

impl Default for WeightsSpec {
    fn default() -> Self {
        WeightsSpec {
            friction: 1.0,
            symmetry: 1.0,
            force: 1.0,
            alignment: 1.0,
        }
    }
}

/// Search settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SearchSpec {
    #[serde(default = "default_candidates")]
    pub candidates: i64,
    #[serde(default = "default_seed")]
    pub seed: u64,
    #[serde(default = "default_top_k")]
    pub top_k: i64,
    #[serde(default = "default_strategy")]
    pub strategy: String,
    #[serde(default)]
    pub weights: WeightsSpec,
    /// Near-duplicate distance, metres; default 10% of the object's bounding radius.
    pub diversity: Option<Real>,
    #[serde(default = "yes")]
    pub refine: bool,
    /// Solve the SOCP optimum for the returned grasps (default true).
    #[serde(default = "yes")]
    pub optimal: bool,
}

fn default_candidates() -> i64 {
    10_000
}
fn default_seed() -> u64 {
    1
}
fn default_top_k() -> i64 {
    10
}
fn default_strategy() -> String {
    "mixed".into()
}
fn yes() -> bool {
    true
}

impl Default for SearchSpec {
    fn default() -> Self {
        SearchSpec {
            candidates: default_candidates(),
            seed: default_seed(),
            top_k: default_top_k(),
            strategy: default_strategy(),
            weights: WeightsSpec::default(),
            diversity: None,
            refine: true,
            optimal: true,
        }
    }
}

/// Parses a search request; a JSON or type error names the field.
pub fn parse_request(bytes: &[u8]) -> Result<SearchRequest, WireError> {
    parse_json(bytes)
}

/// The engine's inputs for one request on one object.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub task: TaskLoad,
    pub hand: Hand,
    pub settings: Settings,
}

impl SearchRequest {
    /// Validates the request against `object` and `limits` and builds the engine's inputs.
    pub fn prepare(
        &self,
        object: &PreparedObject,
        limits: &SearchLimits,
    ) -> Result<Prepared, WireError> {
        Ok(Prepared {
            task: self.task_load(object)?,
            hand: self.hand()?,
            settings: self.settings(limits)?,
        })
    }

    fn task_load(&self, object: &PreparedObject) -> Result<TaskLoad, WireError> {
        let l = &self.load;
        let gravity = finite_vec3("/load/gravity", &l.gravity)?;
        let force = finite_vec3("/load/force", &l.force)?;
        let point = finite_vec3("/load/point", &l.point)?;
        let couple = finite_vec3("/load/couple", &l.couple)?;
        let (mass, com) = if gravity == Vec3::zeros() {
            (0.0, Vec3::zeros())
        } else {
            let mass = match l.mass {
                Some(m) => positive("/load/mass", m)?,
                None => object.mass.ok_or_else(|| {
                    WireError::invalid(
                        "/load/mass",
                        "the object has no mass and gravity is not zero: give load.mass in kg, \
                         or set load.gravity to [0, 0, 0] for a task wrench alone",
                    )
                })?,
            };
            let com = match &l.com {
                Some(c) => finite_vec3("/load/com", c)?,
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

    fn hand(&self) -> Result<Hand, WireError> {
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
        let (fingers_min, fingers_max) = match h.fingers {
            Fingers::Count(n) => range(n, n)?,
            Fingers::Range { min, max } => range(min, max)?,
        };
        let mu = positive("/hand/mu", h.mu)?;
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
        let max_finger_force = h
            .max_finger_force
            .map(|f| positive("/hand/max_finger_force", f))
            .transpose()?;
        let min_spacing = finite("/hand/min_spacing", h.min_spacing)?;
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
        let mut keep_out = Vec::with_capacity(h.keep_out.len());
        for (i, k) in h.keep_out.iter().enumerate() {
            let point = finite_vec3(&format!("/hand/keep_out/{i}/point"), &k.point)?;
            let normal = finite_vec3(&format!("/hand/keep_out/{i}/normal"), &k.normal)?;
            let len = normal.norm();
            if len == 0.0 {
                return Err(WireError::invalid(
                    format!("/hand/keep_out/{i}/normal"),
                    "must not be zero",
                ));
            }
            keep_out.push(HalfSpace {
                point,
                normal: normal / len,
            });
        }
        Ok(Hand {
            fingers_min,
            fingers_max,
            mu,
            safety,
            max_finger_force,
            min_spacing,
            max_span,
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
        let strategy = match s.strategy.as_str() {
            "mixed" => Strategy::Mixed,
            "uniform" => Strategy::Uniform,
            "antipodal" => Strategy::Antipodal,
            "axis" => Strategy::Axis,
            other => {
                return Err(WireError::invalid(
                    "/search/strategy",
                    format!(
                        "unknown strategy {other:?}; use \"mixed\", \"uniform\", \"antipodal\" or \"axis\""
                    ),
                ));
            }
        };
        let w = &s.weights;
        let weights = Weights {
            friction: w.friction,
            symmetry: w.symmetry,
            force: w.force,
            alignment: w.alignment,
        };
        for (name, v) in [
            ("friction", w.friction),
            ("symmetry", w.symmetry),
            ("force", w.force),
            ("alignment", w.alignment),
        ] {
            if !(finite(&format!("/search/weights/{name}"), v)? >= 0.0) {
                return Err(WireError::invalid(
                    format!("/search/weights/{name}"),
                    "must be 0 or more",
                ));
            }
        }
        if w.friction + w.symmetry + w.force + w.alignment <= 0.0 {
            return Err(WireError::invalid(
                "/search/weights",
                "at least one weight must be greater than 0",
            ));
        }
        let diversity = s
            .diversity
            .map(|d| positive("/search/diversity", d))
            .transpose()?;
        Ok(Settings {
            candidates: s.candidates as usize,
            seed: s.seed,
            top_k: s.top_k as usize,
            strategy,
            weights,
            diversity,
            refine: s.refine,
            optimal: s.optimal,
        })
    }
}

/// Looks an object up by the request's `object` string; a missing one is
/// `WireError::not_found` at `/object`.
pub type Resolver<'a> = dyn Fn(&str) -> Result<Arc<PreparedObject>, WireError> + 'a;

/// Parses, validates, searches and answers one request.
pub fn run(
    bytes: &[u8],
    resolve: &Resolver<'_>,
    limits: &SearchLimits,
) -> Result<SearchResponse, WireError> {
    let request = parse_request(bytes)?;
    let object = resolve(&request.object)?;
    let prepared = request.prepare(&object, limits)?;
    let load = prepared.task.supplied();
    let problem = search::Problem {
        object: &object,
        load,
        hand: &prepared.hand,
        settings: &prepared.settings,
    };
    let outcome = search::run(&problem).map_err(|e| WireError::invalid("/load", e.to_string()))?;
    Ok(super::search_response::respond(
        &object, &prepared, &outcome,
    ))
}

pub use super::search_response::SearchResponse;

/// Re-exported for callers that hold an [`Outcome`] already.
pub fn respond(object: &PreparedObject, prepared: &Prepared, outcome: &Outcome) -> SearchResponse {
    super::search_response::respond(object, prepared, outcome)
}
