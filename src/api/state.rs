//! [`AppState`]: what every handler shares, cheap to clone (all `Arc`s).

use super::cpu::CpuGate;
use super::error::ApiError;
use super::metrics::Metrics;
use crate::service::Backend;
use crate::service::Config;
use crate::service::jobs::{Embedded, PgOptions, Postgres, Queue};
use crate::service::{self, Service};
use sha2::{Digest, Sha256};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, Weak};
use std::time::Duration;

/// Shared state of the HTTP service.
#[derive(Clone)]
pub struct AppState {
    pub config: Arc<Config>,
    pub service: Arc<Service>,
    /// The batch job queue (`/v1/jobs`): embedded, or shared in PostgreSQL.
    pub jobs: Arc<dyn Queue>,
    /// The last check of a shared store: `None` when it answered.
    store_down: Arc<Mutex<Option<String>>>,
    pub metrics: Arc<Metrics>,
    pub cpu: CpuGate,
    ready: Arc<AtomicBool>,
    /// The scratch data directory used when the config names none, removed with the
    /// last clone of the state.
    _scratch: Option<Arc<ScratchDir>>,
    /// SHA-256 of the bearer token: comparing fixed-length digests in constant time
    /// does not leak the token's length either.
    token_digest: Option<Arc<[u8; 32]>>,
}

impl AppState {
    /// Opens the object store and builds the state; not ready until
    /// [`AppState::set_ready`].
    pub fn new(config: Config) -> Result<AppState, ApiError> {
        let scratch = match &config.data_dir {
            Some(_) => None,
            None => Some(Arc::new(ScratchDir::new()?)),
        };
        let dir = config
            .data_dir
            .as_deref()
            .or(scratch.as_deref().map(|s| s.0.as_path()));
        if config.queue.is_some() && config.store.is_none() {
            return Err(ApiError::Internal(
                "--queue needs --store: every replica must read the results the others write"
                    .to_owned(),
            ));
        }
        // `dir` is always set: the configured data directory or the scratch one.
        let backend = service::backend(config.store.as_deref(), dir)?
            .ok_or_else(|| ApiError::Internal("no data directory".to_owned()))?;
        let service = Service::open_in(Some(backend.clone()), config.limits.clone())?;
        let job_limits = config.limits.job_limits();
        let jobs: Arc<dyn Queue> = match &config.queue {
            Some(url) => Arc::new(Postgres::open(
                service.clone(),
                &backend,
                job_limits,
                PgOptions {
                    url: url.clone(),
                    replica: config.replica.clone(),
                    lease: config.lease,
                },
            )?),
            None => Arc::new(Embedded::open(
                service.clone(),
                &backend,
                job_limits,
                config.replica.clone(),
            )?),
        };
        let store_down = Arc::new(Mutex::new(None));
        if backend.shared() {
            watch_store(Arc::downgrade(&backend), Arc::downgrade(&store_down));
        }
        let metrics = Arc::new(Metrics::default());
        let l = &config.limits;
        let cpu = CpuGate::new(l.cpu_jobs, l.cpu_queue, l.queue_wait, metrics.clone());
        let token_digest = config
            .token
            .as_deref()
            .filter(|t| !t.is_empty())
            .map(|t| Arc::new(digest(t.as_bytes())));
        Ok(AppState {
            config: Arc::new(config),
            service,
            jobs,
            store_down,
            metrics,
            cpu,
            ready: Arc::new(AtomicBool::new(false)),
            _scratch: scratch,
            token_digest,
        })
    }

    /// Whether `/readyz` answers 200.
    pub fn is_ready(&self) -> bool {
        self.not_ready().is_none()
    }

    /// Why `/readyz` answers 503, if it does: starting or stopping, or the shared
    /// store or queue did not answer its last check.
    pub fn not_ready(&self) -> Option<&'static str> {
        if !self.ready.load(Ordering::Acquire) {
            return Some("the service is starting or shutting down");
        }
        if self.store_down.lock().map_or(true, |d| d.is_some()) {
            return Some("the object store does not answer");
        }
        if self.jobs.ready().is_err() {
            return Some("the job queue does not answer");
        }
        None
    }

    /// Marks the service ready (after start-up) or not (during shutdown).
    pub fn set_ready(&self, ready: bool) {
        self.ready.store(ready, Ordering::Release);
    }

    /// Whether this service needs a bearer token.
    pub fn needs_token(&self) -> bool {
        self.token_digest.is_some()
    }

    /// Compares a presented bearer token with the configured one in constant time.
    pub fn token_matches(&self, presented: &[u8]) -> bool {
        use subtle::ConstantTimeEq;
        match &self.token_digest {
            None => true,
            Some(expected) => bool::from(digest(presented).ct_eq(&expected[..])),
        }
    }
}

/// How often a shared store is checked for `/readyz`.
const STORE_CHECK: Duration = Duration::from_secs(1);

/// Pings the shared store every [`STORE_CHECK`] on a thread of its own (so `/readyz`
/// never waits on it) until the service is dropped.
fn watch_store(backend: Weak<Backend>, down: Weak<Mutex<Option<String>>>) {
    let spawned = std::thread::Builder::new()
        .name("graspd-store-check".into())
        .spawn(move || {
            while let (Some(backend), Some(down)) = (backend.upgrade(), down.upgrade()) {
                let now = backend.ping().err().map(|e| e.to_string());
                drop(backend);
                if let Ok(mut d) = down.lock() {
                    match (&*d, &now) {
                        (None, Some(why)) => {
                            tracing::warn!(why, "the object store does not answer")
                        }
                        (Some(_), None) => tracing::info!("the object store answers again"),
                        _ => {}
                    }
                    *d = now;
                }
                drop(down);
                std::thread::sleep(STORE_CHECK);
            }
        });
    if let Err(e) = spawned {
        tracing::warn!(why = %e, "no store check thread; /readyz will not see the store");
    }
}

fn digest(bytes: &[u8]) -> [u8; 32] {
    Sha256::digest(bytes).into()
}

/// A data directory of its own under the system temp dir (tests, `Config::default`).
struct ScratchDir(std::path::PathBuf);

impl ScratchDir {
    fn new() -> Result<ScratchDir, ApiError> {
        static SEQ: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let dir = std::env::temp_dir().join(format!(
            "graspd-{}-{nanos}-{}",
            std::process::id(),
            SEQ.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir)
            .map_err(|e| ApiError::Internal(format!("cannot create {}: {e}", dir.display())))?;
        Ok(ScratchDir(dir))
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}
