//! The service layer: the stores (objects and hands, built-ins included), the
//! lookups a request's references go through, and the evaluate and search calls.
//! Both front ends call only this: the HTTP API (`crate::api`) maps its [`Error`] to a
//! status, the CLI to an exit code.
//!
//! Layers: force ← object ← hand ← search ← wire ← service ← api and the CLI.

mod error;
mod hands;
pub mod jobs;
mod limits;
mod objects;
pub mod problem;
mod requests;

pub use error::Error;
pub use hands::{BUILTIN_HAND_PREFIX, Hands};
pub use limits::Limits;
pub use objects::{BUILTIN_PREFIX, BundlePart, Objects, Stored};
pub use requests::{Answer, EvalJob, Form, SearchOutput, evaluate_plan, search_run};

use std::path::Path;
use std::sync::Arc;

/// What the service calls need: limits, the object store and the hands.
pub struct Service {
    /// What one request may ask for.
    pub limits: Limits,
    /// Built-in and stored objects.
    pub objects: Objects,
    /// Built-in and stored hands.
    pub hands: Hands,
}

impl Service {
    /// Opens the object and hand stores under `data_dir` (created when missing;
    /// `None`: the built-ins only, as the CLI uses without `--data-dir`).
    pub fn open(data_dir: Option<&Path>, limits: Limits) -> Result<Arc<Service>, Error> {
        let objects = Objects::open(data_dir, &limits)?;
        let hands = Hands::open(data_dir)?;
        Ok(Arc::new(Service {
            limits,
            objects,
            hands,
        }))
    }
}
