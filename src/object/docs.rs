//! Small JSON documents stored by content (hand descriptions, scenes), beside the object
//! store and on the same record files ([`super::record`]).
//!
//! A stored document is one record `<dir>/<id>.json` (in the data directory or a shared
//! object store) holding its canonical JSON, where `<id>` is the first 32 hex digits of
//! its SHA-256: the same document always gets the same id, and a record whose bytes no
//! longer hash to its name is reported as corrupted, never served. Documents are small,
//! so all of them are kept in memory; on a shared store one another replica stored is
//! read through on its first use.

use super::blobs::Backend;
use super::record::{
    RecordDir, RecordKind, StoreError, io_error, is_id, lock, read, sha256, write,
};
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, RwLock};

/// Extension of a stored document's file.
const EXT: &str = "json";

/// Reads a stored file back into a validated document (the wire layer's parser, which
/// this layer cannot name); `Err` says why it no longer validates.
pub type Validate<T> = fn(&[u8]) -> Result<T, String>;

/// The result of [`DocStore::put`].
pub struct Put<T> {
    /// The content id.
    pub id: String,
    /// The document as stored.
    pub doc: Arc<T>,
    /// False when this document was stored before (same id).
    pub created: bool,
}

/// Stored documents of one kind. Share it behind an `Arc`; every method takes `&self`.
pub struct DocStore<T> {
    records: RecordDir,
    validate: Validate<T>,
    index: RwLock<BTreeMap<String, Arc<T>>>,
    /// Files that failed their check at open; kept on disk, never served.
    corrupted: Mutex<BTreeMap<String, StoreError>>,
    /// Serialises check-then-write, so two posts of one description write it once.
    write_lock: Mutex<()>,
}

/// The content id of a document and the bytes stored under it: the first 32 hex digits
/// of the SHA-256 of its canonical JSON.
pub fn doc_id<T: Serialize>(doc: &T) -> Result<(String, Vec<u8>), StoreError> {
    let bytes =
        serde_json::to_vec(doc).map_err(|e| io_error("document", format!("encoding: {e}")))?;
    let mut id = sha256(&bytes);
    id.truncate(32);
    Ok((id, bytes))
}

impl<T: Serialize> DocStore<T> {
    /// Opens the store in `backend` (`dir/`, records of `kind`), sweeping what a crash
    /// left and checking every stored file with `validate`.
    pub fn open_in(
        backend: &Arc<Backend>,
        dir: &'static str,
        kind: RecordKind,
        validate: Validate<T>,
    ) -> Result<DocStore<T>, StoreError> {
        let (records, ids) = RecordDir::open(backend, dir, EXT, kind)?;
        let mut index = BTreeMap::new();
        let mut corrupted = BTreeMap::new();
        for id in ids {
            match read_doc(&records, &id, validate) {
                Ok(d) => {
                    index.insert(id, Arc::new(d));
                }
                Err(e) => {
                    tracing::warn!(id, why = %e, "stored document cannot be read; it is not served");
                    corrupted.insert(id, e);
                }
            }
        }
        Ok(DocStore {
            records,
            validate,
            index: RwLock::new(index),
            corrupted: Mutex::new(corrupted),
            write_lock: Mutex::new(()),
        })
    }

    /// The document stored as `id`.
    pub fn get(&self, id: &str) -> Result<Arc<T>, StoreError> {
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
        let d = Arc::new(read_doc(&self.records, id, self.validate)?);
        write(&self.index).insert(id.to_owned(), d.clone());
        Ok(d)
    }

    /// Every stored document, by id. On a shared backend the backend is listed again,
    /// so documents other replicas stored are listed and deleted ones are not.
    pub fn list(&self) -> Result<Vec<(String, Arc<T>)>, StoreError> {
        if self.records.shared() {
            let ids = self.records.ids()?;
            write(&self.index).retain(|k, _| ids.contains(k));
            for id in &ids {
                let known = read(&self.index).contains_key(id);
                if known || lock(&self.corrupted).contains_key(id) {
                    continue;
                }
                match read_doc(&self.records, id, self.validate) {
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

    /// Stores a validated document under its content id; storing the same document
    /// again answers the same id with `created == false`.
    pub fn put(&self, doc: T) -> Result<Put<T>, StoreError> {
        let (id, bytes) = doc_id(&doc)?;
        let _writing = lock(&self.write_lock);
        if let Some(d) = read(&self.index).get(&id) {
            return Ok(Put {
                id,
                doc: d.clone(),
                created: false,
            });
        }
        // Content-addressed: if another replica stored it first, the bytes are the same.
        let created = self.records.create(&id, &[&bytes], true)?;
        let doc = Arc::new(doc);
        write(&self.index).insert(id.clone(), doc.clone());
        // A good copy replaces a corrupted file of the same id.
        lock(&self.corrupted).remove(&id);
        Ok(Put { id, doc, created })
    }

    /// Deletes stored document `id` (healthy or corrupted); `Ok(false)` when there was none.
    pub fn delete(&self, id: &str) -> Result<bool, StoreError> {
        let _writing = lock(&self.write_lock);
        let known = write(&self.index).remove(id).is_some();
        let bad = lock(&self.corrupted).remove(id).is_some();
        let removed = self.records.remove(id)?;
        Ok(removed || known || bad)
    }

    /// Number of stored documents.
    pub fn len(&self) -> usize {
        read(&self.index).len()
    }

    /// Whether none is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Reads and checks a stored document: its bytes hash to its name and it still validates.
fn read_doc<T>(records: &RecordDir, id: &str, validate: Validate<T>) -> Result<T, StoreError> {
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
    use serde::Deserialize;

    /// A document of the tests' own (the store is generic: hands and scenes use it).
    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct Note {
        name: String,
        widths: Vec<f64>,
    }

    fn parse(bytes: &[u8]) -> Result<Note, String> {
        serde_json::from_slice(bytes).map_err(|e| e.to_string())
    }

    fn shared(dir: &std::path::Path) -> DocStore<Note> {
        let remote = Remote::open(&format!("file://{}", dir.display())).unwrap();
        let backend = Arc::new(Backend::new(Box::new(remote), "file"));
        DocStore::open_in(&backend, "hands", RecordKind::Hand, parse).unwrap()
    }

    #[test]
    fn replicas_on_a_shared_store_see_each_others_documents() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (shared(dir.path()), shared(dir.path()));
        let note = Note {
            name: "shared-jaw".into(),
            widths: vec![0.085, 0.0],
        };
        let put = a.put(note.clone()).unwrap();
        assert!(put.created);
        // B opened before the put: a miss is read through from the store.
        assert_eq!(*b.get(&put.id).unwrap(), note);
        assert_eq!(b.list().unwrap().len(), 1);
        // The same document through B is the same record, not a second one.
        let again = b.put(note).unwrap();
        assert_eq!((again.id.as_str(), again.created), (put.id.as_str(), false));
        assert!(a.delete(&put.id).unwrap());
        assert!(b.list().unwrap().is_empty());
    }
}
