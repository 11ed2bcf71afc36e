//! The HTTP service (axum on tokio).
//!
//! [`app`] builds the router from [`ROUTES`] (`routes.rs`), the one table of every
//! route it serves (the openapi contract test compares the two), wrapped in the middleware
//! of [`middleware`]. [`serve`] binds, marks the service ready and shuts down
//! gracefully on SIGTERM or Ctrl-C. Everything else is the service's (`crate::service`):
//! handlers parse HTTP, call it, and answer.

pub mod cpu;
pub mod error;
pub mod evaluate;
pub mod extract;
pub mod hands;
pub mod health;
pub mod jobs;
pub mod listen;
pub mod logs;
pub mod mesh;
pub mod metrics;
pub mod middleware;
pub mod objects;
pub mod routes;
pub mod scenes;
pub mod search;
pub mod state;
pub mod viewer;

pub use error::ApiError;
pub use routes::{ROUTES, Route, route_template};
pub use state::AppState;

use crate::service::Config;
use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{Method, Uri};
use axum::routing::{MethodRouter, delete, get, post};
use std::future::Future;
use tower_http::catch_panic::CatchPanicLayer;

/// The handler of each entry of [`ROUTES`] (a `match`, so a route without a
/// handler, or a handler without a route, does not compile unnoticed).
fn handler(route: &Route, state: &AppState) -> MethodRouter<AppState> {
    match (route.method, route.path) {
        ("POST", "/v1/evaluate") => post(evaluate::evaluate_run),
        ("POST", "/v1/search") => post(search::search_run),
        // Multipart reads use axum's body limit; raw meshes are read by our own reader.
        ("POST", "/v1/objects") => post(objects::objects_create)
            .layer(DefaultBodyLimit::max(state.config.limits.upload_body_bytes)),
        ("GET", "/v1/objects") => get(objects::objects_index),
        ("GET", "/v1/objects/{id}") => get(objects::objects_show),
        ("DELETE", "/v1/objects/{id}") => delete(objects::objects_delete),
        ("GET", "/v1/objects/{id}/mesh") => get(mesh::objects_mesh),
        // The handler reads the body itself, within the upload limit.
        ("POST", "/v1/hands") => post(hands::hands_create),
        ("GET", "/v1/hands") => get(hands::hands_index),
        ("GET", "/v1/hands/{id}") => get(hands::hands_show),
        ("DELETE", "/v1/hands/{id}") => delete(hands::hands_delete),
        ("POST", "/v1/scenes") => post(scenes::scenes_create),
        ("GET", "/v1/scenes") => get(scenes::scenes_index),
        ("GET", "/v1/scenes/{id}") => get(scenes::scenes_show),
        ("DELETE", "/v1/scenes/{id}") => delete(scenes::scenes_delete),
        ("POST", "/v1/jobs") => post(jobs::jobs_create),
        ("GET", "/v1/jobs") => get(jobs::jobs_index),
        ("GET", "/v1/jobs/{id}") => get(jobs::jobs_show),
        ("DELETE", "/v1/jobs/{id}") => delete(jobs::jobs_delete),
        ("GET", "/v1/jobs/{id}/results") => get(jobs::jobs_results),
        ("GET", "/v1/jobs/{id}/events") => get(jobs::jobs_events),
        ("GET", "/healthz") => get(health::health_show),
        ("GET", "/readyz") => get(health::ready_show),
        ("GET", "/metrics") => get(health::metrics_show),
        ("GET", "/openapi.yaml") => get(health::openapi_show),
        ("GET", "/viewer") => get(viewer::viewer_index),
        ("GET", "/viewer/viewer.js") => get(viewer::viewer_js),
        ("GET", "/viewer/style.css") => get(viewer::viewer_css),
        (m, p) => unreachable!("route {m} {p} in ROUTES has no handler"),
    }
}

/// Builds the service's router (no server: tests drive it with `oneshot`).
pub fn app(state: AppState) -> Router {
    let mut router = Router::new();
    for route in ROUTES {
        router = router.route(route.path, handler(route, &state));
    }
    router
        .fallback(route_not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(CatchPanicLayer::custom(middleware::panic_response))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            middleware::auth,
        ))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            middleware::observe,
        ))
        .with_state(state)
}

async fn route_not_found(uri: Uri) -> ApiError {
    ApiError::RouteNotFound {
        path: uri.path().to_owned(),
    }
}

async fn method_not_allowed(method: Method, uri: Uri) -> ApiError {
    ApiError::MethodNotAllowed {
        method: method.to_string(),
        path: uri.path().to_owned(),
    }
}

/// Binds `config.addr` and serves until SIGTERM or Ctrl-C.
pub async fn serve(config: Config) -> anyhow::Result<()> {
    let addr = config.addr;
    let state = AppState::new(config).map_err(|e| anyhow::anyhow!("{e}"))?;
    let listener = tokio::net::TcpListener::bind(addr)
        .await
        .map_err(|e| anyhow::anyhow!("cannot listen on {addr}: {e}"))?;
    tracing::info!(addr = %listener.local_addr()?, "graspd listening");
    serve_on(listener, state, shutdown_signal()).await?;
    tracing::info!("graspd stopped");
    Ok(())
}

/// Serves `state` on `listener` until `shutdown` resolves, then stops accepting,
/// lets in-flight requests finish (at most `shutdown_grace`) and returns.
pub async fn serve_on(
    listener: tokio::net::TcpListener,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let grace = state.config.limits.shutdown_grace;
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let st = state.clone();
    let signal = async move {
        shutdown.await;
        st.set_ready(false);
        // Another replica takes this one's items now rather than when the leases run out.
        let jobs = st.jobs.clone();
        let _ = tokio::task::spawn_blocking(move || jobs.shutdown()).await;
        tracing::info!("shutting down: finishing in-flight requests");
        let _ = tx.send(());
    };
    state.set_ready(true);
    // Built-ins are prepared on first use; do it now, off the runtime, so the first
    // requests do not pay for it.
    let service = state.service.clone();
    tokio::task::spawn_blocking(move || service.objects.warm_up());
    let listening = listen::Listening {
        header_read_timeout: state.config.limits.header_read_timeout,
        max_connections: state.config.limits.max_connections,
    };
    let server = std::pin::pin!(listen::serve(listener, app(state), listening, signal));
    // After the signal, in-flight requests get `grace`; then the process stops anyway.
    let deadline = async move {
        if rx.await.is_ok() {
            tokio::time::sleep(grace).await;
        } else {
            std::future::pending::<()>().await;
        }
    };
    tokio::select! {
        () = server => Ok(()),
        _ = deadline => {
            tracing::warn!(?grace, "shutdown grace ran out; dropping remaining connections");
            Ok(())
        }
    }
}

/// Resolves on Ctrl-C or SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}
