//! [`AppState`]: what every handler shares, cheap to clone (all `Arc`s).

use super::config::Config;
use super::cpu::CpuGate;
use super::domain::Backend;
use super::error::ApiError;
use super::metrics::Metrics;
use sha2::{Digest, Sha256};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Shared state of the HTTP service.
#[derive(Clone)]
pub struct AppState {
    pub config: Arc<Config>,
    pub backend: Arc<Backend>,
    pub metrics: Arc<Metrics>,
    pub cpu: CpuGate,
    ready: Arc<AtomicBool>,
    /// SHA-256 of the bearer token: comparing fixed-length digests in constant time
    /// does not leak the token's length either.
    token_digest: Option<Arc<[u8; 32]>>,
}

impl AppState {
    /// Opens the object store and builds the state; not ready until
    /// [`AppState::set_ready`].
    pub fn new(config: Config) -> Result<AppState, ApiError> {
        let backend = Backend::open(config.data_dir.as_deref(), config.limits.clone())?;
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
            backend,
            metrics,
            cpu,
            ready: Arc::new(AtomicBool::new(false)),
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
