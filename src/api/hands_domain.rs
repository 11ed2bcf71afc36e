//! The hands behind `/v1/hands` and behind every `hand` reference of a request: the
//! built-ins (`builtin:NAME`) and the descriptions stored with `POST /v1/hands`.
//!
//! A stored hand is one file `DATA/hands/<id>.json` holding the canonical JSON of the
//! validated description (URDF-derived fields filled in), where `<id>` is the first 32
//! hex digits of that file's SHA-256: the same description always gets the same id, and
//! a file whose bytes no longer hash to its name is reported as corrupted, never served.
//! Files are written with the object store's atomic write (temp file, sync, rename), so
//! a crash leaves a whole description or none; temp files left by a crash are swept on
//! open. Descriptions are small, so all of them are kept in memory.

use super::error::ApiError;
use super::models::HandSummary;
use crate::hand::{HandDescription, builtin};
use crate::object::record::{
    TMP_PREFIX, is_id, remove_if_present, sha256, sweep_ids, write_atomic,
};
use crate::wire::WireError;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, RwLock};

/// Prefix of built-in hand ids.
pub const BUILTIN_HAND_PREFIX: &str = "builtin:";

/// Extension of a stored hand's file.
const EXT: &str = "json";

/// The result of [`Hands::put`].
pub struct PutHand {
    /// The content id.
    pub id: String,
    /// The validated description as stored.
    pub description: Arc<HandDescription>,
    /// False when this description was stored before (same id).
    pub created: bool,
}

/// The built-in and stored hands. Share it behind an `Arc`; every method takes `&self`.
pub struct Hands {
    /// `None`: the built-ins only (the CLI without `--data-dir`).
    store: Option<HandStore>,
}

struct HandStore {
    dir: PathBuf,
    index: RwLock<BTreeMap<String, Arc<HandDescription>>>,
    /// Files that failed their check at open (id -> why); kept on disk, never served.
    corrupted: Mutex<BTreeMap<String, String>>,
    tmp_seq: AtomicU64,
    /// Serialises check-then-write, so two posts of one description write it once.
    write_lock: Mutex<()>,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

fn io_err(path: &Path, e: std::io::Error) -> ApiError {
    ApiError::Internal(format!("hand store I/O on {}: {e}", path.display()))
}

/// The content id of a validated description: the first 32 hex digits of the SHA-256
/// of its canonical JSON (the bytes [`Hands::put`] stores).
pub fn hand_id(description: &HandDescription) -> Result<(String, Vec<u8>), ApiError> {
    let bytes = serde_json::to_vec(description)
        .map_err(|e| ApiError::Internal(format!("serialising a hand: {e}")))?;
    let mut id = sha256(&bytes);
    id.truncate(32);
    Ok((id, bytes))
}

impl Hands {
    /// Opens (creating) the store under `data_dir/hands`, sweeping temp files left by a
    /// crash and checking every stored file (`None`: the built-ins only).
    pub fn open(data_dir: Option<&Path>) -> Result<Hands, ApiError> {
        let Some(data_dir) = data_dir else {
            return Ok(Hands { store: None });
        };
        let dir = data_dir.join("hands");
        std::fs::create_dir_all(&dir).map_err(|e| io_err(&dir, e))?;
        let mut index = BTreeMap::new();
        let mut corrupted = BTreeMap::new();
        for id in sweep_ids(&dir, EXT).map_err(|e| io_err(&dir, e))? {
            let id = id.as_str();
            match read_hand(&dir.join(format!("{id}.{EXT}")), id) {
                Ok(d) => {
                    index.insert(id.to_owned(), Arc::new(d));
                }
                Err(why) => {
                    tracing::warn!(id, %why, "stored hand is corrupted; it is not served");
                    corrupted.insert(id.to_owned(), why);
                }
            }
        }
        Ok(Hands {
            store: Some(HandStore {
                dir,
                index: RwLock::new(index),
                corrupted: Mutex::new(corrupted),
                tmp_seq: AtomicU64::new(0),
                write_lock: Mutex::new(()),
            }),
        })
    }

    /// The hand `reference` names (`builtin:NAME` or the id of a stored hand), for a
    /// request field at `pointer`; an unknown one is a not-found error at `pointer`
    /// naming the reference and where hands come from.
    pub fn resolve(&self, reference: &str, pointer: &str) -> Result<HandDescription, ApiError> {
        match self.find(reference) {
            Ok(d) => Ok((*d).clone()),
            Err(ApiError::HandNotFound { .. }) => Err(WireError::not_found(
                pointer,
                format!(
                    "no hand {reference:?}; GET /v1/hands lists them: the built-ins \
                     (builtin:{}) and the hands stored with POST /v1/hands",
                    builtin::NAMES.join(", builtin:")
                ),
            )
            .into()),
            Err(e) => Err(e),
        }
    }

    /// The description of hand `id` (`builtin:NAME` or a stored id).
    pub fn get(&self, id: &str) -> Result<Arc<HandDescription>, ApiError> {
        self.find(id)
    }

    fn find(&self, id: &str) -> Result<Arc<HandDescription>, ApiError> {
        let not_found = || ApiError::HandNotFound { id: id.to_owned() };
        if id.starts_with(BUILTIN_HAND_PREFIX) {
            return builtin::get(id).map(Arc::new).ok_or_else(not_found);
        }
        let store = self.store.as_ref().ok_or_else(not_found)?;
        if let Some(why) = lock(&store.corrupted).get(id) {
            return Err(ApiError::Corrupted {
                detail: format!(
                    "stored hand {id:?} failed its integrity check; delete it and store it again"
                ),
                cause: format!("stored hand {id:?}: {why}"),
            });
        }
        store
            .index
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .get(id)
            .cloned()
            .ok_or_else(not_found)
    }

    /// Every hand, sorted by id: the built-ins (`builtin:NAME`) and the stored ones.
    pub fn list(&self) -> Vec<HandSummary> {
        let mut out: Vec<HandSummary> = builtin::NAMES
            .iter()
            .filter_map(|n| builtin::get(n).map(|d| HandSummary::of(&format!("builtin:{n}"), &d)))
            .collect();
        if let Some(store) = &self.store {
            let index = store.index.read().unwrap_or_else(|p| p.into_inner());
            out.extend(index.iter().map(|(id, d)| HandSummary::of(id, d)));
        }
        out.sort_by(|a, b| a.id.cmp(&b.id));
        out
    }

    /// Stores a validated description under its content id; storing the same
    /// description again answers the same id with `created == false`.
    pub fn put(&self, description: HandDescription) -> Result<PutHand, ApiError> {
        let store = self.store.as_ref().ok_or_else(|| {
            ApiError::Internal("storing hands needs a data directory (--data-dir)".to_owned())
        })?;
        let (id, bytes) = hand_id(&description)?;
        let _writing = lock(&store.write_lock);
        if let Some(d) = store
            .index
            .read()
            .unwrap_or_else(|p| p.into_inner())
            .get(&id)
        {
            return Ok(PutHand {
                id,
                description: d.clone(),
                created: false,
            });
        }
        let tmp = store.dir.join(format!(
            "{TMP_PREFIX}{}-{}-{id}",
            std::process::id(),
            store.tmp_seq.fetch_add(1, Ordering::Relaxed)
        ));
        let path = store.dir.join(format!("{id}.{EXT}"));
        write_atomic(&tmp, &path, &[&bytes]).map_err(|e| io_err(&path, e))?;
        let description = Arc::new(description);
        store
            .index
            .write()
            .unwrap_or_else(|p| p.into_inner())
            .insert(id.clone(), description.clone());
        // A good copy replaces a corrupted file of the same id.
        lock(&store.corrupted).remove(&id);
        Ok(PutHand {
            id,
            description,
            created: true,
        })
    }

    /// Deletes stored hand `id` (healthy or corrupted). Built-ins are refused with
    /// [`ApiError::ReadOnly`]; an unknown id is [`ApiError::HandNotFound`].
    pub fn delete(&self, id: &str) -> Result<(), ApiError> {
        let not_found = || ApiError::HandNotFound { id: id.to_owned() };
        if let Some(name) = id.strip_prefix(BUILTIN_HAND_PREFIX) {
            if builtin::NAMES.contains(&name) {
                return Err(ApiError::ReadOnly { id: id.to_owned() });
            }
            return Err(not_found());
        }
        let store = match &self.store {
            Some(s) if is_id(id) => s,
            _ => return Err(not_found()),
        };
        let _writing = lock(&store.write_lock);
        let known = store
            .index
            .write()
            .unwrap_or_else(|p| p.into_inner())
            .remove(id)
            .is_some();
        let bad = lock(&store.corrupted).remove(id).is_some();
        let path = store.dir.join(format!("{id}.{EXT}"));
        let removed = remove_if_present(&path).map_err(|e| io_err(&path, e))?;
        if removed || known || bad {
            Ok(())
        } else {
            Err(not_found())
        }
    }

    /// Number of stored hands (built-ins not counted).
    pub fn stored(&self) -> usize {
        self.store.as_ref().map_or(0, |s| {
            s.index.read().unwrap_or_else(|p| p.into_inner()).len()
        })
    }
}

/// Reads and checks a stored hand: its bytes hash to its name and it still validates.
fn read_hand(path: &Path, id: &str) -> Result<HandDescription, String> {
    if !is_id(id) {
        return Err("the file name is not a content id".into());
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let got = sha256(&bytes);
    if !got.starts_with(id) {
        return Err(format!(
            "{} hashes to {}, not to its name (a partial or edited file?)",
            path.display(),
            &got[..32]
        ));
    }
    HandDescription::from_json(&bytes)
        .map_err(|e| format!("{} no longer validates: {e}", path.display()))
}
