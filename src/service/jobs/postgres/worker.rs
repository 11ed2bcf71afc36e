//! The shared queue's threads: workers that claim, compute and finish items, and one
//! monitor that renews the leases of the items in hand, checks the database for
//! `/readyz` and refreshes the queue-depth gauge.

use super::{Inner, db_error};
use crate::object::record::lock;
use crate::service::Error;
use crate::service::jobs::{Item, lower_priority, now, run_item};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// How long an idle worker waits before looking for an item again.
const IDLE: Duration = Duration::from_millis(200);
/// How long a worker waits after the database failed.
const BACKOFF: Duration = Duration::from_secs(1);
/// How often the monitor checks the database.
const CHECK: Duration = Duration::from_secs(1);

/// One claimed item.
struct Claim {
    job: String,
    index: i32,
    key: String,
    item: Item,
}

/// Starts the workers and the monitor; they stop when the queue does.
pub(super) fn start(inner: &Arc<Inner>) -> Result<(), Error> {
    for k in 0..inner.limits.workers.max(1) {
        let inner = inner.clone();
        std::thread::Builder::new()
            .name(format!("graspd-job-{k}"))
            .spawn(move || {
                lower_priority();
                work(&inner)
            })
            .map_err(|e| Error::Internal(format!("starting a job worker: {e}")))?;
    }
    let inner = inner.clone();
    std::thread::Builder::new()
        .name("graspd-queue-monitor".into())
        .spawn(move || monitor(&inner))
        .map_err(|e| Error::Internal(format!("starting the queue monitor: {e}")))?;
    Ok(())
}

fn work(inner: &Inner) {
    while !inner.stopping.load(Ordering::Acquire) {
        match claim(inner) {
            Ok(Some(c)) => process(inner, c),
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
                 SELECT i.job_id, i.idx, i.state AS was \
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
             RETURNING i.job_id, i.idx, i.key, i.item, next.was, i.attempts",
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
    let started = job.clone();
    inner.call(move |c| async move {
        c.execute(
            "UPDATE graspd_jobs SET started = $2 WHERE id = $1 AND started IS NULL",
            &[&started, &now()],
        )
        .await
        .map_err(|e| db_error(&e))
    })?;
    Ok(Some(Claim {
        job,
        index,
        key: row.get(2),
        item,
    }))
}

/// Computes a claimed item (or finds its stored result), stores it, marks it done.
fn process(inner: &Inner, c: Claim) {
    let held = (c.job.clone(), c.index);
    lock(&inner.held).insert(held.clone());
    let outcome = match inner.stored(&c.key) {
        Ok(Some(o)) => {
            inner.reused.fetch_add(1, Ordering::Relaxed);
            Ok(o)
        }
        Ok(None) => {
            let mut o = inner.compute.install(|| run_item(&inner.service, &c.item));
            o.replica = Some(inner.opts.replica.clone());
            inner.computed.fetch_add(1, Ordering::Relaxed);
            // Create-if-absent: a replica that computed it too wrote the same bytes.
            inner
                .results
                .create(&c.key, &[&o.to_bytes()], false)
                .map(|_| o)
                .map_err(Error::from)
        }
        Err(e) => Err(e),
    };
    let finished = outcome.and_then(|o| finish(inner, &c, o.ok));
    lock(&inner.held).remove(&held);
    if let Err(e) = finished {
        // The store or the database failed: give the item back (or let its lease run
        // out if the database is what failed); it is computed again, or its stored
        // result found, by whoever claims it next.
        tracing::warn!(job = c.job, index = c.index, why = %e, "a job item is handed back");
        let (job, index, replica) = (c.job, c.index, inner.opts.replica.clone());
        let _ = inner.call(move |cl| async move {
            cl.execute(
                "UPDATE graspd_items SET state = 'queued', replica = NULL, lease_until = NULL \
                 WHERE job_id = $1 AND idx = $2 AND state = 'claimed' AND replica = $3",
                &[&job, &index, &replica],
            )
            .await
            .map_err(|e| db_error(&e))
        });
        std::thread::sleep(BACKOFF);
    }
}

/// Marks the item done (once: a replica that took it over may have been first), and
/// its job finished when it was the last.
fn finish(inner: &Inner, c: &Claim, ok: bool) -> Result<(), Error> {
    let (job, index, replica) = (c.job.clone(), c.index, inner.opts.replica.clone());
    inner.call(move |cl| async move {
        let marked = cl
            .execute(
                "UPDATE graspd_items SET state = 'done', ok = $3, replica = $4, lease_until = NULL \
                 WHERE job_id = $1 AND idx = $2 AND state <> 'done'",
                &[&job, &index, &ok, &replica],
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
