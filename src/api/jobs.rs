//! The job routes: submit (`POST /v1/jobs`), list, show, cancel, the results as NDJSON
//! and the progress as Server-Sent Events. The queue is [`crate::service::jobs`].

use super::error::ApiError;
use super::evaluate::json_bytes;
use super::extract::JsonBody;
use super::objects::blocking;
use super::state::AppState;
use crate::service::jobs::{JobStatus, JobView, Next};
use axum::Json;
use axum::body::{Body, Bytes};
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use futures_util::stream::{self, Stream};
use serde::Serialize;
use std::convert::Infallible;
use std::time::Duration;

/// How often a stream looks for newly finished items.
const POLL: Duration = Duration::from_millis(100);

/// `GET /v1/jobs` answer.
#[derive(Serialize)]
pub struct JobList {
    pub jobs: Vec<JobView>,
}

/// `POST /v1/jobs`: 202 with `Location` for a new job, 200 with the stored one when the
/// same job was submitted before.
pub async fn jobs_create(
    State(state): State<AppState>,
    JsonBody(body): JsonBody,
) -> Result<Response, ApiError> {
    let jobs = state.jobs.clone();
    let (view, created) = blocking(move || jobs.submit(&body)).await?;
    let bytes = serde_json::to_vec(&view).map_err(|e| ApiError::Internal(e.to_string()))?;
    let status = if created {
        StatusCode::ACCEPTED
    } else {
        StatusCode::OK
    };
    let mut resp = json_bytes(status, bytes);
    if let Ok(location) = HeaderValue::from_str(&format!("/v1/jobs/{}", view.id)) {
        resp.headers_mut().insert(header::LOCATION, location);
    }
    Ok(resp)
}

/// `GET /v1/jobs`.
pub async fn jobs_index(State(state): State<AppState>) -> Result<Json<JobList>, ApiError> {
    let jobs = state.jobs.clone();
    Ok(Json(JobList {
        jobs: blocking(move || jobs.list()).await?,
    }))
}

/// `GET /v1/jobs/{id}`.
pub async fn jobs_show(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, ApiError> {
    Ok(Json(view_of(&state, &id).await?))
}

/// Job `id`'s view, off the async runtime (the shared queue asks its database).
async fn view_of(state: &AppState, id: &str) -> Result<JobView, ApiError> {
    let (jobs, id) = (state.jobs.clone(), id.to_owned());
    blocking(move || jobs.get(&id)).await
}

/// `DELETE /v1/jobs/{id}`: cancels it; its finished items stay.
pub async fn jobs_delete(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<JobView>, ApiError> {
    let jobs = state.jobs.clone();
    Ok(Json(blocking(move || jobs.cancel(&id)).await?))
}

/// `GET /v1/jobs/{id}/results`: one NDJSON line per finished item, in item order,
/// streamed as the items finish until the job ends.
pub async fn jobs_results(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    view_of(&state, &id).await?;
    let lines = stream::unfold((state, id, 0usize), |(state, id, index)| async move {
        loop {
            let jobs = state.jobs.clone();
            let job = id.clone();
            let next = tokio::task::spawn_blocking(move || jobs.next_line(&job, index)).await;
            match next {
                Ok(Ok(Next::Line(line))) => {
                    return Some((
                        Ok::<_, Infallible>(Bytes::from(line)),
                        (state, id, index + 1),
                    ));
                }
                Ok(Ok(Next::Pending)) => tokio::time::sleep(POLL).await,
                // The job ended, or the store failed mid-stream (logged by the queue):
                // the stream ends where the results do.
                _ => return None,
            }
        }
    });
    let mut resp = Body::from_stream(lines).into_response();
    resp.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/x-ndjson"),
    );
    Ok(resp)
}

/// `GET /v1/jobs/{id}/events`: a `progress` event (the job's view) whenever it changes,
/// then one `end` event once it is done, failed or cancelled.
pub async fn jobs_events(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Sse<impl Stream<Item = Result<Event, Infallible>>>, ApiError> {
    view_of(&state, &id).await?;
    let events = stream::unfold(
        (state, id, None::<(JobStatus, u64)>, false),
        |(state, id, last, ended)| async move {
            if ended {
                return None;
            }
            loop {
                let view = view_of(&state, &id).await.ok()?;
                let now = (view.status, view.done);
                let finished = !matches!(view.status, JobStatus::Queued | JobStatus::Running);
                if Some(now) != last || finished {
                    let data = serde_json::to_string(&view).unwrap_or_default();
                    let name = if finished { "end" } else { "progress" };
                    let event = Event::default().event(name).data(data);
                    return Some((Ok(event), (state, id, Some(now), finished)));
                }
                tokio::time::sleep(POLL).await;
            }
        },
    );
    Ok(Sse::new(events).keep_alive(KeepAlive::default()))
}
