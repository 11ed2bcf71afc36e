//! Batch jobs (`/v1/jobs`): many searches or evaluations run in the background, each
//! item's result written to the store as it finishes, nothing lost to a crash.
//!
//! Two queues answer the same [`Queue`] calls: the embedded one ([`embedded`], one
//! process, the default) and the shared one ([`postgres`], `--queue postgres://…`),
//! where replicas claim items from PostgreSQL under a lease. Results go to the store
//! either way, under the hash of their request, so any replica reads any result.

mod embedded;
mod outcome;
pub mod postgres;
pub mod spec;
mod summary;

pub use embedded::Embedded;
pub use outcome::{Outcome, line, run as run_item};
pub use postgres::{PgOptions, Postgres};
pub use spec::{Item, ItemKind, expand, job_id};
pub use summary::{Gist, Row, Summary, Tally};

use super::Error;
use serde::{Deserialize, Serialize};
use std::time::{SystemTime, UNIX_EPOCH};

/// Where a job is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum JobStatus {
    /// Waiting for a worker.
    Queued,
    /// Items are being computed.
    Running,
    /// Every item finished (some may have failed: see `failed`).
    Done,
    /// The store could not be written; the job stopped.
    Failed,
    /// Cancelled by `DELETE /v1/jobs/{id}`.
    Cancelled,
}

/// The limits of the job queue.
#[derive(Clone, Copy, Debug)]
pub struct JobLimits {
    /// Most items one job may have.
    pub max_items: usize,
    /// Most jobs queued or running at once.
    pub max_active: usize,
    /// Worker threads: items computed at once.
    pub workers: usize,
    /// Threads of the jobs' own compute pool (each item's search runs on it), at the
    /// lowest scheduling priority, so interactive requests go first.
    pub threads: usize,
}

/// What the results stream can take next.
pub enum Next {
    /// Item `index`'s line.
    Line(Vec<u8>),
    /// Not finished yet.
    Pending,
    /// No more lines will come (the job ended, or was cancelled before this item).
    End,
}

/// Counters of the job queue, for `/metrics`.
#[derive(Clone, Copy, Debug, Default)]
pub struct JobMetrics {
    pub active: u64,
    pub workers: u64,
    pub max_active: u64,
    pub max_items: u64,
    pub computed: u64,
    pub reused: u64,
    /// Result writes that failed and were tried again.
    pub write_retries: u64,
    pub rejected_items: u64,
    pub rejected_queue: u64,
    /// Items of active jobs not finished yet (all replicas).
    pub depth: u64,
    /// Items this replica took.
    pub claimed: u64,
    /// Of those, items another replica held whose lease had run out.
    pub expired: u64,
    /// Of those, items taken before (by a replica that died, stopped or failed).
    pub retried: u64,
}

pub(crate) fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// Puts the calling thread at the lowest scheduling priority (the highest niceness on
/// Linux); where that is refused, it stays as it is.
pub(crate) fn lower_priority() {
    use thread_priority::{ThreadPriority, set_current_thread_priority};
    if let Err(e) = set_current_thread_priority(ThreadPriority::Min) {
        tracing::debug!(why = ?e, "a job thread keeps its priority");
    }
}

/// `GET /v1/jobs/{id}`: a job's progress.
#[derive(Clone, Debug, Serialize)]
pub struct JobView {
    pub id: String,
    pub status: JobStatus,
    pub total: u64,
    /// Finished items, failed ones included.
    pub done: u64,
    /// Finished items whose call failed (their problem is in the results).
    pub failed: u64,
    /// Seconds since the Unix epoch.
    pub created: f64,
    pub started: Option<f64>,
    pub finished: Option<f64>,
    /// Seconds running so far (or in all, once finished).
    pub elapsed_s: Option<f64>,
    /// Items finished a second in this run.
    pub items_per_s: Option<f64>,
    /// Seconds left at the rate so far.
    pub eta_s: Option<f64>,
    /// Per object and hand, once done.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub summary: Option<Summary>,
    /// Why the job failed, when it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// A job queue, as the job routes call it. Every call may block on its backend (call it
/// off the async runtime); none waits longer than the backend's timeout.
pub trait Queue: Send + Sync {
    /// Submits a job (the body of `POST /v1/jobs`); the same job again answers the one
    /// stored (resumed if it was cancelled). `Ok((view, created))`.
    fn submit(&self, body: &[u8]) -> Result<(JobView, bool), Error>;
    /// Job `id`'s progress.
    fn get(&self, id: &str) -> Result<JobView, Error>;
    /// Every job, oldest first.
    fn list(&self) -> Result<Vec<JobView>, Error>;
    /// Cancels job `id`: no item starts after this; finished items stay stored.
    fn cancel(&self, id: &str) -> Result<JobView, Error>;
    /// The results line of item `index` of job `id`, if it is there yet.
    fn next_line(&self, id: &str, index: usize) -> Result<Next, Error>;
    /// The queue's counters (never blocks: shared figures are refreshed in the
    /// background).
    fn metrics(&self) -> JobMetrics;
    /// Whether the queue's backend answered its last check; `Err` says what failed.
    fn ready(&self) -> Result<(), String>;
    /// Stops taking items and hands back the items this replica holds.
    fn shutdown(&self);
}

/// The items of a submitted job (see [`expand`]), a job refused for having more than
/// `max_items` counted in `rejected` (the metric `graspd_jobs_rejected_items_total`).
pub(crate) fn expand_counted(
    body: &[u8],
    max_items: usize,
    rejected: &std::sync::atomic::AtomicU64,
) -> Result<Vec<Item>, Error> {
    expand(body, false, max_items)
        .inspect_err(|e| {
            if e.kind == crate::wire::WireErrorKind::TooLarge {
                rejected.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
        })
        .map_err(Error::from)
}

/// The jobs' own compute pool: `threads` threads at the lowest scheduling priority,
/// so interactive requests go first.
pub(crate) fn compute_pool(threads: usize) -> Result<rayon::ThreadPool, Error> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .thread_name(|k| format!("graspd-job-pool-{k}"))
        .start_handler(|_| lower_priority())
        .build()
        .map_err(|e| Error::Internal(format!("starting the job pool: {e}")))
}
