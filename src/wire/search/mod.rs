//! The search contract: `POST /v1/search` and `graspd search` take a [`SearchRequest`]
//! and answer a [`SearchResponse`]; `crate::service::search` runs it.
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
