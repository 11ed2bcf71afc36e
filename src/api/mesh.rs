//! `GET /v1/objects/{id}/mesh?format=glb|stl|obj`: the object's prepared surface, the
//! triangles graspd uses, in metres, in the object frame.

use super::error::ApiError;
use super::extract::query_map;
use super::state::AppState;
use crate::object::export::{to_obj, to_stl};
use crate::service;
use crate::wire::scene::{GLB_MEDIA, object_scene};
use axum::extract::{Path, State};
use axum::http::{HeaderValue, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};

/// The formats, as `format=` names them, with their media types.
const FORMATS: [(&str, &str); 3] = [
    ("glb", GLB_MEDIA),
    ("stl", "model/stl"),
    ("obj", "model/obj"),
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
    let Some(&(format, media)) = FORMATS.iter().find(|(name, _)| *name == wanted) else {
        return Err(ApiError::BadQuery {
            parameter: "format".to_owned(),
            message: format!("{wanted:?} is not a mesh format; one of glb, stl, obj"),
        });
    };
    let service = state.service.clone();
    // A stored object may be rebuilt from its record first: CPU work.
    let body = state
        .cpu
        .run(move || -> Result<Vec<u8>, service::Error> {
            let object = service.objects.prepared(&id)?;
            Ok(match format {
                "stl" => to_stl(&object),
                "obj" => to_obj(&object).into_bytes(),
                _ => object_scene(&object)
                    .map_err(|e| service::Error::Internal(format!("writing the scene: {e}")))?,
            })
        })
        .await??;
    let mut resp = (StatusCode::OK, body).into_response();
    resp.headers_mut()
        .insert(header::CONTENT_TYPE, HeaderValue::from_static(media));
    Ok(resp)
}
