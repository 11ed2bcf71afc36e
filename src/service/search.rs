//! The search call, run: parse and validate the request, look its object and hand up,
//! search (`crate::search`), and answer in JSON and, when asked, as a scene.

use super::Service;
use super::answer::{Answer, Form, to_json};
use super::cost::{self, Budget};
use super::error::Error;
use super::lookup::{self, Catalog, Failure};
use super::scenes;
use crate::cancel::Cancel;
use crate::search;
use crate::wire::WireError;
use crate::wire::obstacles::SceneField;
use crate::wire::search::{SearchLimits, SearchResponse, parse_request, response};

/// Parses, validates, searches and answers one request, looking its object and a
/// hand named by reference up in `catalog`.
pub fn run<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    limits: &SearchLimits,
) -> Result<SearchResponse, Failure<C::Error>> {
    run_as(bytes, catalog, limits, Form::Json, Budget::UNLIMITED).map(|(response, _)| response)
}

/// [`run`], with the scene of the answer when `form` asks for it.
pub fn run_as<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    limits: &SearchLimits,
    form: Form,
    budget: Budget<'_>,
) -> Result<(SearchResponse, Option<Vec<u8>>), Failure<C::Error>> {
    let request = parse_request(bytes)?;
    let object = lookup::object(catalog, &request.object, "/object")?;
    let hand = match request.hand.gripper.as_ref() {
        Some(serde_json::Value::String(reference)) => {
            Some(lookup::hand(catalog, reference, "/hand/gripper")?)
        }
        _ => None,
    };
    let prepared = request.prepare(&object, limits, hand)?;
    let scene = scenes::resolve(catalog, request.scene.as_ref())?;
    if scene.is_some() && prepared.gripper.is_none() {
        return Err(WireError::invalid(
            "/scene",
            "a scene refuses hand poses that come near its obstacles, so it needs a hand model: \
             give hand.gripper",
        )
        .into());
    }
    let stored = matches!(request.scene, Some(SceneField::Stored(_)));
    let placed = scenes::place(
        scene.as_deref(),
        &object,
        &prepared.frame.object_pose,
        stored,
    )?;
    let jaw = prepared
        .gripper
        .as_ref()
        .is_some_and(|g| g.description.kind == crate::hand::HandKind::ParallelJaw);
    cost::search(
        &prepared.settings,
        prepared.hand.fingers_max,
        prepared.gripper.is_some(),
        jaw,
        &prepared.quality.params,
        prepared.quality.robust.as_ref(),
    )
    .admit("this search", budget.max_cost)
    .map_err(Failure::Budget)?;
    let load = prepared.task.supplied();
    let problem = search::Problem {
        object: &object,
        load,
        stability: prepared.task.stability(),
        hand: &prepared.hand,
        settings: &prepared.settings,
        gripper: prepared.gripper.as_ref(),
        quality: Some(&prepared.quality.params),
        robust: prepared.quality.robust.as_ref(),
        scene: placed.as_ref(),
    };
    let outcome = search::run_until(&problem, budget.cancel).map_err(|e| match e {
        search::SearchError::Cancelled => Failure::Budget(Error::Cancelled),
        e => WireError::invalid("/load", e.to_string()).into(),
    })?;
    let response = response::respond(&object, &prepared, &outcome);
    let glb = form
        .scene(|| {
            crate::wire::scene::search_scene(
                &response,
                &object,
                prepared.gripper.as_ref().map(|g| &g.description),
                &prepared.frame.object_pose,
                scene.as_deref(),
            )
        })
        .map_err(Failure::Internal)?;
    Ok((response, glb))
}

/// A search's answer and the number of candidates it scored.
pub struct SearchOutput {
    /// The response and its scene.
    pub answer: Answer,
    /// Candidates scored.
    pub evaluated: u64,
}

/// Runs a search (CPU-heavy: call it through the CPU gate) and answers it in `form`,
/// under the service's cost limit.
pub fn search_run(service: &Service, body: &[u8], form: Form) -> Result<SearchOutput, Error> {
    search_run_until(service, body, form, &Cancel::never())
}

/// [`search_run`], stopped with [`Error::Cancelled`] once `cancel` is set.
pub fn search_run_until(
    service: &Service,
    body: &[u8],
    form: Form,
    cancel: &Cancel,
) -> Result<SearchOutput, Error> {
    let limits = SearchLimits {
        max_candidates: service.limits.max_candidates,
        ..Default::default()
    };
    let budget = Budget::new(&service.limits, cancel);
    let (response, scene) = run_as(body, service, &limits, form, budget)?;
    Ok(SearchOutput {
        evaluated: response.stats.evaluated,
        answer: Answer {
            json: to_json(&response)?,
            scene,
        },
    })
}
