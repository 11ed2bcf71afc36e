//! The evaluate call, run: a contact set through the force core (with its optimal
//! baselines and quality measures when asked, projected onto an object's mesh when one
//! is named), or a hand and poses through the pose check ([`super::poses`]).

use super::Service;
use super::answer::{Answer, Form, to_json};
use super::cost::{self, Budget};
use super::error::Error;
use super::lookup;
use super::quality::measure;
use crate::cancel::Cancel;
use crate::force::{self, Vec3};
use crate::object::PreparedObject;
use crate::wire::WireError;
use crate::wire::evaluate::{
    EvaluateQualityOut, EvaluateRequest, EvaluateResponse, NormalsSource, ObjectRef, ProjectionOut,
    parse_request, quality_plan, respond,
};
use std::sync::Arc;

/// Parses `bytes`, evaluates, solves the baselines when asked, and builds the
/// response: all of `graspd evaluate` and `POST /v1/evaluate` without an `object`
/// (which needs a store to look it up: see [`run_request`]).
pub fn run(bytes: &[u8]) -> Result<EvaluateResponse, WireError> {
    let req = parse_request(bytes)?;
    run_request(&req, None, Budget::UNLIMITED).map_err(|e| match e {
        Error::Request(w) => w,
        other => WireError::invalid("", other.to_string()),
    })
}

/// Evaluates a parsed and validated request. With `object` (the one `req.object`
/// names), each contact is first projected onto its surface and takes the true normal
/// there. Errors for a quality request that needs an object it does not have, for an
/// estimated cost over `budget`'s, and once `budget` is cancelled.
pub fn run_request(
    req: &EvaluateRequest,
    object: Option<&PreparedObject>,
    budget: Budget<'_>,
) -> Result<EvaluateResponse, Error> {
    let cancel = budget.cancel;
    let mut req = req.clone();
    let projections = object.map(|obj| project(&mut req, obj));
    let warnings = match (object, &projections) {
        (Some(obj), Some(p)) => {
            let distances: Vec<Option<f64>> = p.iter().map(|p| p.distance).collect();
            crate::wire::plausible::contact_distances(&distances, obj.size(), |i| {
                format!("/contacts/{i}/position")
            })?
        }
        _ => Vec::new(),
    };
    let (contacts, load, options, want_optimal) = req.to_problem();
    let plan = quality_plan(&req, &contacts, &load, object)?;
    cost::evaluate(
        contacts.len(),
        want_optimal,
        plan.as_ref().map(|p| (&p.params, p.robust.as_ref())),
    )
    .admit("this evaluation", budget.max_cost)?;
    let quality = plan.map(|plan| {
        let measures = match object {
            Some(o) => measure(&plan, &contacts, &|p: &Vec3| o.surface_at(p), cancel),
            None => measure(&plan, &contacts, &|_: &Vec3| None, cancel),
        };
        EvaluateQualityOut {
            measures,
            conventions: plan.conventions(),
        }
    });
    let evaluation = force::evaluate(&contacts, &load, &options);
    let optimal =
        want_optimal.then(|| force::optimal::solve(&contacts, &load, &options, &evaluation));
    let mut response = respond(&contacts, &options, &evaluation, optimal.as_ref());
    if let (Some(obj), Some(p)) = (object, projections) {
        response.normals_source = NormalsSource::Mesh;
        response.object = Some(obj.id.clone());
        response.projections = Some(p);
    }
    response.quality = quality;
    response.warnings = warnings;
    budget.check()?;
    Ok(response)
}

/// Moves each contact of `req` onto `object`'s surface with the true normal there, and
/// says where each landed.
fn project(req: &mut EvaluateRequest, object: &PreparedObject) -> Vec<ProjectionOut> {
    let finite3 = |v: &Vec3| v.iter().all(|x| x.is_finite()).then_some([v.x, v.y, v.z]);
    req.contacts
        .iter_mut()
        .map(|c| {
            let given = Vec3::from(c.position);
            let sp = object.project(&given);
            c.position = [sp.position.x, sp.position.y, sp.position.z];
            c.normal = Some([sp.normal.x, sp.normal.y, sp.normal.z]);
            ProjectionOut {
                position: finite3(&sp.position),
                normal: finite3(&sp.normal),
                distance: Some((sp.position - given).norm()).filter(|d| d.is_finite()),
            }
        })
        .collect()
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
    /// A hand and poses to check ([`super::poses`]), parsed when it runs.
    Poses(Vec<u8>),
}

/// Just enough of a request to tell a pose check from a contact set.
#[derive(serde::Deserialize)]
struct FormPeek {
    #[serde(default)]
    poses: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    hand: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    pose: Option<serde::de::IgnoredAny>,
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

    /// Evaluates the request under the service's cost limit: the JSON response, and
    /// its scene when `form` asks.
    pub fn run(self, form: Form) -> Result<Answer, Error> {
        self.run_until(form, &Cancel::never())
    }

    /// [`EvalJob::run`], stopped with [`Error::Cancelled`] once `cancel` is set.
    pub fn run_until(self, form: Form, cancel: &Cancel) -> Result<Answer, Error> {
        let budget = Budget::new(&self.service.limits, cancel);
        match self.request {
            EvalRequest::Contacts(request) => run_contacts(&self.service, request, form, budget),
            EvalRequest::Poses(body) => {
                let (response, scene) = super::poses::run_as(&body, &*self.service, form, budget)?;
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
fn run_contacts(
    service: &Service,
    request: EvaluateRequest,
    form: Form,
    budget: Budget<'_>,
) -> Result<Answer, Error> {
    let object = match request.object_ref() {
        None => None,
        Some(r) => {
            let id = match r {
                ObjectRef::Builtin(name) => format!("{}{name}", super::BUILTIN_PREFIX),
                ObjectRef::Id(id) => id.to_owned(),
            };
            Some(lookup::object(service, &id, "/object")?)
        }
    };
    let response = run_request(&request, object.as_deref(), budget)?;
    let scene = form
        .scene(|| crate::wire::scene::contacts_scene(&request, &response, object.as_deref()))
        .map_err(Error::Internal)?;
    Ok(Answer {
        json: to_json(&response)?,
        scene,
    })
}

/// Parses and validates an evaluate request.
pub fn evaluate_plan(service: &Arc<Service>, body: &[u8]) -> Result<EvalJob, Error> {
    let peek: FormPeek = crate::wire::error::parse_object(body, "an evaluate request")?;
    let request = match (peek.poses, peek.hand) {
        (Some(_), _) => EvalRequest::Poses(body.to_vec()),
        // A hand without poses is a pose check missing its poses, not a contact set
        // with a stray `hand`: say that, naming the misspelt `pose` when it is there.
        (None, Some(_)) => {
            return Err(WireError::invalid(
                "/poses",
                if peek.pose.is_some() {
                    "missing: a request with a hand is a pose check, whose poses are the list `poses` (this one has `pose`)"
                } else {
                    "missing: a request with a hand is a pose check, which needs `poses`, a list of hand poses"
                },
            )
            .into());
        }
        (None, None) => EvalRequest::Contacts(parse_request(body)?),
    };
    Ok(EvalJob {
        service: service.clone(),
        request,
    })
}
