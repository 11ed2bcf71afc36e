//! The shared job queue (`--queue postgres://…`): jobs and their items in PostgreSQL,
//! results in the shared store, so that every replica sees every job the same.
//!
//! A replica's workers claim one item at a time with `SELECT … FOR UPDATE SKIP LOCKED`
//! (replicas never wait on each other's rows) under a lease that a heartbeat renews
//! while the item computes. An item whose replica died is claimed again by another once
//! its lease runs out; its result is keyed by the request's hash and written
//! create-if-absent, and an item is marked done once, so nothing is lost or doubled.
//! Shutdown hands this replica's leases back. Every call runs on a [`Bridge`] with a
//! timeout: a database that stops answering makes calls fail (503), never hang.

mod inner;
mod migrate;
mod view;
mod worker;

use super::{
    Item, JobLimits, JobMetrics, JobView, Next, Queue, compute_pool, expand_counted, job_id, line,
    now,
};
use crate::object::blobs::Backend;
use crate::object::bridge::Bridge;
use crate::object::record::{RecordDir, RecordKind};
use crate::service::{Error, Service};
use deadpool_postgres::{Manager, ManagerConfig, Pool, RecyclingMethod};
pub use inner::PgOptions;
use inner::{CALL_TIMEOUT, Inner, db_error};
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use view::VIEW;

/// The advisory lock that serialises submissions across replicas (the active-job
/// limit is checked and the job inserted in one transaction).
const SUBMIT_LOCK: i64 = 0x6772_6173_7065;

/// The shared queue; see the module docs.
pub struct Postgres {
    inner: Arc<Inner>,
}

impl Postgres {
    /// Connects, runs the migrations, hands back the leases a previous run of this
    /// replica held, and starts the workers and the heartbeat.
    pub fn open(
        service: Arc<Service>,
        backend: &Arc<Backend>,
        limits: JobLimits,
        opts: PgOptions,
    ) -> Result<Postgres, Error> {
        let mut config: tokio_postgres::Config = opts
            .url
            .parse()
            .map_err(|e| Error::Internal(format!("--queue: {e}")))?;
        config.connect_timeout(Duration::from_secs(3));
        let manager = Manager::from_config(
            config,
            tokio_postgres::NoTls,
            ManagerConfig {
                recycling_method: RecyclingMethod::Fast,
            },
        );
        let bridge = Bridge::new("graspd-queue", 1)
            .map_err(|e| Error::Internal(format!("starting the queue's runtime: {e}")))?;
        let pool = Pool::builder(manager)
            .max_size(limits.workers + 4)
            .runtime(deadpool_postgres::Runtime::Tokio1)
            .wait_timeout(Some(CALL_TIMEOUT))
            .create_timeout(Some(CALL_TIMEOUT))
            .recycle_timeout(Some(CALL_TIMEOUT))
            .build()
            .map_err(|e| Error::Internal(format!("--queue: {e}")))?;
        let (results, _) = RecordDir::open(backend, "results", "json", RecordKind::Result)?;
        let inner = Arc::new(Inner {
            service,
            results,
            pool,
            bridge,
            limits,
            opts,
            compute: compute_pool(limits.threads)?,
            stopping: AtomicBool::new(false),
            feeding: AtomicBool::new(true),
            held: Mutex::new(BTreeSet::new()),
            down: Mutex::new(None),
            depth: AtomicU64::new(0),
            active: AtomicU64::new(0),
            claimed: AtomicU64::new(0),
            expired: AtomicU64::new(0),
            retried: AtomicU64::new(0),
            computed: AtomicU64::new(0),
            reused: AtomicU64::new(0),
            rejected_items: AtomicU64::new(0),
            rejected_queue: AtomicU64::new(0),
        });
        let pool = inner.pool.clone();
        let migrated = inner.bridge.run(Duration::from_secs(60), async move {
            let mut client = pool.get().await.map_err(|e| e.to_string())?;
            migrate::migrate(&mut client)
                .await
                .map_err(|e| e.to_string())
        });
        match migrated {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => return Err(Error::Internal(format!("--queue: {e}"))),
            Err(_) => return Err(Error::Internal("--queue: no answer within 60 s".into())),
        }
        inner.hand_back()?;
        worker::start(&inner)?;
        Ok(Postgres { inner })
    }
}

impl Queue for Postgres {
    fn submit(&self, body: &[u8]) -> Result<(JobView, bool), Error> {
        let inner = &self.inner;
        let items = expand_counted(body, inner.limits.max_items, &inner.rejected_items)?;
        let id = job_id(&items);
        let mut idx = Vec::with_capacity(items.len());
        let mut keys = Vec::with_capacity(items.len());
        let mut texts = Vec::with_capacity(items.len());
        for (k, item) in items.iter().enumerate() {
            idx.push(k as i32);
            keys.push(item.hash());
            texts.push(
                serde_json::to_string(item)
                    .map_err(|e| Error::Internal(format!("encoding item {k}: {e}")))?,
            );
        }
        let max_active = inner.limits.max_active as i64;
        let job = id.clone();
        let created = inner.call(move |mut c| async move {
            let tx = c.transaction().await.map_err(|e| db_error(&e))?;
            tx.execute("SELECT pg_advisory_xact_lock($1)", &[&SUBMIT_LOCK])
                .await
                .map_err(|e| db_error(&e))?;
            let known = tx
                .query_opt("SELECT cancelled FROM graspd_jobs WHERE id = $1", &[&job])
                .await
                .map_err(|e| db_error(&e))?;
            if let Some(row) = known {
                if row.get::<_, bool>(0) {
                    tx.execute(
                        "UPDATE graspd_jobs SET cancelled = false, finished = NULL WHERE id = $1",
                        &[&job],
                    )
                    .await
                    .map_err(|e| db_error(&e))?;
                }
                tx.commit().await.map_err(|e| db_error(&e))?;
                return Ok(Some(false));
            }
            let active: i64 = tx
                .query_one(
                    "SELECT count(*) FROM graspd_jobs \
                     WHERE NOT cancelled AND finished IS NULL AND error IS NULL",
                    &[],
                )
                .await
                .map_err(|e| db_error(&e))?
                .get(0);
            if active >= max_active {
                return Ok(None);
            }
            tx.execute(
                "INSERT INTO graspd_jobs (id, created, total) VALUES ($1, $2, $3)",
                &[&job, &now(), &(idx.len() as i32)],
            )
            .await
            .map_err(|e| db_error(&e))?;
            tx.execute(
                "INSERT INTO graspd_items (job_id, idx, key, item) \
                 SELECT $1, * FROM unnest($2::int4[], $3::text[], $4::text[])",
                &[&job, &idx, &keys, &texts],
            )
            .await
            .map_err(|e| db_error(&e))?;
            tx.commit().await.map_err(|e| db_error(&e))?;
            Ok(Some(true))
        })?;
        match created {
            None => {
                inner.rejected_queue.fetch_add(1, Ordering::Relaxed);
                Err(Error::JobQueueFull {
                    limit: inner.limits.max_active,
                })
            }
            Some(created) => Ok((self.get(&id)?, created)),
        }
    }

    fn get(&self, id: &str) -> Result<JobView, Error> {
        let job = id.to_owned();
        let row = self.inner.call(move |c| async move {
            c.query_opt(&format!("{VIEW} WHERE j.id = $1 GROUP BY j.id"), &[&job])
                .await
                .map_err(|e| db_error(&e))
        })?;
        match row {
            Some(row) => self.inner.view(&row),
            None => Err(Error::JobNotFound { id: id.to_owned() }),
        }
    }

    fn list(&self) -> Result<Vec<JobView>, Error> {
        let rows = self.inner.call(move |c| async move {
            c.query(&format!("{VIEW} GROUP BY j.id ORDER BY j.seq"), &[])
                .await
                .map_err(|e| db_error(&e))
        })?;
        rows.iter().map(|r| self.inner.view(r)).collect()
    }

    fn cancel(&self, id: &str) -> Result<JobView, Error> {
        let job = id.to_owned();
        self.inner.call(move |c| async move {
            c.execute(
                "UPDATE graspd_jobs j SET cancelled = true, finished = $2 \
                 WHERE id = $1 AND NOT cancelled AND error IS NULL AND EXISTS \
                 (SELECT 1 FROM graspd_items i WHERE i.job_id = j.id AND i.state <> 'done')",
                &[&job, &now()],
            )
            .await
            .map_err(|e| db_error(&e))
        })?;
        self.get(id)
    }

    fn next_line(&self, id: &str, index: usize) -> Result<Next, Error> {
        let job = id.to_owned();
        let at = i32::try_from(index).unwrap_or(i32::MAX);
        let row = self.inner.call(move |c| async move {
            c.query_opt(
                "SELECT i.state, i.key, i.item, \
                 j.cancelled OR j.error IS NOT NULL \
                 FROM graspd_jobs j LEFT JOIN graspd_items i ON i.job_id = j.id AND i.idx = $2 \
                 WHERE j.id = $1",
                &[&job, &at],
            )
            .await
            .map_err(|e| db_error(&e))
        })?;
        let Some(row) = row else {
            return Err(Error::JobNotFound { id: id.to_owned() });
        };
        let state: Option<String> = row.get(0);
        let ended: bool = row.get(3);
        match state.as_deref() {
            None => Ok(Next::End),
            Some("done") => {
                let key: String = row.get(1);
                let item: Item = serde_json::from_str(&row.get::<_, String>(2))
                    .map_err(|e| Error::Internal(format!("item {index} of job {id}: {e}")))?;
                let outcome = self.inner.stored(&key)?.ok_or_else(|| {
                    Error::Internal(format!("the result of item {index} of job {id} is gone"))
                })?;
                Ok(Next::Line(line(index, &item, &key, &outcome)))
            }
            Some(_) if ended => Ok(Next::End),
            Some(_) => Ok(Next::Pending),
        }
    }

    fn metrics(&self) -> JobMetrics {
        let i = &self.inner;
        let n = |a: &AtomicU64| a.load(Ordering::Relaxed);
        JobMetrics {
            active: n(&i.active),
            workers: i.limits.workers.max(1) as u64,
            max_active: i.limits.max_active as u64,
            max_items: i.limits.max_items as u64,
            computed: n(&i.computed),
            reused: n(&i.reused),
            rejected_items: n(&i.rejected_items),
            rejected_queue: n(&i.rejected_queue),
            depth: n(&i.depth),
            claimed: n(&i.claimed),
            expired: n(&i.expired),
            retried: n(&i.retried),
            write_retries: 0,
        }
    }

    fn ready(&self) -> Result<(), String> {
        match &*crate::object::record::lock(&self.inner.down) {
            None => Ok(()),
            Some(why) => Err(why.clone()),
        }
    }

    fn shutdown(&self) {
        if self.inner.stopping.swap(true, Ordering::AcqRel) {
            return;
        }
        // A claim in flight commits after this; wait for the feeder to stop so that
        // the process does not exit holding it (it would wait for its lease to run out).
        let deadline = std::time::Instant::now() + CALL_TIMEOUT + Duration::from_secs(1);
        while self.inner.feeding.load(Ordering::Acquire) && std::time::Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(10));
        }
        match self.inner.hand_back() {
            Ok(n) => tracing::info!(items = n, "leases handed back"),
            Err(e) => tracing::warn!(why = %e, "leases not handed back; they run out instead"),
        }
    }
}

impl Drop for Postgres {
    fn drop(&mut self) {
        self.inner.stopping.store(true, Ordering::Release);
    }
}
