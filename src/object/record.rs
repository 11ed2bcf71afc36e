//! What the object store and the hand store share: a directory of content-addressed
//! records, each `<id>.<ext>` where `<id>` is 32 hex digits of a SHA-256, written so
//! that a crash leaves a whole record or none, and the one error type both stores
//! answer with.

use super::error::LoadError;
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// Names of writes in progress start with this; they are swept on open.
const TMP_PREFIX: &str = ".tmp-";

/// What a store holds, for its messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordKind {
    /// Uploaded objects (`DATA/objects`).
    Object,
    /// Stored hand descriptions (`DATA/hands`).
    Hand,
    /// Batch jobs (`DATA/jobs`).
    Job,
    /// Finished job items, by request hash (`DATA/results`).
    Result,
}

impl RecordKind {
    fn noun(self) -> &'static str {
        match self {
            RecordKind::Object => "object",
            RecordKind::Hand => "hand",
            RecordKind::Job => "job",
            RecordKind::Result => "job result",
        }
    }

    fn remedy(self) -> &'static str {
        match self {
            RecordKind::Object => "delete it and upload it again",
            RecordKind::Hand => "delete it and store it again",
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
            other => other.to_string(),
        }
    }
}

/// The I/O failure of `path`.
pub(crate) fn io_error(path: &Path, e: impl std::fmt::Display) -> StoreError {
    StoreError::Io {
        path: path.display().to_string(),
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

/// One store's directory of `<id>.<ext>` records.
pub(crate) struct RecordDir {
    dir: PathBuf,
    ext: &'static str,
    kind: RecordKind,
    tmp_seq: AtomicU64,
}

impl RecordDir {
    /// Opens (creating) `data_dir/<sub>` and removes the temp files of writes that
    /// never finished (they were never listed, so they go); answers the directory and
    /// the ids of its records, in directory order.
    pub(crate) fn open(
        data_dir: &Path,
        sub: &str,
        ext: &'static str,
        kind: RecordKind,
    ) -> Result<(RecordDir, Vec<String>), StoreError> {
        let dir = data_dir.join(sub);
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
        let suffix = format!(".{ext}");
        let mut ids = Vec::new();
        let entries = std::fs::read_dir(&dir).map_err(|e| io_error(&dir, e))?;
        for entry in entries {
            let entry = entry.map_err(|e| io_error(&dir, e))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with(TMP_PREFIX) {
                let _ = std::fs::remove_file(entry.path());
            } else if let Some(id) = name.strip_suffix(&suffix) {
                ids.push(id.to_owned());
            }
        }
        let records = RecordDir {
            dir,
            ext,
            kind,
            tmp_seq: AtomicU64::new(0),
        };
        Ok((records, ids))
    }

    /// The file of record `id`.
    pub(crate) fn path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.{}", self.ext))
    }

    /// The bytes of record `id` as they are on disk (`id` must be a content id).
    pub(crate) fn read(&self, id: &str) -> Result<Vec<u8>, StoreError> {
        if !is_id(id) {
            return Err(self.corrupted(id, "the file name is not a content id".into()));
        }
        let path = self.path(id);
        std::fs::read(&path).map_err(|e| io_error(&path, e))
    }

    /// Record `id`, failed its check for `reason`.
    pub(crate) fn corrupted(&self, id: &str, reason: String) -> StoreError {
        StoreError::Corrupted {
            kind: self.kind,
            id: id.to_owned(),
            path: self.path(id).display().to_string(),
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

    /// Writes `parts`, concatenated, as record `id`, so that a crash leaves either the
    /// old file or the whole new one: into a temp file in the same directory (a rename
    /// cannot cross file systems), synced, renamed over the record, then the directory
    /// synced so the rename itself is durable. On failure the temp file is removed.
    pub(crate) fn write(&self, id: &str, parts: &[&[u8]]) -> Result<(), StoreError> {
        self.write_parts(id, parts, true)
    }

    /// Writes record `id` as [`RecordDir::write`] does but without syncing: for records
    /// that are derived and recomputed when missing (a job's item results), where a
    /// stop may lose the newest ones but never leaves a partial one under its name.
    pub(crate) fn write_cache(&self, id: &str, parts: &[&[u8]]) -> Result<(), StoreError> {
        self.write_parts(id, parts, false)
    }

    /// Temp file, rename; with `durable`, the file synced before the rename and the
    /// directory after it.
    fn write_parts(&self, id: &str, parts: &[&[u8]], durable: bool) -> Result<(), StoreError> {
        let tmp = self.dir.join(format!(
            "{TMP_PREFIX}{}-{}-{id}",
            std::process::id(),
            self.tmp_seq.fetch_add(1, Ordering::Relaxed)
        ));
        let path = self.path(id);
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            for part in parts {
                f.write_all(part)?;
            }
            if durable {
                f.sync_all()?;
            }
            std::fs::rename(&tmp, &path)?;
            if durable && let Ok(d) = std::fs::File::open(&self.dir) {
                let _ = d.sync_all();
            }
            Ok(())
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io_error(&path, e)
        })
    }

    /// Removes record `id`'s file; `Ok(false)` when there was none (a store's delete
    /// then decides from its index whether the id existed).
    pub(crate) fn remove(&self, id: &str) -> Result<bool, StoreError> {
        if !is_id(id) {
            return Ok(false);
        }
        let path = self.path(id);
        match std::fs::remove_file(&path) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(io_error(&path, e)),
        }
    }
}
