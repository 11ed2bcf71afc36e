//! The search contract: `POST /v1/search` and `graspd search` take a [`SearchRequest`]
//! and answer a [`SearchResponse`].
//!
//! Frame and units: everything is in the object's frame, SI units (m, kg, N, N·m).
//! The response's `wrench` is what the fingers together must supply: `−m g` at the
//! centre of mass plus the task wrench, its moment taken about the object's origin.

pub mod gripper;
pub mod pose_out;
mod prepare;
pub mod request;
pub mod response;

pub use prepare::{Prepared, parse_request};
pub(crate) use prepare::{keep_out, task_load};
pub use request::*;
pub use response::SearchResponse;

use super::error::WireError;
use super::lookup::{self, Catalog, Failure};
use crate::search;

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

/// Parses, validates, searches and answers one request, looking its object and a
/// hand named by reference up in `catalog`.
pub fn run<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    limits: &SearchLimits,
) -> Result<SearchResponse, Failure<C::Error>> {
    run_as(bytes, catalog, limits, Form::Json).map(|(response, _)| response)
}

/// What a search answers with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// The [`SearchResponse`] alone.
    Json,
    /// The response and its scene (`.glb`, [`crate::wire::scene`]).
    Glb,
}

/// [`run`], with the scene of the answer when `form` asks for it.
pub fn run_as<C: Catalog + ?Sized>(
    bytes: &[u8],
    catalog: &C,
    limits: &SearchLimits,
    form: Form,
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
    };
    let outcome = search::run(&problem).map_err(|e| WireError::invalid("/load", e.to_string()))?;
    let response = response::respond(&object, &prepared, &outcome);
    let scene = match form {
        Form::Json => None,
        Form::Glb => Some(
            crate::wire::scene::search_scene(
                &response,
                &object,
                prepared.gripper.as_ref().map(|g| &g.description),
                &prepared.frame.object_pose,
            )
            .map_err(|e| Failure::Internal(format!("writing the scene: {e}")))?,
        ),
    };
    Ok((response, scene))
}
