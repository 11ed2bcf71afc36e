//! The accept loop: each connection served by hyper with a header read timeout, at most
//! `max_connections` at once, and a graceful stop.
//!
//! `axum::serve` sets neither: a client that sends a header line a second, or opens a
//! connection and says nothing, held it for ever, and a few thousand of them took the
//! service down without sending one full request. Here hyper closes a connection whose
//! request head has not arrived within `header_read_timeout`; its timer runs whenever
//! the connection waits for a head, so it also closes a kept-alive connection left idle
//! that long. Past `max_connections` the loop stops accepting until one closes: new
//! connections wait in the kernel's backlog, the open ones are unharmed, and memory
//! stays bounded.

use axum::Router;
use hyper_util::rt::{TokioExecutor, TokioIo, TokioTimer};
use hyper_util::server::conn::auto::Builder;
use hyper_util::server::graceful::GracefulShutdown;
use hyper_util::service::TowerToHyperService;
use std::sync::Arc;
use std::time::Duration;
use tokio::net::TcpListener;
use tokio::sync::Semaphore;

/// How to serve each connection.
#[derive(Clone, Copy, Debug)]
pub struct Listening {
    /// Longest wait for a request head (and for the next one on a kept-alive connection).
    pub header_read_timeout: Duration,
    /// Connections served at once.
    pub max_connections: usize,
}

/// Serves `app` on `listener` until `stop` resolves; then stops accepting and tells
/// every connection to finish its request in flight and close. Resolves when all have
/// closed (the caller bounds that wait).
pub async fn serve(
    listener: TcpListener,
    app: Router,
    listening: Listening,
    stop: impl Future<Output = ()>,
) {
    let permits = Arc::new(Semaphore::new(listening.max_connections.max(1)));
    let graceful = GracefulShutdown::new();
    let mut builder = Builder::new(TokioExecutor::new());
    builder
        .http1()
        .timer(TokioTimer::new())
        .header_read_timeout(listening.header_read_timeout);
    let mut stop = std::pin::pin!(stop);
    loop {
        let permit = tokio::select! {
            p = permits.clone().acquire_owned() => match p {
                Ok(p) => p,
                Err(_) => break,
            },
            () = &mut stop => break,
        };
        let stream = tokio::select! {
            accepted = listener.accept() => match accepted {
                Ok((stream, _)) => stream,
                Err(e) => {
                    // Out of file descriptors or a connection reset before it was taken:
                    // the listener itself is fine; wait a moment rather than spin.
                    tracing::warn!(error = %e, "accepting a connection failed");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            },
            () = &mut stop => break,
        };
        let _ = stream.set_nodelay(true);
        let service = TowerToHyperService::new(app.clone());
        let conn = builder
            .serve_connection_with_upgrades(TokioIo::new(stream), service)
            .into_owned();
        let conn = graceful.watch(conn);
        tokio::spawn(async move {
            if let Err(e) = conn.await {
                tracing::debug!(error = %e, "connection closed with an error");
            }
            drop(permit);
        });
    }
    drop(listener);
    graceful.shutdown().await;
}
