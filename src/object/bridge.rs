//! A small tokio runtime of its own for the clients that only speak async (the
//! object_store client, the PostgreSQL driver), so that the stores and the job queue
//! keep their synchronous API and can be called from any thread: a worker, a
//! `spawn_blocking` task, or an async handler, without the "runtime inside a runtime"
//! panic of `block_on`.

use std::future::Future;
use std::time::Duration;

/// A runtime on threads of its own; every call waits at most its timeout.
pub struct Bridge {
    /// `Option` so that drop can hand it to `shutdown_background`, which, unlike a
    /// plain drop, may run inside another runtime (an async test dropping the service).
    rt: Option<tokio::runtime::Runtime>,
}

/// The call did not finish within its timeout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TimedOut;

impl Bridge {
    /// Starts a runtime of `threads` worker threads named `name-<k>`.
    pub fn new(name: &str, threads: usize) -> std::io::Result<Bridge> {
        let name = name.to_owned();
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(threads.max(1))
            .thread_name(name)
            .enable_all()
            .build()?;
        Ok(Bridge { rt: Some(rt) })
    }

    /// Runs `fut` on the bridge's runtime and waits for it, at most `timeout`.
    pub fn run<T, F>(&self, timeout: Duration, fut: F) -> Result<T, TimedOut>
    where
        T: Send + 'static,
        F: Future<Output = T> + Send + 'static,
    {
        let Some(rt) = &self.rt else {
            return Err(TimedOut);
        };
        let (tx, rx) = std::sync::mpsc::sync_channel(1);
        rt.spawn(async move {
            let out = tokio::time::timeout(timeout, fut).await;
            let _ = tx.send(out);
        });
        // The task always sends (the timeout bounds it); a closed channel means the
        // runtime is shutting down, which is a timeout to the caller.
        match rx.recv() {
            Ok(Ok(v)) => Ok(v),
            _ => Err(TimedOut),
        }
    }

    /// Spawns `fut` on the bridge's runtime without waiting for it.
    pub fn spawn<F>(&self, fut: F)
    where
        F: Future<Output = ()> + Send + 'static,
    {
        if let Some(rt) = &self.rt {
            rt.spawn(fut);
        }
    }
}

impl Drop for Bridge {
    fn drop(&mut self) {
        if let Some(rt) = self.rt.take() {
            rt.shutdown_background();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_and_times_out() {
        let bridge = Bridge::new("test-bridge", 1).unwrap();
        assert_eq!(bridge.run(Duration::from_secs(5), async { 7 }), Ok(7));
        let slow = bridge.run(Duration::from_millis(20), async {
            tokio::time::sleep(Duration::from_secs(5)).await;
        });
        assert_eq!(slow, Err(TimedOut));
    }

    #[tokio::test]
    async fn callable_and_droppable_inside_another_runtime() {
        let bridge = Bridge::new("test-bridge", 1).unwrap();
        // Blocks this runtime's thread, which is what a synchronous store call does.
        let v = bridge.run(Duration::from_secs(5), async { 3 });
        assert_eq!(v, Ok(3));
        drop(bridge);
    }
}
