//! One job of the embedded queue: its stored record and its progress in this process.

use crate::object::record::RecordDir;
use crate::service::jobs::{Gist, Item, JobStatus, JobView, Outcome, Summary};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A job's stored record.
#[derive(Serialize, Deserialize)]
pub(super) struct JobRecord {
    pub(super) id: String,
    pub(super) items: Vec<Item>,
    /// Seconds since the Unix epoch.
    pub(super) created: f64,
    pub(super) cancelled: bool,
}

/// A job and its progress.
pub(super) struct Job {
    pub(super) record: JobRecord,
    pub(super) keys: Vec<String>,
    /// Per item: the gist of its result once finished (whether it failed, and what the
    /// summary needs).
    pub(super) gists: Vec<Option<Gist>>,
    /// The next item to hand to a worker.
    pub(super) next: usize,
    pub(super) done: u64,
    pub(super) failed: u64,
    /// Items finished in this process's run of it (for the rate).
    pub(super) done_here: u64,
    pub(super) status: JobStatus,
    pub(super) started: Option<(Instant, f64)>,
    pub(super) finished_at: Option<(Instant, f64)>,
    pub(super) summary: Option<Summary>,
    pub(super) error: Option<String>,
}

impl Job {
    /// A job from its record, with the results already stored counted as finished.
    pub(super) fn resume(record: JobRecord, results: &RecordDir) -> Job {
        let keys: Vec<String> = record.items.iter().map(Item::hash).collect();
        let gists: Vec<Option<Gist>> = keys
            .iter()
            .map(|k| {
                results
                    .read(k)
                    .ok()
                    .and_then(|b| Outcome::from_bytes(&b))
                    .map(|o| Gist::of(&o))
            })
            .collect();
        let done = gists.iter().flatten().count() as u64;
        let failed = gists.iter().flatten().filter(|g| !g.ok).count() as u64;
        let status = if record.cancelled {
            JobStatus::Cancelled
        } else if done == keys.len() as u64 {
            JobStatus::Done
        } else {
            JobStatus::Queued
        };
        Job {
            next: 0,
            done,
            failed,
            done_here: 0,
            status,
            started: None,
            finished_at: None,
            summary: None,
            error: None,
            gists,
            keys,
            record,
        }
    }

    pub(super) fn view(&self) -> JobView {
        let total = self.keys.len() as u64;
        let end = self.finished_at.map(|f| f.0).unwrap_or_else(Instant::now);
        let elapsed = self
            .started
            .map(|(t, _)| end.duration_since(t).as_secs_f64());
        let rate = elapsed
            .filter(|e| *e > 0.0 && self.done_here > 0)
            .map(|e| self.done_here as f64 / e);
        let eta = match self.status {
            JobStatus::Queued | JobStatus::Running => rate.map(|r| (total - self.done) as f64 / r),
            _ => None,
        };
        JobView {
            id: self.record.id.clone(),
            status: self.status,
            total,
            done: self.done,
            failed: self.failed,
            created: self.record.created,
            started: self.started.map(|s| s.1),
            finished: self.finished_at.map(|f| f.1),
            elapsed_s: elapsed,
            items_per_s: rate,
            eta_s: eta,
            summary: self.summary.clone(),
            error: self.error.clone(),
        }
    }
}
