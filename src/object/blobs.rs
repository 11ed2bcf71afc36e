//! Where records are kept: a flat namespace of keys such as `objects/<id>.gobj`, in a
//! local directory (the default, [`LocalDir`]) or in any object store
//! (`--store s3://…`, [`super::remote::Remote`]). Every call is timed and counted for
//! `/metrics` by [`Backend`].

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// How a put treats a key that is already there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WriteMode {
    /// Write only if absent (content-addressed records: the first writer wins, and
    /// two replicas writing one record cannot tear it).
    Create,
    /// Replace it.
    Overwrite,
}

/// A backend call that failed.
#[derive(Clone, Debug, thiserror::Error)]
pub enum BlobError {
    /// A local file or directory could not be read or written.
    #[error("store I/O on {path}: {message}")]
    Io {
        /// The file or directory.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The disk (or the user's quota) is full: the write was not made, and what was
    /// stored before is untouched.
    #[error("store full on {path}: {message}")]
    Full {
        /// The file that could not be written.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The remote store did not answer in time, or refused the call.
    #[error("the object store {store} is unavailable: {message}")]
    Unavailable {
        /// The store's URL (without credentials).
        store: String,
        /// What the client said.
        message: String,
    },
}

/// A place to keep records. Keys are `/`-separated and never start with `/`.
pub trait Blobs: Send + Sync {
    /// The names (the part after `dir/`) of the records directly under `dir`.
    fn names(&self, dir: &str) -> Result<Vec<String>, BlobError>;
    /// The bytes at `key`; `None` when there are none.
    fn get(&self, key: &str) -> Result<Option<Vec<u8>>, BlobError>;
    /// Writes `bytes` at `key`; `Ok(false)` when `mode` is [`WriteMode::Create`] and
    /// the key was already there (nothing written). `durable`: synced before the call
    /// returns (a local directory; an object store acknowledges only durable writes).
    fn put(
        &self,
        key: &str,
        bytes: &[u8],
        mode: WriteMode,
        durable: bool,
    ) -> Result<bool, BlobError>;
    /// Removes `key`; `Ok(false)` when there was nothing.
    fn delete(&self, key: &str) -> Result<bool, BlobError>;
    /// Whether `key` is there, without reading it.
    fn exists(&self, key: &str) -> Result<bool, BlobError>;
    /// Whether the store answers (for `/readyz`).
    fn ping(&self) -> Result<(), BlobError>;
    /// Where `key` is, for an operator's log (a path, or a URL without credentials).
    fn locate(&self, key: &str) -> String;
    /// Whether other processes may write here too (an object store shared by
    /// replicas): then a store reads through on a miss instead of trusting its index.
    fn shared(&self) -> bool;
    /// Removes what writes cut short by a crash left under `dir` (a local directory's
    /// temp files); nothing for an object store, whose puts are atomic.
    fn sweep(&self, _dir: &str) {}
}

/// Upper bounds of the store latency histogram, seconds.
pub const LATENCY_BUCKETS: [f64; 10] = [
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.5, 2.5,
];

/// Counters of one backend's calls, for `/metrics`.
#[derive(Default)]
pub struct BlobStats {
    /// Calls, failed ones included.
    pub calls: AtomicU64,
    /// Failed calls.
    pub errors: AtomicU64,
    /// Microseconds spent in calls.
    pub micros: AtomicU64,
    /// Calls per latency bucket (not cumulative).
    pub buckets: [AtomicU64; LATENCY_BUCKETS.len()],
}

/// A backend with its counters. Shared by the stores and the job queue.
pub struct Backend {
    blobs: Box<dyn Blobs>,
    /// Its counters.
    pub stats: BlobStats,
    /// `local` or the URL's scheme, for the metrics' label.
    pub kind: &'static str,
}

impl Backend {
    /// A backend over `blobs`, labelled `kind`.
    pub fn new(blobs: Box<dyn Blobs>, kind: &'static str) -> Backend {
        Backend {
            blobs,
            stats: BlobStats::default(),
            kind,
        }
    }

    /// The local directory `root` (created when missing).
    pub fn local(root: &Path) -> Result<Backend, BlobError> {
        std::fs::create_dir_all(root).map_err(|e| io(root, e))?;
        Ok(Backend::new(
            Box::new(LocalDir {
                root: root.to_path_buf(),
                tmp_seq: AtomicU64::new(0),
            }),
            "local",
        ))
    }

    fn timed<T>(
        &self,
        call: impl FnOnce(&dyn Blobs) -> Result<T, BlobError>,
    ) -> Result<T, BlobError> {
        let start = Instant::now();
        let out = call(self.blobs.as_ref());
        let secs = start.elapsed().as_secs_f64();
        let s = &self.stats;
        s.calls.fetch_add(1, Ordering::Relaxed);
        s.micros.fetch_add((secs * 1e6) as u64, Ordering::Relaxed);
        if out.is_err() {
            s.errors.fetch_add(1, Ordering::Relaxed);
        }
        if let Some(i) = LATENCY_BUCKETS.iter().position(|&b| secs <= b) {
            s.buckets[i].fetch_add(1, Ordering::Relaxed);
        }
        out
    }

    /// [`Blobs::names`], timed.
    pub fn names(&self, dir: &str) -> Result<Vec<String>, BlobError> {
        self.timed(|b| b.names(dir))
    }
    /// [`Blobs::get`], timed.
    pub fn get(&self, key: &str) -> Result<Option<Vec<u8>>, BlobError> {
        self.timed(|b| b.get(key))
    }
    /// [`Blobs::put`], timed.
    pub fn put(
        &self,
        key: &str,
        bytes: &[u8],
        mode: WriteMode,
        durable: bool,
    ) -> Result<bool, BlobError> {
        self.timed(|b| b.put(key, bytes, mode, durable))
    }
    /// [`Blobs::delete`], timed.
    pub fn delete(&self, key: &str) -> Result<bool, BlobError> {
        self.timed(|b| b.delete(key))
    }
    /// [`Blobs::exists`], timed.
    pub fn exists(&self, key: &str) -> Result<bool, BlobError> {
        self.timed(|b| b.exists(key))
    }
    /// [`Blobs::ping`], timed.
    pub fn ping(&self) -> Result<(), BlobError> {
        self.timed(|b| b.ping())
    }
    /// [`Blobs::locate`].
    pub fn locate(&self, key: &str) -> String {
        self.blobs.locate(key)
    }
    /// [`Blobs::shared`].
    pub fn shared(&self) -> bool {
        self.blobs.shared()
    }
    /// [`Blobs::sweep`].
    pub fn sweep(&self, dir: &str) {
        self.blobs.sweep(dir)
    }
}

/// Names of local writes in progress start with this; they are swept on open.
const TMP_PREFIX: &str = ".tmp-";

fn io(path: &Path, e: std::io::Error) -> BlobError {
    let (path, message) = (path.display().to_string(), e.to_string());
    match e.kind() {
        std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded => {
            BlobError::Full { path, message }
        }
        _ => BlobError::Io { path, message },
    }
}

/// Records as files under a directory: `root/<key>`.
pub struct LocalDir {
    root: PathBuf,
    tmp_seq: AtomicU64,
}

impl LocalDir {
    fn path(&self, key: &str) -> PathBuf {
        self.root.join(key)
    }
}

impl Blobs for LocalDir {
    fn names(&self, dir: &str) -> Result<Vec<String>, BlobError> {
        let dir = self.path(dir);
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
        let mut names = Vec::new();
        for entry in std::fs::read_dir(&dir).map_err(|e| io(&dir, e))? {
            let name = entry.map_err(|e| io(&dir, e))?.file_name();
            let name = name.to_string_lossy();
            if !name.starts_with(TMP_PREFIX) {
                names.push(name.into_owned());
            }
        }
        Ok(names)
    }

    fn get(&self, key: &str) -> Result<Option<Vec<u8>>, BlobError> {
        let path = self.path(key);
        match std::fs::read(&path) {
            Ok(b) => Ok(Some(b)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(e) => Err(io(&path, e)),
        }
    }

    /// Into a temp file in the same directory (a rename cannot cross file systems),
    /// synced when durable, then renamed over the record (`Overwrite`) or hard-linked
    /// to its name, which fails if the name exists (`Create`: atomic even between
    /// processes), then the directory synced so the new name is durable. A crash leaves
    /// the old record or the whole new one; the temp file is removed on failure.
    fn put(
        &self,
        key: &str,
        bytes: &[u8],
        mode: WriteMode,
        durable: bool,
    ) -> Result<bool, BlobError> {
        let path = self.path(key);
        let dir = path.parent().unwrap_or(&self.root).to_path_buf();
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(
            "{TMP_PREFIX}{}-{}-{name}",
            std::process::id(),
            self.tmp_seq.fetch_add(1, Ordering::Relaxed)
        ));
        let write = || -> std::io::Result<bool> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(bytes)?;
            if durable {
                f.sync_all()?;
            }
            let created = match mode {
                WriteMode::Overwrite => {
                    std::fs::rename(&tmp, &path)?;
                    true
                }
                WriteMode::Create => {
                    let linked = match std::fs::hard_link(&tmp, &path) {
                        Ok(()) => true,
                        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => false,
                        Err(e) => return Err(e),
                    };
                    std::fs::remove_file(&tmp)?;
                    linked
                }
            };
            if durable
                && created
                && let Ok(d) = std::fs::File::open(&dir)
            {
                let _ = d.sync_all();
            }
            Ok(created)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            io(&path, e)
        })
    }

    fn delete(&self, key: &str) -> Result<bool, BlobError> {
        let path = self.path(key);
        match std::fs::remove_file(&path) {
            Ok(()) => Ok(true),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(false),
            Err(e) => Err(io(&path, e)),
        }
    }

    fn exists(&self, key: &str) -> Result<bool, BlobError> {
        let path = self.path(key);
        path.try_exists().map_err(|e| io(&path, e))
    }

    fn ping(&self) -> Result<(), BlobError> {
        std::fs::metadata(&self.root)
            .map(|_| ())
            .map_err(|e| io(&self.root, e))
    }

    fn locate(&self, key: &str) -> String {
        self.path(key).display().to_string()
    }

    fn shared(&self) -> bool {
        false
    }

    fn sweep(&self, dir: &str) {
        let dir = self.path(dir);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            return;
        };
        for entry in entries.flatten() {
            if entry.file_name().to_string_lossy().starts_with(TMP_PREFIX) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn create_writes_once_and_overwrite_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let b = Backend::local(dir.path()).unwrap();
        assert!(b.put("k/a.json", b"one", WriteMode::Create, true).unwrap());
        assert!(!b.put("k/a.json", b"two", WriteMode::Create, false).unwrap());
        assert_eq!(b.get("k/a.json").unwrap().unwrap(), b"one");
        b.put("k/a.json", b"three", WriteMode::Overwrite, true)
            .unwrap();
        assert_eq!(b.get("k/a.json").unwrap().unwrap(), b"three");
        assert_eq!(b.names("k").unwrap(), vec!["a.json".to_owned()]);
        assert!(b.delete("k/a.json").unwrap());
        assert!(!b.delete("k/a.json").unwrap());
        assert_eq!(b.get("k/a.json").unwrap(), None);
        assert_eq!(b.stats.calls.load(Ordering::Relaxed), 9);
    }

    #[test]
    fn sweep_removes_temp_files_only() {
        let dir = tempfile::tempdir().unwrap();
        let b = Backend::local(dir.path()).unwrap();
        b.put("k/a.json", b"x", WriteMode::Create, false).unwrap();
        std::fs::write(dir.path().join("k/.tmp-1-2-b.json"), b"half").unwrap();
        assert_eq!(b.names("k").unwrap(), vec!["a.json".to_owned()]);
        b.sweep("k");
        assert!(!dir.path().join("k/.tmp-1-2-b.json").exists());
        assert!(dir.path().join("k/a.json").exists());
    }
}
