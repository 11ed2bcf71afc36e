//! The shared queue's state and its database calls: each on the bridge, within a
//! timeout, with the failures told apart (unavailable or ours).

use crate::object::bridge::Bridge;
use crate::object::record::RecordDir;
use crate::service::jobs::{JobLimits, Outcome};
use crate::service::{Error, Service};
use deadpool_postgres::Pool;
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, AtomicU64};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Longest wait for one database call, a connection included.
pub(super) const CALL_TIMEOUT: Duration = Duration::from_secs(5);

/// How the shared queue is set up.
#[derive(Clone, Debug)]
pub struct PgOptions {
    /// `postgres://user:password@host:port/db`.
    pub url: String,
    /// This replica's name, in leases and in each result it computes.
    pub replica: String,
    /// How long a claim holds without a heartbeat.
    pub lease: Duration,
}

/// The queue's state, shared by its workers, its heartbeat and its calls.
pub(super) struct Inner {
    pub(super) service: Arc<Service>,
    pub(super) results: RecordDir,
    pub(super) pool: Pool,
    pub(super) bridge: Bridge,
    pub(super) limits: JobLimits,
    pub(super) opts: PgOptions,
    pub(super) compute: rayon::ThreadPool,
    pub(super) stopping: AtomicBool,
    /// Whether the feeder still runs (it may be in the middle of a claim).
    pub(super) feeding: AtomicBool,
    /// The items this replica is computing now: the heartbeat renews only these.
    pub(super) held: Mutex<BTreeSet<(String, i32)>>,
    /// The last check of the database: `None` when it answered.
    pub(super) down: Mutex<Option<String>>,
    pub(super) depth: AtomicU64,
    pub(super) active: AtomicU64,
    pub(super) claimed: AtomicU64,
    pub(super) expired: AtomicU64,
    pub(super) retried: AtomicU64,
    pub(super) computed: AtomicU64,
    pub(super) reused: AtomicU64,
    pub(super) rejected_items: AtomicU64,
    pub(super) rejected_queue: AtomicU64,
}

/// A failed database call: the queue is unavailable, or (a statement we got wrong)
/// an internal error.
pub(super) fn db_error(e: &tokio_postgres::Error) -> Error {
    use tokio_postgres::error::SqlState;
    let code = e.code().map(SqlState::code).unwrap_or("");
    // Connection failures, operator intervention (a restart), too many connections.
    let transient = code.is_empty()
        || code.starts_with("08")
        || code.starts_with("57")
        || code.starts_with("53");
    if transient {
        unavailable(e.to_string())
    } else {
        Error::Internal(format!("job queue: {e}"))
    }
}

pub(super) fn unavailable(cause: String) -> Error {
    Error::Unavailable {
        detail: "the job queue (PostgreSQL) is unavailable; nothing was changed, retry shortly"
            .to_owned(),
        cause: format!("job queue: {cause}"),
    }
}

impl Inner {
    /// Runs `f` with a pooled connection on the bridge, within the call timeout.
    pub(super) fn call<T, F, Fut>(&self, f: F) -> Result<T, Error>
    where
        T: Send + 'static,
        F: FnOnce(deadpool_postgres::Object) -> Fut + Send + 'static,
        Fut: Future<Output = Result<T, Error>> + Send,
    {
        let pool = self.pool.clone();
        let out = self.bridge.run(CALL_TIMEOUT, async move {
            let client = pool.get().await.map_err(|e| unavailable(e.to_string()))?;
            f(client).await
        });
        out.unwrap_or_else(|_| Err(unavailable(format!("no answer within {CALL_TIMEOUT:?}"))))
    }

    /// Puts every item this replica holds back in the queue.
    pub(super) fn hand_back(&self) -> Result<u64, Error> {
        let replica = self.opts.replica.clone();
        self.call(move |c| async move {
            c.execute(
                "UPDATE graspd_items SET state = 'queued', replica = NULL, lease_until = NULL \
                 WHERE replica = $1 AND state = 'claimed'",
                &[&replica],
            )
            .await
            .map_err(|e| db_error(&e))
        })
    }

    /// The stored result of item `key`.
    pub(super) fn stored(&self, key: &str) -> Result<Option<Outcome>, Error> {
        Ok(self
            .results
            .fetch(key)?
            .and_then(|b| Outcome::from_bytes(&b)))
    }
}
