//! [`AppState`]: what every handler shares, cheap to clone (all `Arc`s).

use super::config::Config;
use super::cpu::CpuGate;
use super::error::ApiError;
use super::metrics::Metrics;
use crate::service::Service;
use crate::service::jobs::Jobs;
use sha2::{Digest, Sha256};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Shared state of the HTTP service.
#[derive(Clone)]
pub struct AppState {
    pub config: Arc<Config>,
    pub service: Arc<Service>,
    /// The batch job queue (`/v1/jobs`).
    pub jobs: Arc<Jobs>,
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
        let service = Service::open(dir, config.limits.clone())?;
        // `dir` is always set: the configured data directory or the scratch one.
        let jobs = match dir {
            Some(d) => Arc::new(Jobs::open(service.clone(), d, config.limits.job_limits())?),
            None => return Err(ApiError::Internal("no data directory for jobs".to_owned())),
        };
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
            metrics,
            cpu,
            ready: Arc::new(AtomicBool::new(false)),
            _scratch: scratch,
            token_digest,
        })
    }

    /// Whether `/readyz` answers 200.
    pub fn is_ready(&self) -> bool {
        self.ready.load(Ordering::Acquire)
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
