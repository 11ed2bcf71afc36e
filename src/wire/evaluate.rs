//! The `evaluate` contract (issue 2): the JSON request and response of
//! `graspd evaluate FILE` and `POST /v1/evaluate`.
//!
//! Malformed requests (not JSON, wrong types, wrong-length vectors, missing fields)
//! and invalid ones (mu <= 0, 1 contact, safety <= 0, an unknown method) are
//! [`WireError`]s naming the offending field by JSON pointer, e.g. `/contacts/2/mu`.
//! A request that parses but has no solution (zero load force, collinear contacts)
//! is not an error: the response says so in `status` and `reason`.

use super::WireError;
use crate::force::{
    self, Contact, Evaluation, Interaction, Load, MAX_CONTACTS, Method, Optimal, Options, Real,
    Vec3,
};
use serde::{Deserialize, Serialize};

/// One contact of a request.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub struct ContactRequest {
    pub position: [Real; 3],
    /// True outward surface normal (normalised here; zero length is invalid).
    #[serde(default)]
    pub normal: Option<[Real; 3]>,
    pub mu: Real,
}

/// The load of a request: `force` applied at `point` (default origin) plus a free
/// `couple` (default zero).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub struct LoadRequest {
    pub force: [Real; 3],
    #[serde(default)]
    pub point: [Real; 3],
    #[serde(default)]
    pub couple: [Real; 3],
}

/// `{"contacts": [...], "load": {...}, "method", "interaction", "safety", "optimal",
/// "object"}`. Unknown fields are ignored.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
pub struct EvaluateRequest {
    pub contacts: Vec<ContactRequest>,
    pub load: LoadRequest,
    /// `"I" | "II"`, default `"I"`.
    #[serde(default)]
    pub method: Option<String>,
    /// `"combinatorial" | "paper" | "radial"`, default `"combinatorial"`.
    #[serde(default)]
    pub interaction: Option<String>,
    /// Default 1: the design mu is each contact's mu / safety.
    #[serde(default)]
    pub safety: Option<Real>,
    /// Default false; true also solves the LP and the SOCP baselines.
    #[serde(default)]
    pub optimal: bool,
    /// `"builtin:NAME"` or a stored object's id: the HTTP layer projects the contacts
    /// onto that mesh (and takes its normals). Parsed and carried only.
    #[serde(default)]
    pub object: Option<String>,
}

/// What a request's `object` field names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectRef<'a> {
    /// `"builtin:NAME"`.
    Builtin(&'a str),
    /// A stored object's id.
    Id(&'a str),
}

const METHODS: &str = "\"I\" or \"II\"";
const INTERACTIONS: &str = "\"combinatorial\", \"paper\" or \"radial\"";

impl EvaluateRequest {
    /// Checks the values of a request that parsed (each error names its field).
    pub fn validate(&self) -> Result<(), WireError> {
        let n = self.contacts.len();
        if n < 2 {
            return Err(WireError::invalid(
                "/contacts",
                format!("at least 2 contacts are needed, got {n}"),
            ));
        }
        if n > MAX_CONTACTS {
            return Err(WireError::too_large(
                "/contacts",
                format!("at most {MAX_CONTACTS} contacts are accepted, got {n}"),
            ));
        }
        for (i, c) in self.contacts.iter().enumerate() {
            finite(&c.position, &format!("/contacts/{i}/position"))?;
            if let Some(nrm) = &c.normal {
                let ptr = format!("/contacts/{i}/normal");
                finite(nrm, &ptr)?;
                if !(Vec3::from(*nrm).norm() > 0.0) {
                    return Err(WireError::invalid(ptr, "the normal must not be zero"));
                }
            }
            if !(c.mu > 0.0 && c.mu.is_finite()) {
                return Err(WireError::invalid(
                    format!("/contacts/{i}/mu"),
                    format!("mu must be a positive finite number, got {}", c.mu),
                ));
            }
        }
        finite(&self.load.force, "/load/force")?;
        finite(&self.load.point, "/load/point")?;
        finite(&self.load.couple, "/load/couple")?;
        if let Some(s) = self.safety {
            if !(s > 0.0 && s.is_finite()) {
                return Err(WireError::invalid(
                    "/safety",
                    format!("safety must be a positive finite number, got {s}"),
                ));
            }
        }
        self.method()?;
        self.interaction()?;
        if let Some(o) = &self.object {
            let empty = o.is_empty() || o.strip_prefix("builtin:").is_some_and(str::is_empty);
            if empty {
                return Err(WireError::invalid(
                    "/object",
                    "object must be \"builtin:NAME\" or an object id",
                ));
            }
        }
        Ok(())
    }

    /// The step-A method named by `method` (default I).
    pub fn method(&self) -> Result<Method, WireError> {
        match self.method.as_deref() {
            None | Some("I") => Ok(Method::I),
            Some("II") => Ok(Method::II),
            Some(other) => Err(WireError::invalid(
                "/method",
                format!("unknown method {other:?}: expected {METHODS}"),
            )),
        }
    }

    /// The step-B variant named by `interaction` (default combinatorial).
    pub fn interaction(&self) -> Result<Interaction, WireError> {
        match self.interaction.as_deref() {
            None | Some("combinatorial") => Ok(Interaction::Combinatorial),
            Some("paper") => Ok(Interaction::Paper),
            Some("radial") => Ok(Interaction::Radial),
            Some(other) => Err(WireError::invalid(
                "/interaction",
                format!("unknown interaction {other:?}: expected {INTERACTIONS}"),
            )),
        }
    }

    /// What `object` names, if anything.
    pub fn object_ref(&self) -> Option<ObjectRef<'_>> {
        self.object
            .as_deref()
            .map(|o| match o.strip_prefix("builtin:") {
                Some(name) => ObjectRef::Builtin(name),
                None => ObjectRef::Id(o),
            })
    }

    /// Turns a validated request into the force core's inputs and whether the
    /// optimal baselines were asked for. Unvalidated names fall back to the defaults.
    pub fn to_problem(&self) -> (Vec<Contact>, Load, Options, bool) {
        let contacts = self
            .contacts
            .iter()
            .map(|c| Contact {
                position: Vec3::from(c.position),
                normal: c.normal.map(|n| Vec3::from(n).normalize()),
                mu: c.mu,
            })
            .collect();
        let load = Load {
            force: Vec3::from(self.load.force),
            point: Vec3::from(self.load.point),
            couple: Vec3::from(self.load.couple),
        };
        let options = Options {
            method: self.method().unwrap_or_default(),
            interaction: self.interaction().unwrap_or_default(),
            safety: self.safety.unwrap_or(1.0),
        };
        (contacts, load, options, self.optimal)
    }
}

fn finite(v: &[Real; 3], pointer: &str) -> Result<(), WireError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(j) => Err(WireError::invalid(
            format!("{pointer}/{j}"),
            "the number must be finite",
        )),
    }
}

/// Parses and validates one request. Errors name the field by JSON pointer:
/// malformed (invalid JSON, wrong type or length, missing field) or invalid
/// (nonsensical values).
pub fn parse_request(bytes: &[u8]) -> Result<EvaluateRequest, WireError> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let req: EvaluateRequest = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let pointer = pointer_of(e.path());
        WireError::malformed(pointer, json_message(e.inner()))
    })?;
    de.end()
        .map_err(|e| WireError::malformed("", json_message(&e)))?;
    req.validate()?;
    Ok(req)
}

/// RFC 6901 pointer of a serde_path_to_error path (`contacts[2].mu` → `/contacts/2/mu`).
fn pointer_of(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("/{index}")),
            Segment::Map { key } => {
                out.push('/');
                out.push_str(&key.replace('~', "~0").replace('/', "~1"));
            }
            Segment::Enum { variant } => {
                out.push('/');
                out.push_str(variant);
            }
            Segment::Unknown => {}
        }
    }
    out
}

fn json_message(e: &serde_json::Error) -> String {
    use serde_json::error::Category;
    match e.classify() {
        Category::Syntax | Category::Eof | Category::Io => format!("invalid JSON: {e}"),
        Category::Data => format!("wrong shape: {e}"),
    }
}

/// The wrench axis in a response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WrenchAxisResponse {
    pub direction: [Real; 3],
    pub point: [Real; 3],
    pub force: Real,
    pub moment: Real,
    pub pitch: Real,
}

/// One finger in a response (world frame, SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FingerResponse {
    pub force: [Real; 3],
    pub equilibrating_force: [Real; 3],
    pub interaction_force: [Real; 3],
    pub interaction_magnitude: Real,
    pub lower_bound: Real,
    /// `null` when infinite (see `friction_note`).
    pub tan_phi_predicted: Option<Real>,
    /// `null` without a true normal, or when infinite (see `friction_note`).
    pub tan_phi_actual: Option<Real>,
    pub normal_force: Real,
    /// `null` without a true normal.
    pub slips: Option<bool>,
    /// The real mu of the contact.
    pub mu: Real,
    /// `mu / safety`, the friction the forces were built for.
    pub design_mu: Real,
    /// Why a tan φ is `null`, when one is.
    pub friction_note: Option<String>,
}

/// Residual of the full equilibrium, newtons and newton-metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResidualResponse {
    pub force: Real,
    pub moment: Real,
}

/// The optimal baselines in a response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OptimalResponse {
    pub lp_max_interaction: Option<Real>,
    pub socp_max_finger_force: Option<Real>,
    pub socp_sum_normal: Option<Real>,
    pub socp_status: String,
    pub lp_status: String,
    /// Sub-optimal `max_finger_force` / `socp_max_finger_force`.
    pub finger_force_ratio: Option<Real>,
    /// Sub-optimal `max_interaction` / `lp_max_interaction`.
    pub interaction_ratio: Option<Real>,
    /// Which normals the SOCP cones used: `"true" | "postulated" | "mixed"`.
    pub normals_source: String,
    /// The min-max SOCP's finger forces.
    pub socp_forces: Option<Vec<[Real; 3]>>,
}

/// The response: `{"status", "reason", "wrench_axis", "fingers", "max_finger_force",
/// "max_interaction", "residual", "optimal" (when asked), ...}`. Never holds NaN or
/// infinity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluateResponse {
    /// `"ok" | "infeasible" | "ill_posed" | "interaction_failed"`.
    pub status: String,
    pub reason: Option<String>,
    pub wrench_axis: Option<WrenchAxisResponse>,
    pub fingers: Vec<FingerResponse>,
    pub max_finger_force: Real,
    pub max_interaction: Real,
    pub residual: ResidualResponse,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimal: Option<OptimalResponse>,
    /// `"I" | "II"`.
    pub method: String,
    /// `"combinatorial" | "paper" | "radial"`.
    pub interaction: String,
    /// The safety factor used (`null` only when a library caller passed a
    /// non-finite one; requests are validated).
    pub safety: Option<Real>,
    /// `k = rank E` of eq (16); `n − k` interaction degrees of freedom.
    pub interaction_rank: u8,
    /// Where the true normals came from: `"request" | "postulated"` (none given) |
    /// `"mixed"`; the HTTP layer sets `"mesh"` when it projected onto an object.
    pub normals_source: String,
}

fn arr(v: &Vec3) -> [Real; 3] {
    [v.x, v.y, v.z]
}

fn fin(x: Option<Real>) -> Option<Real> {
    x.filter(|v| v.is_finite())
}

/// Builds the response for `evaluation` of `contacts` under `options`, with the
/// baselines when `optimal` is given.
pub fn respond(
    contacts: &[Contact],
    options: &Options,
    evaluation: &Evaluation,
    optimal: Option<&Optimal>,
) -> EvaluateResponse {
    let fingers = evaluation
        .fingers()
        .iter()
        .zip(contacts)
        .map(|(f, c)| {
            let note = if f.tan_phi_predicted.is_none() || (c.normal.is_some() && f.tan_phi_actual.is_none()) {
                Some("infinite tan phi: no compressive normal force, the finger would slip at any friction".to_string())
            } else if c.normal.is_none() {
                Some("no true normal given: actual friction unknown".to_string())
            } else {
                None
            };
            FingerResponse {
                force: arr(&f.force),
                equilibrating_force: arr(&f.equilibrating_force),
                interaction_force: arr(&f.interaction_force),
                interaction_magnitude: f.interaction_magnitude,
                lower_bound: f.lower_bound,
                tan_phi_predicted: f.tan_phi_predicted,
                tan_phi_actual: f.tan_phi_actual,
                normal_force: f.normal_force,
                slips: f.slips,
                mu: c.mu,
                design_mu: c.mu / options.safety,
                friction_note: note,
            }
        })
        .collect();
    let known = contacts.iter().filter(|c| c.normal.is_some()).count();
    let normals_source = match known {
        0 => "postulated",
        k if k == contacts.len() => "request",
        _ => "mixed",
    };
    EvaluateResponse {
        status: evaluation.status.as_str().to_string(),
        reason: evaluation.reason.map(str::to_string),
        wrench_axis: evaluation.axis.map(|a| WrenchAxisResponse {
            direction: arr(&a.direction),
            point: arr(&a.point),
            force: a.force,
            moment: a.moment,
            pitch: a.pitch,
        }),
        fingers,
        max_finger_force: evaluation.max_finger_force,
        max_interaction: evaluation.max_interaction,
        residual: ResidualResponse {
            force: evaluation.residual_force,
            moment: evaluation.residual_moment,
        },
        optimal: optimal.map(|o| OptimalResponse {
            lp_max_interaction: fin(o.lp_max_interaction),
            socp_max_finger_force: fin(o.socp_max_finger_force),
            socp_sum_normal: fin(o.socp_sum_normal),
            socp_status: o.socp_status.to_string(),
            lp_status: o.lp_status.to_string(),
            finger_force_ratio: fin(o.finger_force_ratio),
            interaction_ratio: fin(o.interaction_ratio),
            normals_source: o.normals_source.to_string(),
            socp_forces: o.socp_forces.as_ref().and_then(|fs| {
                let ok = fs.iter().all(|v| v.iter().all(|x| x.is_finite()));
                ok.then(|| fs.iter().map(arr).collect())
            }),
        }),
        method: match options.method {
            Method::I => "I",
            Method::II => "II",
        }
        .to_string(),
        interaction: match options.interaction {
            Interaction::Combinatorial => "combinatorial",
            Interaction::Paper => "paper",
            Interaction::Radial => "radial",
        }
        .to_string(),
        safety: fin(Some(options.safety)),
        interaction_rank: evaluation.interaction_rank,
        normals_source: normals_source.to_string(),
    }
}

/// Parses `bytes`, evaluates, solves the baselines when asked, and builds the
/// response: all of `graspd evaluate` and `POST /v1/evaluate` but the I/O.
pub fn run(bytes: &[u8]) -> Result<EvaluateResponse, WireError> {
    let req = parse_request(bytes)?;
    Ok(run_request(&req))
}

/// Evaluates an already parsed and validated request (the HTTP layer may have
/// replaced its contacts by their projections onto a mesh).
pub fn run_request(req: &EvaluateRequest) -> EvaluateResponse {
    let (contacts, load, options, want_optimal) = req.to_problem();
    let evaluation = force::evaluate(&contacts, &load, &options);
    let optimal =
        want_optimal.then(|| force::optimal::solve(&contacts, &load, &options, &evaluation));
    respond(&contacts, &options, &evaluation, optimal.as_ref())
}
