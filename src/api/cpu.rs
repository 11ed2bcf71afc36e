//! The CPU gate: at most `cpu_jobs` CPU-heavy requests run at once, on rayon's pool
//! (so a search's own `par_iter` shares the same threads), at most `cpu_queue` wait
//! for a slot, each for at most `queue_wait`. The async runtime only awaits a
//! channel, so `/healthz` and light requests keep being answered while searches run.

use super::error::ApiError;
use super::metrics::Metrics;
use crate::cancel::Cancel;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;
use tokio::sync::{Semaphore, oneshot};

/// Admission control and off-runtime execution for CPU-heavy work.
#[derive(Clone)]
pub struct CpuGate {
    inner: Arc<Inner>,
}

struct Inner {
    slots: Arc<Semaphore>,
    jobs: usize,
    waiting: AtomicUsize,
    max_waiting: usize,
    wait: Duration,
    metrics: Arc<Metrics>,
}

/// Decrements the waiting count however the wait ends (also when the request's
/// future is dropped by a timeout).
struct WaitGuard<'a>(&'a AtomicUsize);
impl Drop for WaitGuard<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Cancels a running job when the request that waits for it is dropped before the
/// job answers (the client hung up, or the request timed out).
struct CancelOnDrop<'a> {
    cancel: Cancel,
    metrics: &'a Metrics,
    armed: bool,
}
impl Drop for CancelOnDrop<'_> {
    fn drop(&mut self) {
        if self.armed {
            self.cancel.cancel();
            self.metrics.cancelled();
        }
    }
}

impl CpuGate {
    /// A gate of `jobs` slots (at least 1) with a queue of `max_waiting`.
    pub fn new(jobs: usize, max_waiting: usize, wait: Duration, metrics: Arc<Metrics>) -> Self {
        let jobs = jobs.max(1);
        CpuGate {
            inner: Arc::new(Inner {
                slots: Arc::new(Semaphore::new(jobs)),
                jobs,
                waiting: AtomicUsize::new(0),
                max_waiting,
                wait,
                metrics,
            }),
        }
    }

    /// CPU-heavy requests running now.
    pub fn running(&self) -> usize {
        self.inner.jobs - self.inner.slots.available_permits().min(self.inner.jobs)
    }

    /// CPU-heavy requests waiting for a slot now.
    pub fn waiting(&self) -> usize {
        self.inner.waiting.load(Ordering::Acquire)
    }

    /// Runs `job` on the rayon pool once a slot is free, and returns its result: see
    /// [`CpuGate::run_until`]; `job` is not told when its caller stops waiting.
    pub async fn run<T, F>(&self, job: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
    {
        self.run_until(move |_| job()).await
    }

    /// Runs `job` on the rayon pool once a slot is free, and returns its result.
    ///
    /// Answers [`ApiError::Busy`] (429) when the queue is full and
    /// [`ApiError::Overloaded`] (503) when no slot frees up within the wait. A panic
    /// in `job` becomes [`ApiError::Internal`]. If the caller stops waiting (its
    /// client hung up, or the request timed out), the flag `job` is given is set: a
    /// job that polls it stops and frees its slot at once. The slot is freed only
    /// when the job returns, so the gate never admits more work than it has cores for.
    pub async fn run_until<T, F>(&self, job: F) -> Result<T, ApiError>
    where
        T: Send + 'static,
        F: FnOnce(&Cancel) -> T + Send + 'static,
    {
        let inner = &self.inner;
        let permit = match inner.slots.clone().try_acquire_owned() {
            Ok(p) => p,
            Err(_) => {
                if inner.waiting.fetch_add(1, Ordering::AcqRel) >= inner.max_waiting {
                    inner.waiting.fetch_sub(1, Ordering::AcqRel);
                    inner.metrics.cpu_rejected(true);
                    return Err(ApiError::Busy { retry_after: 1 });
                }
                let _guard = WaitGuard(&inner.waiting);
                match tokio::time::timeout(inner.wait, inner.slots.clone().acquire_owned()).await {
                    Ok(Ok(p)) => p,
                    Ok(Err(_closed)) => {
                        return Err(ApiError::NotReady {
                            why: "the service is shutting down",
                        });
                    }
                    Err(_elapsed) => {
                        inner.metrics.cpu_rejected(false);
                        return Err(ApiError::Overloaded {
                            waited: inner.wait,
                            retry_after: inner.wait.as_secs().max(1),
                        });
                    }
                }
            }
        };
        let (tx, rx) = oneshot::channel();
        let cancel = Cancel::new();
        let mut on_drop = CancelOnDrop {
            cancel: cancel.clone(),
            metrics: &inner.metrics,
            armed: true,
        };
        rayon::spawn(move || {
            let out = catch_unwind(AssertUnwindSafe(|| job(&cancel)));
            drop(permit);
            let _ = tx.send(out);
        });
        let answered = rx.await;
        on_drop.armed = false;
        match answered {
            Ok(Ok(v)) => Ok(v),
            Ok(Err(panic)) => {
                let msg = panic
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_owned())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "non-string panic".to_owned());
                Err(ApiError::Internal(format!("panic in CPU job: {msg}")))
            }
            Err(_) => Err(ApiError::Internal("CPU job vanished".to_owned())),
        }
    }
}
