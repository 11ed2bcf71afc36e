//! The content-addressed object store.
//!
//! Each object is one record `objects/<id>.gobj` in the store's [`Backend`] (the data
//! directory, or an object store shared by replicas): a magic line, a
//! JSON header line (name, source format, units, mass, COM, file list, SHA-256
//! of the payload) and the payload, the original upload bytes, so nothing the
//! user stored is lost. A record is written whole or not at all, and only if absent,
//! so replicas uploading one object at once store it once. A record whose payload
//! hash or re-derived content id does not match is reported as corrupted and never
//! served. Prepared objects are cached in memory under a byte budget, least recently
//! used first out. On a shared backend the index is a cache too: an id it does not
//! know is read through from the backend, and a listing re-reads the backend.

use super::Limits;
use super::blobs::Backend;
use super::cache::Cache;
use super::cloud::CloudFormat;
use super::formats::{MeshFormat, ObjectFormat};
use super::gobj::{self, EXT, split};
pub use super::gobj::{ObjectMeta, StoredFile};
use super::prepared::PreparedObject;
pub use super::record::StoreError;
use super::record::{RecordDir, RecordKind, is_id, lock, read, sha256, write};
use super::upload::prepare;
pub use super::upload::{Source, Upload};
use lru::LruCache;
use std::collections::{BTreeMap, HashMap};
use std::sync::{Arc, Mutex, RwLock};
use std::time::{Duration, Instant};

/// The result of a put.
pub struct Put {
    /// The prepared object.
    pub object: Arc<PreparedObject>,
    /// Its stored header.
    pub meta: ObjectMeta,
    /// False when the same object was already stored (same id).
    pub created: bool,
}

/// On a shared backend, how long a cached object is served before the backend is asked
/// again whether it is still there (another replica may have deleted it): deletes are
/// seen within this, and a search on a cached object costs no store call in between.
const RECHECK: Duration = Duration::from_secs(5);

/// The object store. Share it behind an `Arc`; every method takes `&self`.
pub struct ObjectStore {
    pub(super) records: RecordDir,
    pub(super) limits: Limits,
    index: RwLock<BTreeMap<String, ObjectMeta>>,
    corrupted: Mutex<BTreeMap<String, StoreError>>,
    cache: Mutex<Cache>,
    /// Shared backends: when each cached object was last seen in the backend.
    seen: Mutex<HashMap<String, Instant>>,
    /// Serialises check-then-write of records (preparing runs outside it), so two
    /// concurrent uploads of one object write it once.
    write_lock: Mutex<()>,
}

impl ObjectStore {
    /// Opens (creating) the store under the directory `data_dir`; see
    /// [`ObjectStore::open_in`].
    pub fn open(
        data_dir: &std::path::Path,
        limits: Limits,
        cache_budget_bytes: usize,
    ) -> Result<Self, StoreError> {
        ObjectStore::open_in(
            &Arc::new(Backend::local(data_dir)?),
            limits,
            cache_budget_bytes,
        )
    }

    /// Opens the store in `backend` (`objects/`), sweeping what a crash left and
    /// checking every record's payload hash.
    pub fn open_in(
        backend: &Arc<Backend>,
        limits: Limits,
        cache_budget_bytes: usize,
    ) -> Result<Self, StoreError> {
        let (records, ids) = RecordDir::open(backend, "objects", EXT, RecordKind::Object)?;
        let store = ObjectStore {
            records,
            limits,
            index: RwLock::new(BTreeMap::new()),
            corrupted: Mutex::new(BTreeMap::new()),
            cache: Mutex::new(Cache {
                lru: LruCache::unbounded(),
                bytes: 0,
                budget: cache_budget_bytes,
            }),
            seen: Mutex::new(HashMap::new()),
            write_lock: Mutex::new(()),
        };
        let mut index = BTreeMap::new();
        for id in ids {
            let id = id.as_str();
            match gobj::read_record(&store.records, id) {
                Ok((meta, _)) => {
                    index.insert(id.to_string(), meta);
                }
                Err(e) => {
                    lock(&store.corrupted).insert(id.to_string(), e);
                }
            }
        }
        *write(&store.index) = index;
        Ok(store)
    }

    /// Loads, prepares and stores an upload. Uploading the same object again
    /// returns the same id with `created == false`.
    pub fn put(&self, upload: &Upload) -> Result<Put, StoreError> {
        let mut obj = prepare(upload, &self.limits)?;
        obj.set_mass_properties(upload.mass, upload.com)?;
        let id = obj.id.clone();
        let _writing = lock(&self.write_lock);
        if let Some(meta) = read(&self.index).get(&id).cloned() {
            // The same geometry stored before, perhaps under another name: the name is
            // metadata, not content, and the stored record's stays.
            obj.name = meta.name.clone();
            let obj = Arc::new(obj);
            lock(&self.seen).insert(id.clone(), Instant::now());
            lock(&self.cache).insert(obj.clone());
            return Ok(Put {
                object: obj,
                meta,
                created: false,
            });
        }
        let mesh_name;
        let files: Vec<(&str, &[u8])> = match &upload.source {
            Source::Mesh { format, bytes } => {
                mesh_name = format!("upload.{format}");
                vec![(mesh_name.as_str(), bytes.as_slice())]
            }
            Source::Urdf { files, .. }
            | Source::MeshBundle { files, .. }
            | Source::Cloud { files, .. } => files
                .iter()
                .map(|(k, v)| (k.as_str(), v.as_slice()))
                .collect(),
        };
        let mut body = Vec::with_capacity(files.iter().map(|f| f.1.len()).sum());
        for (_, b) in &files {
            body.extend_from_slice(b);
        }
        let meta = ObjectMeta {
            id: id.clone(),
            name: upload.name.clone(),
            format: match &upload.source {
                Source::Mesh { format, .. } => ObjectFormat::Mesh(*format),
                Source::MeshBundle { files, main } => ObjectFormat::Mesh(
                    main.as_deref()
                        .or_else(|| {
                            files
                                .keys()
                                .find(|k| MeshFormat::from_path(k).is_ok())
                                .map(String::as_str)
                        })
                        .and_then(|m| MeshFormat::from_path(m).ok())
                        .unwrap_or(MeshFormat::Gltf),
                ),
                Source::Urdf { .. } => ObjectFormat::Urdf,
                Source::Cloud { format, .. } => match format {
                    Some(CloudFormat::Pcd) => ObjectFormat::Pcd,
                    Some(CloudFormat::Xyz) => ObjectFormat::Xyz,
                    Some(CloudFormat::Ply) => ObjectFormat::Mesh(MeshFormat::Ply),
                    None => ObjectFormat::Depth,
                },
            },
            cloud: match &upload.source {
                Source::Cloud { params, .. } => Some(params.clone()),
                _ => None,
            },
            units: upload.units,
            mass: upload.mass,
            com: upload.com.map(|c| [c.x, c.y, c.z]),
            crease_angle_deg: upload.crease_angle_deg,
            urdf_path: match &upload.source {
                Source::Urdf { urdf_path, .. } => urdf_path.clone(),
                Source::MeshBundle { main, .. } => main.clone(),
                Source::Mesh { .. } | Source::Cloud { .. } => None,
            },
            surface: upload.surface,
            triangle_count: obj.triangle_count(),
            files: files
                .iter()
                .map(|(p, b)| StoredFile {
                    path: p.to_string(),
                    len: b.len(),
                    sha256: sha256(b),
                })
                .collect(),
            payload_sha256: sha256(&body),
            created: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
        };
        let obj = Arc::new(obj);
        let written = gobj::write_record(&self.records, &meta, &body)?;
        // Another replica stored it first: serve its header, as a later upload would.
        let meta = match written {
            true => meta,
            false => gobj::read_record(&self.records, &id).map(|(m, _)| m)?,
        };
        let mut index = write(&self.index);
        let created = written && !index.contains_key(&id);
        let meta = index.entry(id.clone()).or_insert(meta).clone();
        drop(index);
        lock(&self.corrupted).remove(&id);
        lock(&self.seen).insert(id.clone(), Instant::now());
        lock(&self.cache).insert(obj.clone());
        Ok(Put {
            object: obj,
            meta,
            created,
        })
    }

    /// The prepared object `id` (an upload; the built-ins are not stored), from the cache or re-derived
    /// from its record, which must hash to `id`.
    pub fn get(&self, id: &str) -> Result<Arc<PreparedObject>, StoreError> {
        if !is_id(id) {
            return Err(self.records.not_found(id));
        }
        let cached = lock(&self.cache).lru.get(id).cloned();
        if let Some(obj) = cached {
            if !self.records.shared() {
                return Ok(obj);
            }
            let fresh = lock(&self.seen)
                .get(id)
                .is_some_and(|t| t.elapsed() < RECHECK);
            // A store that does not answer does not stop searches on what is cached:
            // the content cannot have changed under its id, only been deleted.
            if fresh || !matches!(self.records.exists(id), Ok(false)) {
                lock(&self.seen).insert(id.to_owned(), Instant::now());
                return Ok(obj);
            }
            // Deleted through another replica.
            lock(&self.cache).remove(id);
            lock(&self.seen).remove(id);
            write(&self.index).remove(id);
            return Err(self.records.not_found(id));
        }
        if let Some(e) = lock(&self.corrupted).get(id) {
            return Err(e.clone());
        }
        if !read(&self.index).contains_key(id) && !self.records.shared() {
            return Err(self.records.not_found(id));
        }
        match gobj::read_record(&self.records, id)
            .and_then(|(meta, payload)| Ok((meta.clone(), self.rebuild(&meta, &payload)?)))
        {
            Ok((meta, obj)) => {
                let obj = Arc::new(obj);
                write(&self.index).insert(id.to_owned(), meta);
                lock(&self.seen).insert(id.to_owned(), Instant::now());
                lock(&self.cache).insert(obj.clone());
                Ok(obj)
            }
            Err(
                e @ (StoreError::Io { .. }
                | StoreError::Full { .. }
                | StoreError::Unavailable(_)
                | StoreError::NotFound { .. }),
            ) => Err(e),
            Err(e) => {
                write(&self.index).remove(id);
                lock(&self.corrupted).insert(id.to_string(), e.clone());
                Err(e)
            }
        }
    }

    /// The header of stored object `id` (read through on a shared backend).
    pub fn meta(&self, id: &str) -> Result<Option<ObjectMeta>, StoreError> {
        if let Some(meta) = read(&self.index).get(id).cloned() {
            return Ok(Some(meta));
        }
        if !self.records.shared() || !is_id(id) {
            return Ok(None);
        }
        match gobj::read_record(&self.records, id) {
            Ok((meta, _)) => {
                write(&self.index).insert(id.to_owned(), meta.clone());
                Ok(Some(meta))
            }
            Err(StoreError::NotFound { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// The original upload bytes of `id`: (path, bytes) per file.
    pub fn original(&self, id: &str) -> Result<Vec<(String, Vec<u8>)>, StoreError> {
        if let Some(e) = lock(&self.corrupted).get(id) {
            return Err(e.clone());
        }
        let (meta, payload) = gobj::read_record(&self.records, id)?;
        Ok(split(&meta, &payload))
    }

    /// Every healthy stored object, by id. On a shared backend the backend is listed
    /// again: objects other replicas stored join the index, deleted ones leave it.
    pub fn list(&self) -> Result<Vec<ObjectMeta>, StoreError> {
        if self.records.shared() {
            let ids = self.records.ids()?;
            let known: Vec<String> = read(&self.index).keys().cloned().collect();
            for gone in known.iter().filter(|k| !ids.contains(k)) {
                write(&self.index).remove(gone);
                lock(&self.cache).remove(gone);
            }
            for id in ids.iter().filter(|i| !known.contains(i)) {
                if lock(&self.corrupted).contains_key(id) {
                    continue;
                }
                match gobj::read_record(&self.records, id) {
                    Ok((meta, _)) => {
                        write(&self.index).insert(id.clone(), meta);
                    }
                    Err(e @ StoreError::Unavailable(_)) => return Err(e),
                    Err(StoreError::NotFound { .. }) => {}
                    Err(e) => {
                        lock(&self.corrupted).insert(id.clone(), e);
                    }
                }
            }
        }
        Ok(read(&self.index).values().cloned().collect())
    }

    /// The objects this replica knows now, without asking the backend (for metrics).
    pub fn indexed(&self) -> Vec<ObjectMeta> {
        read(&self.index).values().cloned().collect()
    }

    /// Records that failed their integrity check (id, reason); they are not listed or served.
    pub fn corrupted(&self) -> Vec<(String, String)> {
        lock(&self.corrupted)
            .iter()
            .map(|(k, v)| (k.clone(), v.to_string()))
            .collect()
    }

    /// Deletes object `id` (healthy or corrupted); `Ok(false)` when there was none.
    pub fn delete(&self, id: &str) -> Result<bool, StoreError> {
        if !is_id(id) {
            return Ok(false);
        }
        let known = write(&self.index).remove(id).is_some();
        let bad = lock(&self.corrupted).remove(id).is_some();
        lock(&self.cache).remove(id);
        lock(&self.seen).remove(id);
        let removed = self.records.remove(id)?;
        Ok(removed || known || bad)
    }

    /// Bytes the cache holds now.
    pub fn cached_bytes(&self) -> usize {
        lock(&self.cache).bytes
    }

    /// Ids the cache holds now.
    pub fn cached_ids(&self) -> Vec<String> {
        lock(&self.cache)
            .lru
            .iter()
            .map(|(k, _)| k.clone())
            .collect()
    }
}
