//! What the object store, the hand store and the job queue share: content-addressed
//! records, each `<sub>/<id>.<ext>` where `<id>` is 32 hex digits of a SHA-256, in a
//! [`Backend`] (a local directory or an object store), written so that a crash leaves
//! a whole record or none, and the one error type the stores answer with.

use super::blobs::{Backend, BlobError, WriteMode};
use super::error::LoadError;
use sha2::{Digest, Sha256};
use std::sync::{Arc, Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// What a store holds, for its messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordKind {
    /// Uploaded objects (`objects/`).
    Object,
    /// Stored hand descriptions (`hands/`).
    Hand,
    /// Stored scenes (`scenes/`).
    Scene,
    /// Batch jobs (`jobs/`).
    Job,
    /// Finished job items, by request hash (`results/`).
    Result,
}

impl RecordKind {
    fn noun(self) -> &'static str {
        match self {
            RecordKind::Object => "object",
            RecordKind::Hand => "hand",
            RecordKind::Scene => "scene",
            RecordKind::Job => "job",
            RecordKind::Result => "job result",
        }
    }

    fn remedy(self) -> &'static str {
        match self {
            RecordKind::Object => "delete it and upload it again",
            RecordKind::Hand | RecordKind::Scene => "delete it and store it again",
            RecordKind::Job | RecordKind::Result => "submit the job again",
        }
    }
}

/// A store failure, naming the record or file.
#[derive(Clone, Debug, thiserror::Error)]
pub enum StoreError {
    /// The upload could not be loaded.
    #[error("{0}")]
    Load(#[from] LoadError),
    /// No record with this id.
    #[error("{} {id:?} not found", kind.noun())]
    NotFound {
        /// What was looked for.
        kind: RecordKind,
        /// The id asked for.
        id: String,
    },
    /// The stored record failed its integrity check; it is kept on disk but never served.
    /// The message names the record's file, for the operator's log; a client is told
    /// [`StoreError::public_message`] instead.
    #[error("{} {id:?} is corrupted in {path}: {reason}; {}", kind.noun(), kind.remedy())]
    Corrupted {
        /// What the record holds.
        kind: RecordKind,
        /// The record.
        id: String,
        /// Its file.
        path: String,
        /// What check failed, without the path.
        reason: String,
    },
    /// The data directory could not be read or written.
    #[error("store I/O on {path}: {message}")]
    Io {
        /// The file or directory.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The disk under the data directory is full: nothing was written, and every
    /// earlier record is as it was.
    #[error("store full on {path}: {message}")]
    Full {
        /// The file that could not be written.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The object store (`--store`) did not answer or refused the call; nothing was
    /// written, and the call may be retried.
    #[error("{0}")]
    Unavailable(String),
}

impl From<BlobError> for StoreError {
    fn from(e: BlobError) -> Self {
        match e {
            BlobError::Io { path, message } => StoreError::Io { path, message },
            BlobError::Full { path, message } => StoreError::Full { path, message },
            e @ BlobError::Unavailable { .. } => StoreError::Unavailable(e.to_string()),
        }
    }
}

impl StoreError {
    /// What a client may be told: what failed and what to do, never a server path
    /// (an I/O failure is told as such; its file stays in the log).
    pub fn public_message(&self) -> String {
        match self {
            StoreError::Corrupted {
                kind, id, reason, ..
            } => format!(
                "stored {} {id:?} failed its integrity check: {reason}; {}",
                kind.noun(),
                kind.remedy()
            ),
            StoreError::Io { .. } => "the data directory could not be read or written".into(),
            StoreError::Full { .. } => "the server's storage is full: nothing was stored, and \
                 everything stored before is unchanged; retry once its operator has freed space"
                .into(),
            StoreError::Unavailable(_) => {
                "the object store is unavailable; nothing was changed, retry shortly".into()
            }
            other => other.to_string(),
        }
    }
}

/// The I/O failure of `path` (a file, or what was being encoded).
pub(crate) fn io_error(path: impl std::fmt::Display, e: impl std::fmt::Display) -> StoreError {
    StoreError::Io {
        path: path.to_string(),
        message: e.to_string(),
    }
}

/// A mutex's guard; a panic elsewhere while it was held leaves data that is still
/// consistent here (every update is one insert or remove), so poisoning is ignored.
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// [`lock`] for reading a `RwLock`.
pub(crate) fn read<T>(m: &RwLock<T>) -> RwLockReadGuard<'_, T> {
    m.read().unwrap_or_else(|p| p.into_inner())
}

/// [`lock`] for writing a `RwLock`.
pub(crate) fn write<T>(m: &RwLock<T>) -> RwLockWriteGuard<'_, T> {
    m.write().unwrap_or_else(|p| p.into_inner())
}

/// The lowercase hex SHA-256 of `bytes`.
pub(crate) fn sha256(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Content ids are 32 lowercase hex digits (so an id can never name another path).
pub(crate) fn is_id(id: &str) -> bool {
    id.len() == 32
        && id
            .bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// One store's records, `<sub>/<id>.<ext>` in a [`Backend`].
pub(crate) struct RecordDir {
    backend: Arc<Backend>,
    sub: &'static str,
    ext: &'static str,
    kind: RecordKind,
}

impl RecordDir {
    /// Opens `<sub>` in `backend`, removing what writes cut short by a crash left
    /// there (they were never listed, so they go); answers the records' ids, in the
    /// backend's order.
    pub(crate) fn open(
        backend: &Arc<Backend>,
        sub: &'static str,
        ext: &'static str,
        kind: RecordKind,
    ) -> Result<(RecordDir, Vec<String>), StoreError> {
        backend.sweep(sub);
        let records = RecordDir {
            backend: backend.clone(),
            sub,
            ext,
            kind,
        };
        let ids = records.ids()?;
        Ok((records, ids))
    }

    /// The ids of the records there now.
    pub(crate) fn ids(&self) -> Result<Vec<String>, StoreError> {
        let suffix = format!(".{}", self.ext);
        let names = self.backend.names(self.sub).map_err(StoreError::from)?;
        Ok(names
            .into_iter()
            .filter_map(|n| n.strip_suffix(&suffix).map(str::to_owned))
            .collect())
    }

    /// Whether other replicas write here too (then a miss is read through).
    pub(crate) fn shared(&self) -> bool {
        self.backend.shared()
    }

    fn key(&self, id: &str) -> String {
        format!("{}/{id}.{}", self.sub, self.ext)
    }

    /// Where record `id` is, for the operator's log.
    pub(crate) fn locate(&self, id: &str) -> String {
        self.backend.locate(&self.key(id))
    }

    /// The bytes of record `id` as stored (`id` must be a content id); a missing
    /// record is [`StoreError::NotFound`].
    pub(crate) fn read(&self, id: &str) -> Result<Vec<u8>, StoreError> {
        self.fetch(id)?.ok_or_else(|| self.not_found(id))
    }

    /// The bytes of record `id`, or `None` when there is none.
    pub(crate) fn fetch(&self, id: &str) -> Result<Option<Vec<u8>>, StoreError> {
        if !is_id(id) {
            return Err(self.corrupted(id, "the file name is not a content id".into()));
        }
        self.backend.get(&self.key(id)).map_err(StoreError::from)
    }

    /// Whether record `id` is there, without reading it.
    pub(crate) fn exists(&self, id: &str) -> Result<bool, StoreError> {
        if !is_id(id) {
            return Ok(false);
        }
        self.backend.exists(&self.key(id)).map_err(StoreError::from)
    }

    /// Record `id`, failed its check for `reason`.
    pub(crate) fn corrupted(&self, id: &str, reason: String) -> StoreError {
        StoreError::Corrupted {
            kind: self.kind,
            id: id.to_owned(),
            path: self.locate(id),
            reason,
        }
    }

    /// No record `id`.
    pub(crate) fn not_found(&self, id: &str) -> StoreError {
        StoreError::NotFound {
            kind: self.kind,
            id: id.to_owned(),
        }
    }

    /// Writes `parts`, concatenated, as record `id`, replacing any; a crash leaves the
    /// old record or the whole new one. `durable`: synced before returning; without
    /// it, for records that are recomputed when missing.
    pub(crate) fn write(&self, id: &str, parts: &[&[u8]], durable: bool) -> Result<(), StoreError> {
        self.backend
            .put(
                &self.key(id),
                &parts.concat(),
                WriteMode::Overwrite,
                durable,
            )
            .map(|_| ())
            .map_err(StoreError::from)
    }

    /// Writes record `id` only if there is none (content-addressed records: every
    /// writer of one id writes the same bytes, so the first one wins); `Ok(false)`
    /// when it was there. `durable` as for [`RecordDir::write`].
    pub(crate) fn create(
        &self,
        id: &str,
        parts: &[&[u8]],
        durable: bool,
    ) -> Result<bool, StoreError> {
        self.backend
            .put(&self.key(id), &parts.concat(), WriteMode::Create, durable)
            .map_err(StoreError::from)
    }

    /// Removes record `id`; `Ok(false)` when there was none (a store's delete then
    /// decides from its index whether the id existed).
    pub(crate) fn remove(&self, id: &str) -> Result<bool, StoreError> {
        if !is_id(id) {
            return Ok(false);
        }
        self.backend.delete(&self.key(id)).map_err(StoreError::from)
    }
}
