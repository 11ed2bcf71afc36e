//! The service layer: the stores (objects and hands, built-ins included), the
//! lookups a request's references go through, and the calls that run requests: the
//! evaluation ([`evaluate`]), the pose check ([`poses`]), the search ([`search`]) and
//! the jobs ([`jobs`]).
//! Both front ends call only this: the HTTP API (`crate::api`) maps its [`Error`] to a
//! status, the CLI to an exit code.
//!
//! Layers: force ← quality ← object ← scene ← hand ← search ← wire ← service ← api and
//! the CLI.

mod answer;
mod config;
pub mod cost;
mod error;
pub mod evaluate;
pub mod hands;
pub mod jobs;
mod limits;
pub mod lookup;
mod objects;
pub mod poses;
pub mod problem;
mod quality;
pub mod scenes;
pub mod search;

pub use config::{Config, default_replica};
pub use error::Error;
pub use hands::{BUILTIN_HAND_PREFIX, DocFormat, Hands};
pub use limits::{DEFAULT_MAX_REQUEST_COST, Limits};
pub use objects::{BUILTIN_PREFIX, BundlePart, MeshExport, Objects, Stored, detect_format};

/// Where stored objects, hands and job results live, with the store's latency
/// histogram bounds (s) that the metrics report.
pub use crate::object::blobs::{Backend, LATENCY_BUCKETS};
/// Point clouds and depth images: their formats and upload parameters.
pub use crate::object::cloud::{self, CloudFormat, CloudParams, ply_has_no_faces};
/// The upload parameters of `POST /v1/objects` (`format`, `units`, `surface`), as the
/// object layer defines them.
pub use crate::object::{MeshFormat, ObjectFormat, Surface, Units};
pub use answer::{Answer, Form};
pub use cost::Budget;
pub use evaluate::{EvalJob, evaluate_plan};
pub use lookup::{Builtins, Catalog, Failure, Lookup};
pub use search::{SearchOutput, search_run, search_run_until};

use crate::object::remote::Remote;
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
    /// Stored scenes.
    pub scenes: scenes::Scenes,
    /// Where stored objects, hands and job results are (`None`: built-ins only).
    pub backend: Option<Arc<Backend>>,
}

/// The backend `--store URL` names (an object store), else the directory `data_dir`
/// (created when missing), else none.
pub fn backend(
    store: Option<&str>,
    data_dir: Option<&Path>,
) -> Result<Option<Arc<Backend>>, Error> {
    match (store, data_dir) {
        (Some(url), _) => {
            let remote = Remote::open(url).map_err(|e| Error::Internal(e.to_string()))?;
            let kind = remote.kind();
            Ok(Some(Arc::new(Backend::new(Box::new(remote), kind))))
        }
        (None, Some(dir)) => Backend::local(dir)
            .map(|b| Some(Arc::new(b)))
            .map_err(|e| Error::from(crate::object::record::StoreError::from(e))),
        (None, None) => Ok(None),
    }
}

impl Service {
    /// Deletes an uploaded object; stored scenes that named it are resolved again on
    /// their next use (and then answer which object is missing).
    pub fn delete_object(&self, id: &str) -> Result<(), Error> {
        self.objects.delete(id)?;
        self.scenes.forget_resolved();
        Ok(())
    }

    /// Opens the object and hand stores under `data_dir` (created when missing;
    /// `None`: the built-ins only, as the CLI uses without `--data-dir`).
    pub fn open(data_dir: Option<&Path>, limits: Limits) -> Result<Arc<Service>, Error> {
        Service::open_in(backend(None, data_dir)?, limits)
    }

    /// Opens the object and hand stores in `backend`.
    pub fn open_in(backend: Option<Arc<Backend>>, limits: Limits) -> Result<Arc<Service>, Error> {
        let objects = Objects::open(backend.as_ref(), &limits)?;
        let hands = Hands::open(backend.as_ref())?;
        let scenes = scenes::Scenes::open(backend.as_ref())?;
        Ok(Arc::new(Service {
            limits,
            objects,
            hands,
            scenes,
            backend,
        }))
    }
}

/// The service's stores are a catalog: objects, hands and scenes by id.
impl lookup::Catalog for Service {
    type Error = Error;

    fn object(
        &self,
        id: &str,
    ) -> Result<Arc<crate::object::PreparedObject>, lookup::Lookup<Error>> {
        self.objects.lookup(id)
    }

    fn hand(&self, reference: &str) -> Result<crate::hand::HandDescription, lookup::Lookup<Error>> {
        self.hands.lookup(reference)
    }

    fn scene(&self, id: &str) -> Result<Arc<crate::scene::Scene>, lookup::Lookup<Error>> {
        self.scenes.resolved(id, self)
    }

    fn max_scene_points(&self) -> usize {
        self.limits.max_scene_points
    }
}
