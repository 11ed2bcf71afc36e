//! The scene routes: store a scene (JSON or YAML), list, show (JSON or YAML), delete.
//! A stored scene is named in a request as `"scene": "scene:<id>"`; the store is the
//! service's ([`crate::service::scenes::Scenes`]).

use super::error::ApiError;
use super::evaluate::stored_response;
use super::extract::read_body;
use super::hands::{body_format, document};
use super::objects::blocking;
use super::state::AppState;
use crate::service::hands::DocFormat;
use crate::wire::listing::{Deleted, SceneList, SceneSummary};
use crate::wire::obstacles::SceneSpec;
use axum::Json;
use axum::extract::{Path, Request, State};
use axum::http::HeaderMap;
use axum::response::Response;

/// `POST /v1/scenes`: 201 with `Location` when new, 200 when this scene was stored
/// before. Every object it names must exist and every value be valid: the scene is
/// resolved (its clouds voxelised) before it is stored, so a later search cannot be the
/// first to find it broken.
pub async fn scenes_create(
    State(state): State<AppState>,
    req: Request,
) -> Result<Response, ApiError> {
    let format = body_format(req.headers())?;
    let (parts, body) = req.into_parts();
    let bytes = read_body(&parts.headers, body, state.config.limits.upload_body_bytes).await?;
    let service = state.service.clone();
    // Decoding and voxelising a cloud is CPU work: it takes a slot of the CPU gate.
    let put = state
        .cpu
        .run(move || {
            let spec = SceneSpec::parse(&bytes, format == DocFormat::Yaml)?;
            service.scenes.put(spec, &*service).map(|(put, _)| put)
        })
        .await??;
    let body = SceneSummary::of(&put.id, &put.doc);
    stored_response(put.created, &body, &format!("/v1/scenes/{}", put.id))
}

/// `GET /v1/scenes`.
pub async fn scenes_index(State(state): State<AppState>) -> Result<Json<SceneList>, ApiError> {
    let service = state.service.clone();
    let scenes = blocking(move || service.scenes.list()).await?;
    let scenes = scenes
        .iter()
        .map(|(id, spec)| SceneSummary::of(id, spec))
        .collect();
    Ok(Json(SceneList { scenes }))
}

/// `GET /v1/scenes/{id}`: the scene as stored, JSON or YAML when `Accept` prefers it.
pub async fn scenes_show(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let service = state.service.clone();
    let spec = blocking(move || service.scenes.get(&id)).await?;
    document(&headers, &*spec, SceneSpec::to_yaml)
}

/// `DELETE /v1/scenes/{id}`: 200 with `{id, deleted}`, as for objects and hands.
pub async fn scenes_delete(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Deleted>, ApiError> {
    let service = state.service.clone();
    let id2 = id.clone();
    blocking(move || service.scenes.delete(&id2)).await?;
    Ok(Json(Deleted { id, deleted: true }))
}
