//! The embedded job queue: one process, its jobs in the store's backend (`jobs/`),
//! resumed after a restart.
//!
//! A job is one record `jobs/<id>.json` (its items and whether it was cancelled); its
//! id hashes its items' keys, so the same job submitted again is the same job. Each
//! finished item is one record `results/<key>.json` under the hash of its request
//! ([`Item::hash`]), written once: an item whose result is stored is never computed
//! again, by this job or any other, and a restart (even after `kill -9`) resumes with
//! the items that have none. Worker threads, as many as the job share of the CPU
//! slots, take items in job order and, inside a job, in item order.

use super::{
    Gist, Item, JobLimits, JobMetrics, JobStatus, JobView, Next, Outcome, Queue, Summary, Tally,
    compute_pool, expand_counted, job_id, line, lower_priority, now, run_item,
};
use crate::object::blobs::Backend;
use crate::object::record::{RecordDir, RecordKind, StoreError, lock};
use crate::service::{Error, Service};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

mod job;
use job::{Job, JobRecord};

struct State {
    jobs: BTreeMap<String, Job>,
    /// Job ids in submission order (workers serve the oldest first).
    order: Vec<String>,
    stopping: bool,
}

struct Inner {
    service: Arc<Service>,
    jobs_dir: RecordDir,
    results: RecordDir,
    limits: JobLimits,
    /// Named in each result this queue computes.
    replica: String,
    /// Where items compute: low-priority threads of their own.
    pool: rayon::ThreadPool,
    state: Mutex<State>,
    wake: Condvar,
    computed: AtomicU64,
    /// Result writes that failed and were tried again.
    write_retries: AtomicU64,
    reused: AtomicU64,
    claimed: AtomicU64,
    rejected_items: AtomicU64,
    rejected_queue: AtomicU64,
}

/// The embedded job queue and its workers. Dropping it stops the workers after their
/// item.
pub struct Embedded {
    inner: Arc<Inner>,
}

fn store_error(e: StoreError) -> Error {
    Error::from(e)
}

impl Embedded {
    /// Opens the queue in `backend` (`jobs/` and `results/`), resumes every job that
    /// was neither finished nor cancelled, and starts the workers, whose results name
    /// `replica`.
    pub fn open(
        service: Arc<Service>,
        backend: &Arc<Backend>,
        limits: JobLimits,
        replica: String,
    ) -> Result<Embedded, Error> {
        let (jobs_dir, ids) =
            RecordDir::open(backend, "jobs", "json", RecordKind::Job).map_err(store_error)?;
        let (results, _) =
            RecordDir::open(backend, "results", "json", RecordKind::Result).map_err(store_error)?;
        let mut state = State {
            jobs: BTreeMap::new(),
            order: Vec::new(),
            stopping: false,
        };
        let mut records: Vec<JobRecord> = Vec::new();
        for id in ids {
            match jobs_dir
                .read(&id)
                .map(|b| serde_json::from_slice::<JobRecord>(&b))
            {
                Ok(Ok(r)) if r.id == id => records.push(r),
                Ok(_) => tracing::warn!(id, "job record does not parse; it is not resumed"),
                Err(e) => tracing::warn!(id, why = %e, "job record cannot be read"),
            }
        }
        records.sort_by(|a, b| a.created.total_cmp(&b.created).then(a.id.cmp(&b.id)));
        for record in records {
            let job = Job::resume(record, &results);
            state.order.push(job.record.id.clone());
            state.jobs.insert(job.record.id.clone(), job);
        }
        let pool = compute_pool(limits.threads)?;
        let inner = Arc::new(Inner {
            service,
            jobs_dir,
            results,
            limits,
            replica,
            pool,
            state: Mutex::new(state),
            wake: Condvar::new(),
            computed: AtomicU64::new(0),
            write_retries: AtomicU64::new(0),
            reused: AtomicU64::new(0),
            claimed: AtomicU64::new(0),
            rejected_items: AtomicU64::new(0),
            rejected_queue: AtomicU64::new(0),
        });
        {
            let mut state = lock(&inner.state);
            let ids: Vec<String> = state.order.clone();
            for id in ids {
                if let Some(job) = state.jobs.get_mut(&id)
                    && job.status == JobStatus::Done
                {
                    job.summary = Some(inner.summary_of(job));
                }
            }
        }
        for k in 0..limits.workers.max(1) {
            let inner = inner.clone();
            std::thread::Builder::new()
                .name(format!("graspd-job-{k}"))
                .spawn(move || {
                    lower_priority();
                    inner.work()
                })
                .map_err(|e| Error::Internal(format!("starting a job worker: {e}")))?;
        }
        Ok(Embedded { inner })
    }
}

impl Queue for Embedded {
    fn submit(&self, body: &[u8]) -> Result<(JobView, bool), Error> {
        let inner = &self.inner;
        let items = expand_counted(body, inner.limits.max_items, &inner.rejected_items)?;
        let id = job_id(&items);
        let mut state = lock(&inner.state);
        if let Some(job) = state.jobs.get_mut(&id) {
            // Submitted again, a cancelled job, or one that failed (its results could
            // not be stored), goes on where it stopped: its stored items are skipped.
            if matches!(job.status, JobStatus::Cancelled | JobStatus::Failed) {
                job.record.cancelled = false;
                inner.persist(&job.record)?;
                job.status = JobStatus::Queued;
                job.error = None;
                job.finished_at = None;
                job.next = 0;
                inner.wake.notify_all();
            }
            return Ok((job.view(), false));
        }
        let active = state
            .jobs
            .values()
            .filter(|j| matches!(j.status, JobStatus::Queued | JobStatus::Running))
            .count();
        if active >= inner.limits.max_active {
            inner.rejected_queue.fetch_add(1, Ordering::Relaxed);
            return Err(Error::JobQueueFull {
                limit: inner.limits.max_active,
            });
        }
        let record = JobRecord {
            id: id.clone(),
            items,
            created: now(),
            cancelled: false,
        };
        inner.persist(&record)?;
        let job = Job::resume(record, &inner.results);
        let view = job.view();
        state.order.push(id.clone());
        state.jobs.insert(id, job);
        inner.wake.notify_all();
        Ok((view, true))
    }

    fn get(&self, id: &str) -> Result<JobView, Error> {
        let state = lock(&self.inner.state);
        state
            .jobs
            .get(id)
            .map(Job::view)
            .ok_or_else(|| Error::JobNotFound { id: id.to_owned() })
    }

    fn list(&self) -> Result<Vec<JobView>, Error> {
        let state = lock(&self.inner.state);
        Ok(state
            .order
            .iter()
            .filter_map(|id| state.jobs.get(id))
            .map(Job::view)
            .collect())
    }

    fn cancel(&self, id: &str) -> Result<JobView, Error> {
        let inner = &self.inner;
        let mut state = lock(&inner.state);
        let job = state
            .jobs
            .get_mut(id)
            .ok_or_else(|| Error::JobNotFound { id: id.to_owned() })?;
        if matches!(job.status, JobStatus::Queued | JobStatus::Running) {
            job.record.cancelled = true;
            inner.persist(&job.record)?;
            job.status = JobStatus::Cancelled;
            job.finished_at = Some((Instant::now(), now()));
            inner.wake.notify_all();
        }
        Ok(job.view())
    }

    fn next_line(&self, id: &str, index: usize) -> Result<Next, Error> {
        let inner = &self.inner;
        let state = lock(&inner.state);
        let job = state
            .jobs
            .get(id)
            .ok_or_else(|| Error::JobNotFound { id: id.to_owned() })?;
        if index >= job.keys.len() {
            return Ok(Next::End);
        }
        if job.gists[index].is_none() {
            return Ok(match job.status {
                JobStatus::Queued | JobStatus::Running => Next::Pending,
                _ => Next::End,
            });
        }
        let key = job.keys[index].clone();
        let item = job.record.items[index].clone();
        drop(state);
        let outcome = inner.stored(&key).ok_or_else(|| {
            Error::Internal(format!("the result of item {index} of job {id} is gone"))
        })?;
        Ok(Next::Line(line(index, &item, &key, &outcome)))
    }

    fn metrics(&self) -> JobMetrics {
        let inner = &self.inner;
        let state = lock(&inner.state);
        let active = || {
            state
                .jobs
                .values()
                .filter(|j| matches!(j.status, JobStatus::Queued | JobStatus::Running))
        };
        JobMetrics {
            active: active().count() as u64,
            depth: active().map(|j| j.keys.len() as u64 - j.done).sum(),
            claimed: inner.claimed.load(Ordering::Relaxed),
            expired: 0,
            retried: 0,
            workers: inner.limits.workers.max(1) as u64,
            max_active: inner.limits.max_active as u64,
            max_items: inner.limits.max_items as u64,
            computed: inner.computed.load(Ordering::Relaxed),
            write_retries: inner.write_retries.load(Ordering::Relaxed),
            reused: inner.reused.load(Ordering::Relaxed),
            rejected_items: inner.rejected_items.load(Ordering::Relaxed),
            rejected_queue: inner.rejected_queue.load(Ordering::Relaxed),
        }
    }

    fn ready(&self) -> Result<(), String> {
        Ok(())
    }

    fn shutdown(&self) {
        lock(&self.inner.state).stopping = true;
        self.inner.wake.notify_all();
    }
}

impl Drop for Embedded {
    fn drop(&mut self) {
        self.shutdown();
    }
}

impl Inner {
    fn persist(&self, record: &JobRecord) -> Result<(), Error> {
        let bytes = serde_json::to_vec(record)
            .map_err(|e| Error::Internal(format!("encoding job {}: {e}", record.id)))?;
        self.jobs_dir
            .write(&record.id, &[&bytes], true)
            .map_err(store_error)
    }

    fn stored(&self, key: &str) -> Option<Outcome> {
        self.results
            .read(key)
            .ok()
            .and_then(|b| Outcome::from_bytes(&b))
    }

    /// The summary of a finished job, from its items' gists in item order.
    fn summary_of(&self, job: &Job) -> Summary {
        let mut tally = Tally::default();
        for (item, gist) in job.record.items.iter().zip(&job.gists) {
            if let Some(gist) = gist {
                tally.add_gist(item, gist);
            }
        }
        tally.summary()
    }

    /// The next item to compute: the oldest active job's next unfinished item.
    fn claim(&self, state: &mut State) -> Option<(String, usize, Item, String)> {
        for id in &state.order {
            let Some(job) = state.jobs.get_mut(id) else {
                continue;
            };
            if !matches!(job.status, JobStatus::Queued | JobStatus::Running) {
                continue;
            }
            while job.next < job.keys.len() && job.gists[job.next].is_some() {
                job.next += 1;
            }
            if job.next < job.keys.len() {
                let index = job.next;
                job.next += 1;
                if job.status == JobStatus::Queued {
                    job.status = JobStatus::Running;
                    job.started = Some((Instant::now(), now()));
                }
                return Some((
                    id.clone(),
                    index,
                    job.record.items[index].clone(),
                    job.keys[index].clone(),
                ));
            }
        }
        None
    }

    /// A worker: computes claimed items until the queue stops.
    fn work(self: Arc<Self>) {
        loop {
            let (id, index, item, key) = {
                let mut state = lock(&self.state);
                loop {
                    if state.stopping {
                        return;
                    }
                    if let Some(claim) = self.claim(&mut state) {
                        self.claimed.fetch_add(1, Ordering::Relaxed);
                        break claim;
                    }
                    state = self.wake.wait(state).unwrap_or_else(|p| p.into_inner());
                }
            };
            let (outcome, written) = match self.stored(&key) {
                Some(o) => {
                    self.reused.fetch_add(1, Ordering::Relaxed);
                    (o, Ok(()))
                }
                None => {
                    let mut o = self.pool.install(|| run_item(&self.service, &item));
                    o.replica = Some(self.replica.clone());
                    self.computed.fetch_add(1, Ordering::Relaxed);
                    let written = self.write_result(&id, index, &key, &o.to_bytes());
                    (o, written)
                }
            };
            let mut state = lock(&self.state);
            let Some(job) = state.jobs.get_mut(&id) else {
                continue;
            };
            if let Err(e) = written {
                tracing::error!(job = id, index, why = %e, "a job result cannot be stored");
                job.status = JobStatus::Failed;
                job.error = Some(format!(
                    "the result of item {index} could not be stored after \
                     {RESULT_WRITE_ATTEMPTS} attempts (the results before it are kept; \
                     submit the job again to finish it): {}",
                    Error::from(e)
                ));
                job.finished_at = Some((Instant::now(), now()));
                self.wake.notify_all();
                continue;
            }
            if job.gists[index].is_none() {
                job.gists[index] = Some(Gist::of(&outcome));
                job.done += 1;
                job.done_here += 1;
                job.failed += u64::from(!outcome.ok);
            }
            if job.done == job.keys.len() as u64 && job.status == JobStatus::Running {
                job.status = JobStatus::Done;
                job.finished_at = Some((Instant::now(), now()));
                let summary = self.summary_of(job);
                job.summary = Some(summary);
            }
            self.wake.notify_all();
        }
    }

    /// Stores an item's result, trying again after a failed write (a disk being freed,
    /// a store coming back) with a growing pause; each retry is counted and logged. A
    /// result lost to a crash is computed again, so no sync for each.
    fn write_result(
        &self,
        id: &str,
        index: usize,
        key: &str,
        bytes: &[u8],
    ) -> Result<(), StoreError> {
        let mut pause = RESULT_WRITE_PAUSE;
        let mut attempt = 1;
        loop {
            match self.results.create(key, &[bytes], false) {
                Ok(_) => return Ok(()),
                Err(e) if attempt < RESULT_WRITE_ATTEMPTS => {
                    self.write_retries.fetch_add(1, Ordering::Relaxed);
                    tracing::warn!(job = id, index, attempt, why = %e, "a job result could not be stored; retrying");
                    std::thread::sleep(pause);
                    pause *= 4;
                    attempt += 1;
                }
                Err(e) => return Err(e),
            }
        }
    }
}

/// Tries of one result write before the job fails: 0.1 + 0.4 + 1.6 s of pauses.
const RESULT_WRITE_ATTEMPTS: u32 = 4;
/// The first pause between two tries of a result write.
const RESULT_WRITE_PAUSE: Duration = Duration::from_millis(100);
