//! The seam between HTTP and the domain modules (force core, objects, search).
//!
//! Handlers and the CLI call only these functions: `crate::wire::evaluate` (force
//! core), `crate::wire::poses` (pose checks), `crate::wire::search` (grasp search),
//! [`super::objects_domain`] (uploads, built-ins) and [`super::hands_domain`] (hands).
//! Each call is synchronous; the handlers decide where it runs.

use super::config::Limits;
use super::error::ApiError;
pub use super::hands_domain::Hands;
pub use super::objects_domain::{
    BUILTIN_PREFIX, BundlePart, Objects, Stored, UploadFormat, UploadUnits,
};
use crate::object::PreparedObject;
use crate::wire::WireError;
use crate::wire::evaluate::{EvaluateRequest, ObjectRef};
use std::path::Path;
use std::sync::Arc;

/// What the domain calls need: limits, the object store and the hands.
pub struct Backend {
    pub limits: Limits,
    pub objects: Objects,
    /// Built-in and stored hands (`resolve` turns a request's `hand` reference into
    /// its description); see [`super::hands_domain`].
    pub hands: Hands,
}

impl Backend {
    /// Opens the object and hand stores under `data_dir` (created when missing;
    /// `None`: the built-ins only, as the CLI uses without `--data-dir`).
    pub fn open(data_dir: Option<&Path>, limits: Limits) -> Result<Arc<Backend>, ApiError> {
        let objects = Objects::open(data_dir, &limits)?;
        let hands = Hands::open(data_dir)?;
        Ok(Arc::new(Backend {
            limits,
            objects,
            hands,
        }))
    }
}

// ---------------------------------------------------------------- evaluate

/// A parsed and validated evaluate request, ready to run on or off the runtime.
pub struct EvalJob {
    backend: Arc<Backend>,
    request: EvalRequest,
}

/// The two forms of `POST /v1/evaluate`.
enum EvalRequest {
    /// A contact set (the force core's contract).
    Contacts(EvaluateRequest),
    /// A hand and poses to check (`crate::wire::poses`), parsed when it runs.
    Poses(Vec<u8>),
}

/// Just enough of a request to tell a pose check from a contact set.
#[derive(serde::Deserialize)]
struct FormPeek {
    #[serde(default)]
    poses: Option<serde::de::IgnoredAny>,
}

impl EvalJob {
    /// Whether the job is worth a CPU slot: the optimal baselines (an SOCP), a
    /// projection onto a mesh or a pose check. A plain evaluation takes well under a
    /// microsecond, less than handing it to another thread would.
    pub fn is_heavy(&self) -> bool {
        match &self.request {
            EvalRequest::Contacts(r) => {
                r.optimal
                    || r.object.is_some()
                    || r.quality.as_ref().and_then(|q| q.spec()).is_some()
            }
            EvalRequest::Poses(_) => true,
        }
    }

    /// Evaluates the request and serialises the response.
    pub fn run(self) -> Result<Vec<u8>, ApiError> {
        match self.request {
            EvalRequest::Contacts(request) => run_contacts(&self.backend, request),
            EvalRequest::Poses(body) => {
                let failure = std::cell::RefCell::new(None);
                let objects = |id: &str| resolve_object(&self.backend, id, &failure);
                let hands = |r: &str| resolve_hand(&self.backend, r, "/hand", &failure);
                let result = crate::wire::poses::run(&body, &objects, &hands);
                if let Some(e) = failure.into_inner() {
                    return Err(e);
                }
                to_json(&result?)
            }
        }
    }
}

/// A contact set: with an object, each contact is first projected onto its surface
/// and takes the true normal there; the response then says `"normals_source": "mesh"`
/// and lists the projections.
fn run_contacts(backend: &Backend, request: EvaluateRequest) -> Result<Vec<u8>, ApiError> {
    let object = match request.object_ref() {
        None => None,
        Some(r) => {
            let id = match r {
                ObjectRef::Builtin(name) => format!("{BUILTIN_PREFIX}{name}"),
                ObjectRef::Id(id) => id.to_owned(),
            };
            Some(backend.objects.resolve(&id, "/object")?)
        }
    };
    let response = crate::wire::evaluate::run_request(&request, object.as_deref())?;
    to_json(&response)
}

/// Looks up object `id` for a wire-layer call. A store failure other than "no such
/// object" is ours, not the client's: it is kept aside in `failure` so the caller
/// answers it as what it is, not as a 404.
fn resolve_object(
    backend: &Backend,
    id: &str,
    failure: &std::cell::RefCell<Option<ApiError>>,
) -> Result<Arc<PreparedObject>, WireError> {
    backend.objects.resolve(id, "/object").map_err(|e| match e {
        ApiError::Wire(w) => w,
        other => {
            let w = WireError::invalid("/object", other.to_string());
            *failure.borrow_mut() = Some(other);
            w
        }
    })
}

/// Looks up hand `reference` (at JSON pointer `at`) as [`resolve_object`] looks up
/// objects.
fn resolve_hand(
    backend: &Backend,
    reference: &str,
    at: &str,
    failure: &std::cell::RefCell<Option<ApiError>>,
) -> Result<crate::hand::HandDescription, WireError> {
    backend.hands.resolve(reference, at).map_err(|e| match e {
        ApiError::Wire(w) => w,
        other => {
            let w = WireError::invalid(at, other.to_string());
            *failure.borrow_mut() = Some(other);
            w
        }
    })
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<Vec<u8>, ApiError> {
    serde_json::to_vec(value)
        .map_err(|e| ApiError::Internal(format!("serialising a response: {e}")))
}

/// Parses and validates an evaluate request.
pub fn evaluate_plan(backend: &Arc<Backend>, body: &[u8]) -> Result<EvalJob, ApiError> {
    let peek: FormPeek = crate::wire::error::parse_json(body)?;
    let request = match peek.poses {
        Some(_) => EvalRequest::Poses(body.to_vec()),
        None => EvalRequest::Contacts(crate::wire::evaluate::parse_request(body)?),
    };
    Ok(EvalJob {
        backend: backend.clone(),
        request,
    })
}

// ---------------------------------------------------------------- search

/// A search's serialised response and the number of candidates it scored.
pub struct SearchOutput {
    pub body: Vec<u8>,
    pub evaluated: u64,
}

/// Runs a search (CPU-heavy: call it through the CPU gate).
pub fn search_run(backend: &Backend, body: &[u8]) -> Result<SearchOutput, ApiError> {
    let limits = crate::wire::search::SearchLimits {
        max_candidates: backend.limits.max_candidates,
        ..Default::default()
    };
    let failure = std::cell::RefCell::new(None);
    let resolve = |id: &str| resolve_object(backend, id, &failure);
    let hands = |r: &str| resolve_hand(backend, r, "/hand/gripper", &failure);
    let result = crate::wire::search::run_with_hands(body, &resolve, &hands, &limits);
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    let response = result?;
    Ok(SearchOutput {
        evaluated: response.stats.evaluated,
        body: to_json(&response)?,
    })
}
