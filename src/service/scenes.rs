//! The scenes behind `/v1/scenes` and behind every `scene` of a request: stored scenes
//! (content-addressed documents in the same store as objects and hands, so every
//! replica sees them), their resolved form (meshes looked up, clouds voxelised) kept
//! in memory once built, and the scene of one request placed around its object.

use super::error::Error;
use super::lookup::{self, Catalog, Failure, Lookup};
use crate::object::PreparedObject;
use crate::object::blobs::Backend;
use crate::object::docs::{DocStore, Put};
use crate::object::record::RecordKind;
use crate::scene::{Placed, Scene};
use crate::wire::WireError;
use crate::wire::obstacles::validate::{SceneFail, build};
use crate::wire::obstacles::{SCENE_PREFIX, SceneField, SceneSpec};
use nalgebra::Isometry3;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// Resolved stored scenes kept at once; past it the cache starts again (a scene is
/// rebuilt from its record on its next use).
const CACHED_SCENES: usize = 64;

/// The stored scenes. Share it behind an `Arc`; every method takes `&self`.
pub struct Scenes {
    /// `None`: no store (the CLI without `--data-dir`); inline scenes still work.
    store: Option<DocStore<SceneSpec>>,
    /// Stored scenes resolved, by id.
    resolved: Mutex<BTreeMap<String, Arc<Scene>>>,
}

/// A stored file read back: it must still parse as a scene.
fn validate(bytes: &[u8]) -> Result<SceneSpec, String> {
    SceneSpec::parse(bytes, false).map_err(|e| e.to_string())
}

impl Scenes {
    /// Opens the store in `backend` (`scenes/`; `None`: no stored scenes).
    pub fn open(backend: Option<&Arc<Backend>>) -> Result<Scenes, Error> {
        let store = match backend {
            None => None,
            Some(b) => Some(DocStore::open_in(b, "scenes", RecordKind::Scene, validate)?),
        };
        Ok(Scenes {
            store,
            resolved: Mutex::new(BTreeMap::new()),
        })
    }

    fn store(&self) -> Result<&DocStore<SceneSpec>, Error> {
        self.store.as_ref().ok_or_else(|| {
            Error::Internal("storing scenes needs a data directory (--data-dir)".to_owned())
        })
    }

    /// The stored scene `id`.
    pub fn get(&self, id: &str) -> Result<Arc<SceneSpec>, Error> {
        match &self.store {
            Some(store) => Ok(store.get(id)?),
            None => Err(Error::SceneNotFound { id: id.to_owned() }),
        }
    }

    /// Every stored scene, by id.
    pub fn list(&self) -> Result<Vec<(String, Arc<SceneSpec>)>, Error> {
        match &self.store {
            Some(store) => Ok(store.list()?),
            None => Ok(Vec::new()),
        }
    }

    /// Stores a scene that `catalog` resolves (every object it names exists, every
    /// value is valid); the same scene again answers the same id, `created == false`.
    pub fn put<C: Catalog<Error = Error> + ?Sized>(
        &self,
        spec: SceneSpec,
        catalog: &C,
    ) -> Result<(Put<SceneSpec>, Arc<Scene>), Error> {
        let scene = Arc::new(inline(catalog, &spec, "")?);
        let put = self.store()?.put(spec)?;
        self.keep(&put.id, scene.clone());
        Ok((put, scene))
    }

    /// Deletes stored scene `id`; an unknown id is [`Error::SceneNotFound`].
    pub fn delete(&self, id: &str) -> Result<(), Error> {
        lookup_lock(&self.resolved).remove(id);
        match &self.store {
            Some(store) if store.delete(id)? => Ok(()),
            _ => Err(Error::SceneNotFound { id: id.to_owned() }),
        }
    }

    /// Forgets every resolved scene (an object they name was deleted).
    pub fn forget_resolved(&self) {
        lookup_lock(&self.resolved).clear();
    }

    /// Number of stored scenes.
    pub fn stored(&self) -> usize {
        self.store.as_ref().map_or(0, DocStore::len)
    }

    fn keep(&self, id: &str, scene: Arc<Scene>) {
        let mut cache = lookup_lock(&self.resolved);
        if cache.len() >= CACHED_SCENES {
            cache.clear();
        }
        cache.insert(id.to_owned(), scene);
    }

    /// The resolved stored scene `id`, built on its first use and kept.
    pub fn resolved<C: Catalog<Error = Error> + ?Sized>(
        &self,
        id: &str,
        catalog: &C,
    ) -> Result<Arc<Scene>, Lookup<Error>> {
        if let Some(s) = lookup_lock(&self.resolved).get(id) {
            return Ok(s.clone());
        }
        let spec = match self.get(id) {
            Ok(s) => s,
            Err(Error::SceneNotFound { .. }) => return Err(Lookup::NotFound),
            Err(e) => return Err(Lookup::Failed(e)),
        };
        // A stored scene whose object was deleted since is not usable: the request's
        // answer says which object, at `/scene`.
        let scene = match inline(catalog, &spec, "") {
            Ok(s) => Arc::new(s),
            Err(Failure::Request(e)) => {
                return Err(Lookup::Failed(Error::Request(e.nested_in("/scene"))));
            }
            Err(f) => return Err(Lookup::Failed(f.into())),
        };
        self.keep(id, scene.clone());
        Ok(scene)
    }
}

fn lookup_lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// An inline scene (at pointer `at`), its objects looked up in `catalog`.
pub fn inline<C: Catalog + ?Sized>(
    catalog: &C,
    spec: &SceneSpec,
    at: &str,
) -> Result<Scene, Failure<C::Error>> {
    let mut mesh = |id: &str, pointer: &str| lookup::object(catalog, id, pointer);
    build(spec, at, catalog.max_scene_points(), &mut mesh).map_err(|e| match e {
        SceneFail::Request(w) => Failure::Request(w),
        SceneFail::Lookup(f) => f,
    })
}

/// The scene a request's `scene` gives (at `/scene`): `None` without one, and for an
/// empty one (which changes nothing, once its values are checked).
pub fn resolve<C: Catalog + ?Sized>(
    catalog: &C,
    field: Option<&SceneField>,
) -> Result<Option<Arc<Scene>>, Failure<C::Error>> {
    let scene = match field {
        None => return Ok(None),
        Some(SceneField::Inline(spec)) => Arc::new(inline(catalog, spec, "/scene")?),
        Some(SceneField::Stored(reference)) => {
            let Some(id) = reference.strip_prefix(SCENE_PREFIX) else {
                return Err(WireError::invalid(
                    "/scene",
                    format!(
                        "must be a stored scene's reference \"scene:<id>\" or a scene object, \
                         got {reference:?}"
                    ),
                )
                .into());
            };
            catalog.scene(id).map_err(|e| match e {
                Lookup::NotFound => Failure::Request(WireError::not_found(
                    "/scene",
                    format!("no scene {id:?}; GET /v1/scenes lists them"),
                )),
                Lookup::Failed(e) => Failure::Lookup(e),
            })?
        }
    };
    Ok((!scene.is_empty()).then_some(scene))
}

/// `scene` placed around `object` at `object_pose`; the object sunk into an obstacle
/// by more than the clearance is the request's mistake, named at the obstacle.
pub fn place(
    scene: Option<&Scene>,
    object: &PreparedObject,
    object_pose: &Isometry3<f64>,
    stored: bool,
) -> Result<Option<Placed>, WireError> {
    let Some(scene) = scene else {
        return Ok(None);
    };
    Placed::new(scene, object, object_pose)
        .map(Some)
        .map_err(|o| {
            let pointer = if stored {
                "/scene".to_owned()
            } else {
                format!("/scene{}", scene.obstacles[o.index].place)
            };
            WireError::invalid(
                pointer,
                format!(
                    "the object overlaps '{}' by {:.1} mm (more than the {:.1} mm clearance): \
                 check the poses (object_pose and the obstacle's)",
                    o.obstacle,
                    o.depth * 1e3,
                    scene.clearance * 1e3
                ),
            )
        })
}
