//! `GET /v1/objects/{id}/mesh?format=glb|stl|obj`: the object's prepared surface, the
//! triangles graspd uses, in metres, in the object frame.

use super::error::ApiError;
use super::extract::query_map;
use super::state::AppState;
use crate::service::MeshExport;
use crate::wire::scene::GLB_MEDIA;
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};

/// The formats, as `format=` names them, with their media types.
const FORMATS: [(&str, MeshExport, &str); 3] = [
    ("glb", MeshExport::Glb, GLB_MEDIA),
    ("stl", MeshExport::Stl, "model/stl"),
    ("obj", MeshExport::Obj, "model/obj"),
];

/// `GET /v1/objects/{id}/mesh`; `format` defaults to `glb`.
pub async fn objects_mesh(
    State(state): State<AppState>,
    Path(id): Path<String>,
    uri: Uri,
) -> Result<Response, ApiError> {
    let query = query_map(&uri)?;
    if let Some(key) = query.keys().find(|k| k.as_str() != "format") {
        return Err(ApiError::BadQuery {
            parameter: key.clone(),
            message: format!("unknown parameter {key:?}; accepted: format"),
        });
    }
    let wanted = query.get("format").map_or("glb", String::as_str);
    let Some(&(_, format, media)) = FORMATS.iter().find(|(name, ..)| *name == wanted) else {
        return Err(ApiError::BadQuery {
            parameter: "format".to_owned(),
            message: format!("{wanted:?} is not a mesh format; one of glb, stl, obj"),
        });
    };
    let service = state.service.clone();
    // A stored object may be rebuilt from its record first: CPU work.
    let body = state
        .cpu
        .run(move || service.objects.export(&id, format))
        .await??;
    let mut resp = (StatusCode::OK, body).into_response();
    resp.headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(media));
    Ok(resp)
}
