//! The shared queue's threads, a pipeline: a feeder claims the next items and looks for
//! their stored results, workers compute, writers store each result and mark its item
//! done. So the workers only compute: the round trips to the database and the store
//! (tens of milliseconds to an object store) happen beside them. One monitor renews the
//! leases of the items in hand, checks the database for `/readyz` and refreshes the
//! queue-depth gauge.

use super::inner::{Inner, db_error};
use crate::object::record::lock;
use crate::service::Error;
use crate::service::jobs::{Gist, Outcome};
use crate::service::jobs::{Item, lower_priority, now, run_item};
use std::sync::atomic::Ordering;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long an idle worker waits before looking for an item again.
const IDLE: Duration = Duration::from_millis(200);
/// How long a worker waits after the database failed.
const BACKOFF: Duration = Duration::from_secs(1);
/// How often the monitor checks the database.
const CHECK: Duration = Duration::from_secs(1);
/// Threads storing results and marking items done.
const WRITERS: usize = 2;

/// A computed item on its way to the store: the outcome, and whether it must be written
/// (false when it was found stored).
struct Computed {
    claim: Claim,
    outcome: Outcome,
    write: bool,
}

/// One claimed item.
struct Claim {
    job: String,
    index: i32,
    key: String,
    item: Item,
}

/// Starts the workers and the monitor; they stop when the queue does.
pub(super) fn start(inner: &Arc<Inner>) -> Result<(), Error> {
    let workers = inner.limits.workers.max(1);
    // Both bounded: the feeder claims at most one item ahead per worker, and a worker
    // waits rather than let computed items pile up unwritten.
    let (tx, rx) = sync_channel::<Computed>(2 * workers);
    let (fed_tx, fed_rx) = sync_channel::<Claim>(workers);
    let rx = Arc::new(Mutex::new(rx));
    let fed_rx = Arc::new(Mutex::new(fed_rx));
    for k in 0..workers {
        let (inner, tx, fed) = (inner.clone(), tx.clone(), fed_rx.clone());
        std::thread::Builder::new()
            .name(format!("graspd-job-{k}"))
            .spawn(move || {
                lower_priority();
                work(&inner, &fed, &tx)
            })
            .map_err(|e| Error::Internal(format!("starting a job worker: {e}")))?;
    }
    {
        let inner = inner.clone();
        std::thread::Builder::new()
            .name("graspd-job-feeder".into())
            .spawn(move || {
                feed(&inner, &fed_tx, &tx);
                inner.feeding.store(false, Ordering::Release);
            })
            .map_err(|e| Error::Internal(format!("starting the job feeder: {e}")))?;
    }
    for k in 0..WRITERS {
        let (inner, rx) = (inner.clone(), rx.clone());
        std::thread::Builder::new()
            .name(format!("graspd-job-writer-{k}"))
            .spawn(move || write(&inner, &rx))
            .map_err(|e| Error::Internal(format!("starting a job writer: {e}")))?;
    }
    let inner = inner.clone();
    std::thread::Builder::new()
        .name("graspd-queue-monitor".into())
        .spawn(move || monitor(&inner))
        .map_err(|e| Error::Internal(format!("starting the queue monitor: {e}")))?;
    Ok(())
}

/// The feeder: claims items while workers can take them; an item whose result is
/// stored already goes straight to the writers.
fn feed(inner: &Inner, fed: &SyncSender<Claim>, written: &SyncSender<Computed>) {
    while !inner.stopping.load(Ordering::Acquire) {
        match claim(inner) {
            Ok(Some(c)) => {
                if inner.stopping.load(Ordering::Acquire) {
                    // Claimed as shutdown began: it goes back at once.
                    give_back(inner, &c);
                    return;
                }
                lock(&inner.held).insert((c.job.clone(), c.index));
                match inner.stored(&c.key) {
                    Ok(Some(outcome)) => {
                        inner.reused.fetch_add(1, Ordering::Relaxed);
                        let _ = written.send(Computed {
                            claim: c,
                            outcome,
                            write: false,
                        });
                    }
                    Ok(None) => {
                        if let Err(gone) = fed.send(c) {
                            lock(&inner.held).remove(&(gone.0.job, gone.0.index));
                            return;
                        }
                    }
                    Err(e) => hand_back(inner, &c, &e),
                }
            }
            Ok(None) => std::thread::sleep(IDLE),
            Err(e) => {
                tracing::warn!(why = %e, "claiming a job item failed; retrying");
                std::thread::sleep(BACKOFF);
            }
        }
    }
}

/// Takes the oldest active job's first free item: queued, or claimed under a lease
/// that ran out.
fn claim(inner: &Inner) -> Result<Option<Claim>, Error> {
    let replica = inner.opts.replica.clone();
    let lease = inner.opts.lease.as_secs_f64();
    let row = inner.call(move |c| async move {
        c.query_opt(
            "WITH next AS ( \
                 SELECT i.job_id, i.idx, i.state AS was, j.started IS NULL AS fresh \
                 FROM graspd_items i JOIN graspd_jobs j ON j.id = i.job_id \
                 WHERE NOT j.cancelled AND j.error IS NULL AND i.state <> 'done' \
                   AND (i.state = 'queued' OR i.lease_until < now()) \
                 ORDER BY j.seq, i.idx \
                 LIMIT 1 \
                 FOR UPDATE OF i SKIP LOCKED) \
             UPDATE graspd_items i \
             SET state = 'claimed', replica = $1, attempts = i.attempts + 1, \
                 lease_until = now() + make_interval(secs => $2) \
             FROM next WHERE i.job_id = next.job_id AND i.idx = next.idx \
             RETURNING i.job_id, i.idx, i.key, i.item, next.was, i.attempts, next.fresh",
            &[&replica, &lease],
        )
        .await
        .map_err(|e| db_error(&e))
    })?;
    let Some(row) = row else {
        return Ok(None);
    };
    let job: String = row.get(0);
    let index: i32 = row.get(1);
    inner.claimed.fetch_add(1, Ordering::Relaxed);
    if row.get::<_, String>(4) == "claimed" {
        inner.expired.fetch_add(1, Ordering::Relaxed);
        tracing::info!(job, index, "took over an item whose lease ran out");
    }
    if row.get::<_, i32>(5) > 1 {
        inner.retried.fetch_add(1, Ordering::Relaxed);
    }
    let item: Item = serde_json::from_str(&row.get::<_, String>(3))
        .map_err(|e| Error::Internal(format!("item {index} of job {job}: {e}")))?;
    // The job's first claim starts its clock (one more round trip, once a job).
    if row.get::<_, bool>(6) {
        let started = job.clone();
        inner.call(move |c| async move {
            c.execute(
                "UPDATE graspd_jobs SET started = $2 WHERE id = $1 AND started IS NULL",
                &[&started, &now()],
            )
            .await
            .map_err(|e| db_error(&e))
        })?;
    }
    Ok(Some(Claim {
        job,
        index,
        key: row.get(2),
        item,
    }))
}

/// A worker: computes the items the feeder claimed and hands them to the writers,
/// until the feeder stops.
fn work(inner: &Inner, fed: &Mutex<Receiver<Claim>>, tx: &SyncSender<Computed>) {
    loop {
        let next = lock(fed).recv();
        let Ok(c) = next else {
            return;
        };
        if inner.stopping.load(Ordering::Acquire) {
            // Handed back at shutdown with the rest of this replica's leases.
            lock(&inner.held).remove(&(c.job, c.index));
            continue;
        }
        let mut outcome = inner.compute.install(|| run_item(&inner.service, &c.item));
        outcome.replica = Some(inner.opts.replica.clone());
        inner.computed.fetch_add(1, Ordering::Relaxed);
        if let Err(gone) = tx.send(Computed {
            claim: c,
            outcome,
            write: true,
        }) {
            lock(&inner.held).remove(&(gone.0.claim.job, gone.0.claim.index));
        }
    }
}

/// A writer: stores each computed result (create-if-absent: a replica that computed it
/// too wrote the same bytes) and marks its item done, until the workers are gone.
fn write(inner: &Inner, rx: &Mutex<Receiver<Computed>>) {
    loop {
        let next = lock(rx).recv();
        let Ok(Computed {
            claim,
            outcome,
            write,
        }) = next
        else {
            return;
        };
        let stored = match write {
            true => inner
                .results
                .create(&claim.key, &[&outcome.to_bytes()], false)
                .map(|_| ())
                .map_err(Error::from),
            false => Ok(()),
        };
        let finished = stored.and_then(|()| finish(inner, &claim, &outcome));
        lock(&inner.held).remove(&(claim.job.clone(), claim.index));
        if let Err(e) = finished {
            hand_back(inner, &claim, &e);
        }
    }
}

/// The store or the database failed: gives the item back (or, if the database is what
/// failed, lets its lease run out); whoever claims it next computes it again or finds
/// its stored result.
fn hand_back(inner: &Inner, c: &Claim, e: &Error) {
    tracing::warn!(job = c.job, index = c.index, why = %e, "a job item is handed back");
    give_back(inner, c);
    std::thread::sleep(BACKOFF);
}

/// Puts one claimed item back in the queue.
fn give_back(inner: &Inner, c: &Claim) {
    lock(&inner.held).remove(&(c.job.clone(), c.index));
    let (job, index, replica) = (c.job.clone(), c.index, inner.opts.replica.clone());
    let _ = inner.call(move |cl| async move {
        cl.execute(
            "UPDATE graspd_items SET state = 'queued', replica = NULL, lease_until = NULL \
             WHERE job_id = $1 AND idx = $2 AND state = 'claimed' AND replica = $3",
            &[&job, &index, &replica],
        )
        .await
        .map_err(|e| db_error(&e))
    });
}

/// Marks the item done (once: a replica that took it over may have been first), and
/// its job finished when it was the last.
fn finish(inner: &Inner, c: &Claim, outcome: &Outcome) -> Result<(), Error> {
    let (job, index, replica) = (c.job.clone(), c.index, inner.opts.replica.clone());
    let ok = outcome.ok;
    let gist = serde_json::to_string(&Gist::of(outcome)).unwrap_or_default();
    inner.call(move |cl| async move {
        let marked = cl
            .execute(
                "UPDATE graspd_items SET state = 'done', ok = $3, replica = $4, gist = $5, \
                 lease_until = NULL WHERE job_id = $1 AND idx = $2 AND state <> 'done'",
                &[&job, &index, &ok, &replica, &gist],
            )
            .await
            .map_err(|e| db_error(&e))?;
        if marked == 1 {
            cl.execute(
                "UPDATE graspd_jobs j SET finished = $2 \
                 WHERE id = $1 AND finished IS NULL AND NOT EXISTS \
                 (SELECT 1 FROM graspd_items i WHERE i.job_id = j.id AND i.state <> 'done')",
                &[&job, &now()],
            )
            .await
            .map_err(|e| db_error(&e))?;
        }
        Ok(())
    })
}

/// Every [`CHECK`]: the database answers (for `/readyz`), the queue's depth; every
/// third of a lease: the leases of the items in hand renewed.
fn monitor(inner: &Inner) {
    let mut renewed = Instant::now();
    while !inner.stopping.load(Ordering::Acquire) {
        let checked = inner.call(|c| async move {
            c.query_one(
                "SELECT count(*) FILTER (WHERE i.state <> 'done'), count(DISTINCT j.id) \
                 FROM graspd_jobs j JOIN graspd_items i ON i.job_id = j.id \
                 WHERE NOT j.cancelled AND j.error IS NULL AND j.finished IS NULL",
                &[],
            )
            .await
            .map(|r| (r.get::<_, i64>(0), r.get::<_, i64>(1)))
            .map_err(|e| db_error(&e))
        });
        match checked {
            Ok((depth, active)) => {
                inner.depth.store(depth.max(0) as u64, Ordering::Relaxed);
                inner.active.store(active.max(0) as u64, Ordering::Relaxed);
                let was = lock(&inner.down).take();
                if was.is_some() {
                    tracing::info!("the job queue answers again");
                }
            }
            Err(e) => {
                let why = e.to_string();
                let mut down = lock(&inner.down);
                if down.is_none() {
                    tracing::warn!(why = %why, "the job queue does not answer");
                }
                *down = Some(match &e {
                    Error::Unavailable { cause, .. } => cause.clone(),
                    _ => why,
                });
            }
        }
        if renewed.elapsed() >= inner.opts.lease / 3 {
            renewed = Instant::now();
            renew(inner);
        }
        std::thread::sleep(CHECK.min(inner.opts.lease / 3));
    }
}

/// Extends the leases of the items this replica is computing.
fn renew(inner: &Inner) {
    let (jobs, indexes): (Vec<String>, Vec<i32>) = lock(&inner.held).iter().cloned().unzip();
    if jobs.is_empty() {
        return;
    }
    let replica = inner.opts.replica.clone();
    let lease = inner.opts.lease.as_secs_f64();
    let renewed = inner.call(move |c| async move {
        c.execute(
            "UPDATE graspd_items i SET lease_until = now() + make_interval(secs => $2) \
             FROM unnest($3::text[], $4::int4[]) AS h(job_id, idx) \
             WHERE i.job_id = h.job_id AND i.idx = h.idx \
               AND i.replica = $1 AND i.state = 'claimed'",
            &[&replica, &lease, &jobs, &indexes],
        )
        .await
        .map_err(|e| db_error(&e))
    });
    if let Err(e) = renewed {
        tracing::warn!(why = %e, "leases not renewed");
    }
}
