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
use crate::hand::HandDescription;
use crate::object::PreparedObject;
use crate::search;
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

/// Looks an object up by the request's `object` string; a missing one is
/// `WireError::not_found` at `/object`.
pub type Resolver<'a> = dyn Fn(&str) -> Result<Arc<PreparedObject>, WireError> + 'a;

/// Looks a hand model up by reference (`builtin:NAME` or a stored hand's id); a
/// missing one is `WireError::not_found` at `/hand/gripper`.
pub type HandResolver<'a> = dyn Fn(&str) -> Result<HandDescription, WireError> + 'a;

/// The built-in hands only (where no hand store is open, as in the CLI).
pub fn builtin_hands(reference: &str) -> Result<HandDescription, WireError> {
    crate::hand::builtin::get(reference).ok_or_else(|| {
        WireError::not_found(
            "/hand/gripper",
            format!(
                "no hand {reference:?}; the built-in hands are {}",
                crate::hand::builtin::NAMES
                    .iter()
                    .map(|n| format!("builtin:{n}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
    })
}

/// Parses, validates, searches and answers one request, with the built-in hands.
pub fn run(
    bytes: &[u8],
    resolve: &Resolver<'_>,
    limits: &SearchLimits,
) -> Result<SearchResponse, WireError> {
    run_with_hands(bytes, resolve, &builtin_hands, limits)
}

/// Parses, validates, searches and answers one request; `hands` resolves a gripper
/// named by reference.
pub fn run_with_hands(
    bytes: &[u8],
    resolve: &Resolver<'_>,
    hands: &HandResolver<'_>,
    limits: &SearchLimits,
) -> Result<SearchResponse, WireError> {
    let request = parse_request(bytes)?;
    let object = resolve(&request.object)?;
    let prepared = request.prepare(&object, limits, hands)?;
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
    Ok(response::respond(&object, &prepared, &outcome))
}
