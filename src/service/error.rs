//! [`Error`]: every way a service call can fail. The HTTP layer answers each with a
//! status (`crate::api::error`), the CLI with an exit code (`main.rs`).

use crate::object::LoadError;
use crate::object::record::{RecordKind, StoreError};
use crate::wire::WireError;

/// A service call that could not be answered.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The request was malformed, invalid, named an unknown object or hand, or asked
    /// for too much; the wire layer says which and where.
    #[error("{0}")]
    Request(#[from] WireError),
    /// An uploaded object could not be loaded (bad mesh, bad URDF, over a limit).
    #[error("{0}")]
    Load(#[from] LoadError),
    /// A stored object or hand failed its integrity check; it is never served.
    /// `detail` is what the client is told; `cause` (with the record's path) is logged.
    #[error("{detail}")]
    Corrupted {
        /// For the client: what failed and what to do.
        detail: String,
        /// For the log.
        cause: String,
    },
    /// No object with this id (`GET`/`DELETE /v1/objects/{id}`).
    #[error("no object with id {id:?}")]
    ObjectNotFound {
        /// The id asked for.
        id: String,
    },
    /// No hand with this id (`GET`/`DELETE /v1/hands/{id}`).
    #[error("no hand with id {id:?}; GET /v1/hands lists them")]
    HandNotFound {
        /// The id asked for.
        id: String,
    },
    /// No scene with this id (`GET`/`DELETE /v1/scenes/{id}`).
    #[error("no scene with id {id:?}; GET /v1/scenes lists them")]
    SceneNotFound {
        /// The id asked for.
        id: String,
    },
    /// A built-in (object or hand) cannot be deleted: it is part of the service, not of
    /// the store.
    #[error("{id} is built in and cannot be deleted; only what was stored with POST can be")]
    ReadOnly {
        /// The built-in's id.
        id: String,
    },
    /// No job with this id.
    #[error("no job with id {id:?}; GET /v1/jobs lists them")]
    JobNotFound {
        /// The id asked for.
        id: String,
    },
    /// As many jobs are queued or running as the queue takes.
    #[error(
        "{limit} jobs are queued or running, the most this server takes; retry when one is done"
    )]
    JobQueueFull {
        /// The limit (`--max-jobs`).
        limit: usize,
    },
    /// The object store (`--store`) or the job queue (`--queue`) did not answer; the
    /// call changed nothing and may be retried. `detail` is what the client is told,
    /// `cause` (with the server's address) is logged.
    #[error("{detail}")]
    Unavailable {
        /// For the client: what is down and that a retry may work.
        detail: String,
        /// For the log.
        cause: String,
    },
    /// The store's disk is full: nothing was written (507). `detail` is what the client
    /// is told, `cause` (with the file) is logged.
    #[error("{detail}")]
    InsufficientStorage {
        /// For the client: that nothing was stored and earlier records are intact.
        detail: String,
        /// For the log.
        cause: String,
    },
    /// The request's estimated cost is over `--max-request-cost` ([`super::cost`]); it
    /// was refused before it ran. `pointer` is the field to lower first.
    #[error("{pointer}: {detail}")]
    TooCostly {
        /// JSON pointer of the field to lower first.
        pointer: String,
        /// What the estimate is, its largest product and the fields to lower.
        detail: String,
    },
    /// The call was cancelled (its client hung up, or its time ran out) before it
    /// finished; nobody reads its answer.
    #[error("the request was cancelled before it finished")]
    Cancelled,
    /// A bug or an I/O failure on our side. The string is logged, never sent.
    #[error("internal error: {0}")]
    Internal(String),
}

impl From<StoreError> for Error {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::Load(l) => Error::Load(l),
            StoreError::NotFound {
                kind: RecordKind::Object,
                id,
            } => Error::ObjectNotFound { id },
            StoreError::NotFound {
                kind: RecordKind::Hand,
                id,
            } => Error::HandNotFound { id },
            StoreError::NotFound {
                kind: RecordKind::Scene,
                id,
            } => Error::SceneNotFound { id },
            StoreError::NotFound {
                kind: RecordKind::Job | RecordKind::Result,
                id,
            } => Error::JobNotFound { id },
            StoreError::Corrupted { .. } => Error::Corrupted {
                detail: e.public_message(),
                cause: e.to_string(),
            },
            StoreError::Unavailable(_) => Error::Unavailable {
                detail: e.public_message(),
                cause: e.to_string(),
            },
            StoreError::Full { .. } => Error::InsufficientStorage {
                detail: e.public_message(),
                cause: e.to_string(),
            },
            StoreError::Io { .. } => Error::Internal(e.to_string()),
        }
    }
}
