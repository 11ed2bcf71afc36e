//! The stored hand descriptions (`POST /v1/hands`), beside the object store and on the
//! same record files ([`crate::object::record`]).
//!
//! A stored hand is one record `hands/<id>.json` (in the data directory or a shared
//! object store) holding the canonical JSON of the validated description (URDF-derived
//! fields filled in), where `<id>` is the first 32 hex digits of its SHA-256: the same
//! description always gets the same id, and a record whose bytes no longer hash to its
//! name is reported as corrupted, never served. Descriptions are small, so all of them
//! are kept in memory; on a shared store one another replica stored is read through on
//! its first use. The built-ins are not stored; the service layer puts the two together.

use super::HandDescription;
use crate::object::blobs::Backend;
use crate::object::record::{
    RecordDir, RecordKind, StoreError, io_error, is_id, lock, read, sha256, write,
};
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, RwLock};

/// Extension of a stored hand's file.
const EXT: &str = "json";

/// Reads a stored file back into a validated description (the wire layer's parser,
/// which this layer cannot name); `Err` says why it no longer validates.
pub type Validate = fn(&[u8]) -> Result<HandDescription, String>;

/// The result of [`HandStore::put`].
pub struct PutHand {
    /// The content id.
    pub id: String,
    /// The description as stored.
    pub description: Arc<HandDescription>,
    /// False when this description was stored before (same id).
    pub created: bool,
}

/// The stored hands. Share it behind an `Arc`; every method takes `&self`.
pub struct HandStore {
    records: RecordDir,
    validate: Validate,
    index: RwLock<BTreeMap<String, Arc<HandDescription>>>,
    /// Files that failed their check at open; kept on disk, never served.
    corrupted: Mutex<BTreeMap<String, StoreError>>,
    /// Serialises check-then-write, so two posts of one description write it once.
    write_lock: Mutex<()>,
}

/// The content id of a description and the bytes stored under it: the first 32 hex
/// digits of the SHA-256 of its canonical JSON.
pub fn hand_id(description: &HandDescription) -> Result<(String, Vec<u8>), StoreError> {
    let bytes = serde_json::to_vec(description)
        .map_err(|e| io_error("hand description", format!("encoding: {e}")))?;
    let mut id = sha256(&bytes);
    id.truncate(32);
    Ok((id, bytes))
}

impl HandStore {
    /// Opens (creating) the store under `data_dir/hands`; see [`HandStore::open_in`].
    pub fn open(data_dir: &std::path::Path, validate: Validate) -> Result<HandStore, StoreError> {
        HandStore::open_in(&Arc::new(Backend::local(data_dir)?), validate)
    }

    /// Opens the store in `backend` (`hands/`), sweeping what a crash left and checking
    /// every stored file with `validate`.
    pub fn open_in(backend: &Arc<Backend>, validate: Validate) -> Result<HandStore, StoreError> {
        let (records, ids) = RecordDir::open(backend, "hands", EXT, RecordKind::Hand)?;
        let mut index = BTreeMap::new();
        let mut corrupted = BTreeMap::new();
        for id in ids {
            match read_hand(&records, &id, validate) {
                Ok(d) => {
                    index.insert(id, Arc::new(d));
                }
                Err(e) => {
                    tracing::warn!(id, why = %e, "stored hand cannot be read; it is not served");
                    corrupted.insert(id, e);
                }
            }
        }
        Ok(HandStore {
            records,
            validate,
            index: RwLock::new(index),
            corrupted: Mutex::new(corrupted),
            write_lock: Mutex::new(()),
        })
    }

    /// The description stored as `id`.
    pub fn get(&self, id: &str) -> Result<Arc<HandDescription>, StoreError> {
        if let Some(e) = lock(&self.corrupted).get(id) {
            return Err(e.clone());
        }
        if let Some(d) = read(&self.index).get(id).cloned() {
            return Ok(d);
        }
        if !self.records.shared() || !is_id(id) {
            return Err(self.records.not_found(id));
        }
        // Stored through another replica since this one opened.
        let d = Arc::new(read_hand(&self.records, id, self.validate)?);
        write(&self.index).insert(id.to_owned(), d.clone());
        Ok(d)
    }

    /// Every stored hand, by id. On a shared backend the backend is listed again, so
    /// hands other replicas stored are listed and deleted ones are not.
    pub fn list(&self) -> Result<Vec<(String, Arc<HandDescription>)>, StoreError> {
        if self.records.shared() {
            let ids = self.records.ids()?;
            write(&self.index).retain(|k, _| ids.contains(k));
            for id in &ids {
                let known = read(&self.index).contains_key(id);
                if known || lock(&self.corrupted).contains_key(id) {
                    continue;
                }
                match read_hand(&self.records, id, self.validate) {
                    Ok(d) => {
                        write(&self.index).insert(id.clone(), Arc::new(d));
                    }
                    Err(e @ StoreError::Unavailable(_)) => return Err(e),
                    Err(StoreError::NotFound { .. }) => {}
                    Err(e) => {
                        lock(&self.corrupted).insert(id.clone(), e);
                    }
                }
            }
        }
        Ok(read(&self.index)
            .iter()
            .map(|(id, d)| (id.clone(), d.clone()))
            .collect())
    }

    /// Stores a validated description under its content id; storing the same
    /// description again answers the same id with `created == false`.
    pub fn put(&self, description: HandDescription) -> Result<PutHand, StoreError> {
        let (id, bytes) = hand_id(&description)?;
        let _writing = lock(&self.write_lock);
        if let Some(d) = read(&self.index).get(&id) {
            return Ok(PutHand {
                id,
                description: d.clone(),
                created: false,
            });
        }
        // Content-addressed: if another replica stored it first, the bytes are the same.
        let created = self.records.create(&id, &[&bytes], true)?;
        let description = Arc::new(description);
        write(&self.index).insert(id.clone(), description.clone());
        // A good copy replaces a corrupted file of the same id.
        lock(&self.corrupted).remove(&id);
        Ok(PutHand {
            id,
            description,
            created,
        })
    }

    /// Deletes stored hand `id` (healthy or corrupted); `Ok(false)` when there was none.
    pub fn delete(&self, id: &str) -> Result<bool, StoreError> {
        let _writing = lock(&self.write_lock);
        let known = write(&self.index).remove(id).is_some();
        let bad = lock(&self.corrupted).remove(id).is_some();
        let removed = self.records.remove(id)?;
        Ok(removed || known || bad)
    }

    /// Number of stored hands.
    pub fn len(&self) -> usize {
        read(&self.index).len()
    }

    /// Whether no hand is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Reads and checks a stored hand: its bytes hash to its name and it still validates.
fn read_hand(
    records: &RecordDir,
    id: &str,
    validate: Validate,
) -> Result<HandDescription, StoreError> {
    let bytes = records.read(id)?;
    let got = sha256(&bytes);
    if !got.starts_with(id) {
        return Err(records.corrupted(
            id,
            format!(
                "the file hashes to {}, not to its name (a partial or edited file?)",
                &got[..32]
            ),
        ));
    }
    validate(&bytes).map_err(|why| records.corrupted(id, format!("no longer validates: {why}")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::object::remote::Remote;

    fn parse(bytes: &[u8]) -> Result<HandDescription, String> {
        serde_json::from_slice(bytes).map_err(|e| e.to_string())
    }

    fn shared(dir: &std::path::Path) -> HandStore {
        let remote = Remote::open(&format!("file://{}", dir.display())).unwrap();
        let backend = Arc::new(Backend::new(Box::new(remote), "file"));
        HandStore::open_in(&backend, parse).unwrap()
    }

    #[test]
    fn replicas_on_a_shared_store_see_each_others_hands() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (shared(dir.path()), shared(dir.path()));
        let mut hand = crate::hand::builtin::get("robotiq-2f-85").unwrap();
        hand.name = "shared-jaw".into();
        let put = a.put(hand.clone()).unwrap();
        assert!(put.created);
        // B opened before the put: a miss is read through from the store.
        assert_eq!(*b.get(&put.id).unwrap(), hand);
        assert_eq!(b.list().unwrap().len(), 1);
        // The same description through B is the same record, not a second one.
        let again = b.put(hand).unwrap();
        assert_eq!((again.id.as_str(), again.created), (put.id.as_str(), false));
        assert!(a.delete(&put.id).unwrap());
        assert!(b.list().unwrap().is_empty());
    }
}
