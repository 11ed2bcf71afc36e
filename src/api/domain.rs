//! The seam between HTTP and the domain modules (force core, objects, search).
//!
//! Handlers and the CLI call only these functions, so wiring the domain in is a
//! change to this file alone. Until `crate::wire::{evaluate, search}` and
//! `crate::object::store` land, the calls parse and validate their input (so every
//! HTTP-level behaviour is real and tested) and answer `501 Not Implemented`.

use super::config::Limits;
use super::error::ApiError;
use super::models::{ObjectDetail, ObjectReport, ObjectSummary};
use crate::wire::WireError;
use crate::wire::evaluate::EvaluateRequest;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What the domain calls need: limits and the object store.
pub struct Backend {
    pub limits: Limits,
    pub objects: Objects,
}

impl Backend {
    /// Opens the object store under `data_dir` (created when missing; `None` keeps
    /// uploads in memory).
    pub fn open(data_dir: Option<&Path>, limits: Limits) -> Result<Arc<Backend>, ApiError> {
        let objects = Objects::open(data_dir)?;
        Ok(Arc::new(Backend { limits, objects }))
    }
}

/// Parses `body` as JSON into `T`, naming the offending field by JSON pointer
/// (the wire layer's parser, so the CLI and HTTP report the same place).
pub fn parse_json<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, WireError> {
    crate::wire::error::parse_json(body)
}

// ---------------------------------------------------------------- evaluate

/// A parsed and validated evaluate request, ready to run on or off the runtime.
pub struct EvalJob {
    backend: Arc<Backend>,
    request: EvaluateRequest,
}

impl EvalJob {
    /// Whether the job is worth a CPU slot: the optimal baselines (an SOCP) or a
    /// projection onto a mesh. A plain evaluation takes well under a microsecond,
    /// less than handing it to another thread would.
    pub fn is_heavy(&self) -> bool {
        self.request.optimal || self.request.object.is_some()
    }

    /// Evaluates the request and serialises the response.
    pub fn run(self) -> Result<Vec<u8>, ApiError> {
        if self.request.object.is_some() {
            let _ = &self.backend;
            return Err(ApiError::Unimplemented(
                "projection onto an object (object store)",
            ));
        }
        let response = crate::wire::evaluate::run_request(&self.request);
        serde_json::to_vec(&response)
            .map_err(|e| ApiError::Internal(format!("serialising a response: {e}")))
    }
}

/// Parses and validates an evaluate request.
pub fn evaluate_plan(backend: &Arc<Backend>, body: &[u8]) -> Result<EvalJob, ApiError> {
    let request = crate::wire::evaluate::parse_request(body)?;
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

/// Checks a search request against the service's limits before any work starts.
pub fn search_check(backend: &Backend, body: &[u8]) -> Result<serde_json::Value, ApiError> {
    let request: serde_json::Map<String, serde_json::Value> = parse_json(body)?;
    if let Some(c) = request
        .get("search")
        .and_then(|s| s.get("candidates"))
        .and_then(|c| c.as_u64())
        && c > backend.limits.max_candidates as u64
    {
        return Err(WireError::too_large(
            "/search/candidates",
            format!(
                "{c} candidates asked for; this service allows at most {}",
                backend.limits.max_candidates
            ),
        )
        .into());
    }
    Ok(serde_json::Value::Object(request))
}

/// Runs a search (CPU-heavy: call it through the CPU gate).
pub fn search_run(backend: &Backend, request: serde_json::Value) -> Result<SearchOutput, ApiError> {
    let _ = (backend, request);
    Err(ApiError::Unimplemented("POST /v1/search (grasp search)"))
}

// ---------------------------------------------------------------- objects

/// Mesh formats of `POST /v1/objects?format=...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UploadFormat {
    Stl,
    Obj,
    Ply,
    Urdf,
}

impl UploadFormat {
    /// Every accepted `format` value.
    pub const ACCEPTED: &'static str = "stl, obj, ply, urdf";

    /// Parses a `format` query value.
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "stl" => Some(Self::Stl),
            "obj" => Some(Self::Obj),
            "ply" => Some(Self::Ply),
            "urdf" => Some(Self::Urdf),
            _ => None,
        }
    }
}

/// Length units of `POST /v1/objects?units=...`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UploadUnits {
    M,
    Cm,
    Mm,
    In,
}

impl UploadUnits {
    /// Every accepted `units` value.
    pub const ACCEPTED: &'static str = "m, cm, mm, in";

    /// Parses a `units` query value.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "m" => Some(Self::M),
            "cm" => Some(Self::Cm),
            "mm" => Some(Self::Mm),
            "in" => Some(Self::In),
            _ => None,
        }
    }

    /// The query spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::M => "m",
            Self::Cm => "cm",
            Self::Mm => "mm",
            Self::In => "in",
        }
    }
}

/// One part of a URDF bundle: its path inside the bundle and its bytes.
pub struct BundlePart {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// Result of an upload: the stored object and whether it is new.
pub struct Stored {
    pub created: bool,
    pub detail: ObjectDetail,
}

/// The object store behind the object routes, plus the built-ins.
pub struct Objects {
    data_dir: Option<PathBuf>,
}

/// Prefix of built-in object ids.
pub const BUILTIN_PREFIX: &str = "builtin:";

impl Objects {
    /// Opens (creating) the store under `data_dir`.
    pub fn open(data_dir: Option<&Path>) -> Result<Self, ApiError> {
        if let Some(dir) = data_dir {
            std::fs::create_dir_all(dir).map_err(|e| {
                ApiError::Internal(format!("cannot create data dir {}: {e}", dir.display()))
            })?;
        }
        Ok(Objects {
            data_dir: data_dir.map(Path::to_path_buf),
        })
    }

    fn builtin_summary(name: &str) -> ObjectSummary {
        ObjectSummary {
            id: format!("{BUILTIN_PREFIX}{name}"),
            name: name.to_owned(),
            builtin: true,
            triangles: None,
            mass: None,
            com: None,
        }
    }

    /// Every object: built-ins first, then uploads by id.
    pub fn list(&self) -> Result<Vec<ObjectSummary>, ApiError> {
        Ok(crate::object::builtin::NAMES
            .iter()
            .map(|n| Self::builtin_summary(n))
            .collect())
    }

    /// Metadata and report of one object.
    pub fn get(&self, id: &str) -> Result<ObjectDetail, ApiError> {
        match id.strip_prefix(BUILTIN_PREFIX) {
            Some(name) if crate::object::builtin::NAMES.contains(&name) => Ok(ObjectDetail {
                summary: Self::builtin_summary(name),
                report: ObjectReport {
                    units: "m".to_owned(),
                    ..Default::default()
                },
            }),
            _ => Err(ApiError::ObjectNotFound { id: id.to_owned() }),
        }
    }

    /// Deletes an upload; built-ins are read-only.
    pub fn delete(&self, id: &str) -> Result<(), ApiError> {
        if id.starts_with(BUILTIN_PREFIX) && self.get(id).is_ok() {
            return Err(ApiError::ReadOnly { id: id.to_owned() });
        }
        Err(ApiError::ObjectNotFound { id: id.to_owned() })
    }

    /// Loads, validates and stores a mesh upload (CPU-heavy).
    pub fn put_mesh(
        &self,
        bytes: &[u8],
        format: UploadFormat,
        units: UploadUnits,
        name: Option<&str>,
        limits: &Limits,
    ) -> Result<Stored, ApiError> {
        let _ = (
            bytes,
            format,
            units,
            name,
            limits.max_triangles,
            &self.data_dir,
        );
        Err(ApiError::Unimplemented("POST /v1/objects (object store)"))
    }

    /// Loads, validates and stores a URDF bundle (CPU-heavy). Part paths have been
    /// checked by the handler ([`super::objects::check_part_path`]).
    pub fn put_urdf(
        &self,
        parts: Vec<BundlePart>,
        units: UploadUnits,
        name: Option<&str>,
        limits: &Limits,
    ) -> Result<Stored, ApiError> {
        let _ = (parts, units, name, limits.max_triangles);
        Err(ApiError::Unimplemented(
            "POST /v1/objects?format=urdf (object store)",
        ))
    }

    /// `(uploads stored, bytes on disk)`.
    pub fn store_size(&self) -> (usize, u64) {
        (0, 0)
    }
}
