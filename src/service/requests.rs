//! The evaluate and search calls, as the HTTP handlers and the CLI make them: parse,
//! look the references up in the service's stores, run, serialise. Each call is
//! synchronous; the caller decides where it runs.

use super::Service;
use super::error::Error;
use crate::hand::HandDescription;
use crate::object::PreparedObject;
use crate::wire::evaluate::{EvaluateRequest, ObjectRef};
pub use crate::wire::search::Form;
use crate::wire::{Catalog, Failure, Lookup};
use std::sync::Arc;

impl Catalog for Service {
    type Error = Error;

    fn object(&self, id: &str) -> Result<Arc<PreparedObject>, Lookup<Error>> {
        self.objects.lookup(id)
    }

    fn hand(&self, reference: &str) -> Result<HandDescription, Lookup<Error>> {
        self.hands.lookup(reference)
    }
}

impl From<Failure<Error>> for Error {
    fn from(f: Failure<Error>) -> Self {
        match f {
            Failure::Request(e) => Error::Request(e),
            Failure::Lookup(e) => e,
            Failure::Internal(why) => Error::Internal(why),
        }
    }
}

/// A parsed and validated evaluate request, ready to run on or off the runtime.
pub struct EvalJob {
    service: Arc<Service>,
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

    /// Evaluates the request: the JSON response, and its scene when `form` asks.
    pub fn run(self, form: Form) -> Result<Answer, Error> {
        match self.request {
            EvalRequest::Contacts(request) => run_contacts(&self.service, request, form),
            EvalRequest::Poses(body) => {
                let (response, scene) = crate::wire::poses::run_as(&body, &*self.service, form)?;
                Ok(Answer {
                    json: to_json(&response)?,
                    scene,
                })
            }
        }
    }
}

/// A contact set: with an object, each contact is first projected onto its surface
/// and takes the true normal there; the response then says `"normals_source": "mesh"`
/// and lists the projections.
fn run_contacts(service: &Service, request: EvaluateRequest, form: Form) -> Result<Answer, Error> {
    let object = match request.object_ref() {
        None => None,
        Some(r) => {
            let id = match r {
                ObjectRef::Builtin(name) => format!("{}{name}", super::BUILTIN_PREFIX),
                ObjectRef::Id(id) => id.to_owned(),
            };
            Some(crate::wire::lookup::object(service, &id, "/object")?)
        }
    };
    let response = crate::wire::evaluate::run_request(&request, object.as_deref())?;
    let scene = match form {
        Form::Json => None,
        Form::Glb => Some(
            crate::wire::scene::contacts_scene(&request, &response, object.as_deref())
                .map_err(|e| Error::Internal(format!("writing the scene: {e}")))?,
        ),
    };
    Ok(Answer {
        json: to_json(&response)?,
        scene,
    })
}

fn to_json<T: serde::Serialize>(value: &T) -> Result<Vec<u8>, Error> {
    serde_json::to_vec(value).map_err(|e| Error::Internal(format!("serialising a response: {e}")))
}

/// Parses and validates an evaluate request.
pub fn evaluate_plan(service: &Arc<Service>, body: &[u8]) -> Result<EvalJob, Error> {
    let peek: FormPeek = crate::wire::error::parse_json(body)?;
    let request = match peek.poses {
        Some(_) => EvalRequest::Poses(body.to_vec()),
        None => EvalRequest::Contacts(crate::wire::evaluate::parse_request(body)?),
    };
    Ok(EvalJob {
        service: service.clone(),
        request,
    })
}

/// A call's answer: the JSON response and, when asked for, its scene.
pub struct Answer {
    /// The response, JSON.
    pub json: Vec<u8>,
    /// The `.glb` of its scene ([`Form::Glb`]).
    pub scene: Option<Vec<u8>>,
}

impl Answer {
    /// The body of `form`: the scene when it was asked for, else the JSON.
    pub fn body(self, form: Form) -> Vec<u8> {
        match (form, self.scene) {
            (Form::Glb, Some(scene)) => scene,
            _ => self.json,
        }
    }
}

/// A search's answer and the number of candidates it scored.
pub struct SearchOutput {
    /// The response and its scene.
    pub answer: Answer,
    /// Candidates scored.
    pub evaluated: u64,
}

/// Runs a search (CPU-heavy: call it through the CPU gate) and answers it in `form`.
pub fn search_run(service: &Service, body: &[u8], form: Form) -> Result<SearchOutput, Error> {
    let limits = crate::wire::search::SearchLimits {
        max_candidates: service.limits.max_candidates,
        ..Default::default()
    };
    let (response, scene) = crate::wire::search::run_as(body, service, &limits, form)?;
    Ok(SearchOutput {
        evaluated: response.stats.evaluated,
        answer: Answer {
            json: to_json(&response)?,
            scene,
        },
    })
}
