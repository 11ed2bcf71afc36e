//! The hand routes: store a hand description (JSON or YAML), list, show (JSON or
//! YAML), delete. The store and the built-ins are the service's
//! ([`crate::service::Hands`]).

use super::error::ApiError;
use super::evaluate::{json_bytes, stored_response};
use super::extract::{media_type, prefers, read_body};
use super::objects::blocking;
use super::state::AppState;
use crate::service::hands::{DocFormat, parse};
use crate::wire::listing::{Deleted, HandCreated, HandList};
use axum::Json;
use axum::extract::{Path, Request, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};

/// Media types a hand description or a scene may be posted as, as the 415 answer
/// lists them.
const ACCEPTED: &str =
    "application/json, or YAML as application/yaml, application/x-yaml or text/yaml";

/// The YAML media types, in the order of preference for answers.
pub(super) const YAML_MEDIA: &[&str] = &["application/yaml", "application/x-yaml", "text/yaml"];

/// JSON or YAML, by `Content-Type`; anything else is a 415 that lists both.
pub(super) fn body_format(headers: &HeaderMap) -> Result<DocFormat, ApiError> {
    match media_type(headers) {
        Some(m)
            if m == "application/json"
                || (m.starts_with("application/") && m.ends_with("+json")) =>
        {
            Ok(DocFormat::Json)
        }
        Some(m) if YAML_MEDIA.contains(&m.as_str()) => Ok(DocFormat::Yaml),
        got => Err(ApiError::UnsupportedMediaType {
            expected: ACCEPTED,
            got,
        }),
    }
}

/// `POST /v1/hands`: 201 with `Location` when new, 200 when this description was
/// stored before.
pub async fn hands_create(
    State(state): State<AppState>,
    req: Request,
) -> Result<Response, ApiError> {
    let format = body_format(req.headers())?;
    let (parts, body) = req.into_parts();
    let bytes = read_body(&parts.headers, body, state.config.limits.upload_body_bytes).await?;
    let service = state.service.clone();
    // A URDF block means parsing XML and sampling joint grids: CPU work, so it takes
    // a slot of the CPU gate like any other upload.
    let put = state
        .cpu
        .run(move || {
            let description = parse(&bytes, format)?;
            service.hands.put(description)
        })
        .await??;
    let d = &put.doc;
    let body = HandCreated {
        id: put.id.clone(),
        name: d.name.clone(),
        kind: d.kind,
        fingers: d.finger_count(),
        description: (**d).clone(),
        warnings: crate::wire::plausible::hand_lengths(d, ""),
    };
    stored_response(put.created, &body, &format!("/v1/hands/{}", put.id))
}

/// `GET /v1/hands`.
pub async fn hands_index(State(state): State<AppState>) -> Result<Json<HandList>, ApiError> {
    let service = state.service.clone();
    let hands = blocking(move || service.hands.list()).await?;
    Ok(Json(HandList { hands }))
}

/// `GET /v1/hands/{id}`: the description as JSON, or as YAML when `Accept` prefers it.
pub async fn hands_show(
    State(state): State<AppState>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, ApiError> {
    let service = state.service.clone();
    // A hand stored through another replica is read from the shared store.
    let d = blocking(move || service.hands.get(&id)).await?;
    document(&headers, &*d, |d| d.to_yaml())
}

/// A stored document (a hand description, a scene) as JSON, or as YAML when `Accept`
/// prefers it.
pub(super) fn document<T: serde::Serialize>(
    headers: &HeaderMap,
    doc: &T,
    yaml: impl FnOnce(&T) -> String,
) -> Result<Response, ApiError> {
    let mut resp = if prefers(headers, YAML_MEDIA) {
        let mut resp = yaml(doc).into_response();
        resp.headers_mut().insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/yaml"),
        );
        resp
    } else {
        let body = serde_json::to_vec(doc).map_err(|e| ApiError::Internal(e.to_string()))?;
        json_bytes(StatusCode::OK, body)
    };
    // The answer depends on Accept: a cache must not serve one form for the other.
    resp.headers_mut()
        .insert(header::VARY, HeaderValue::from_static("accept"));
    Ok(resp)
}

/// `DELETE /v1/hands/{id}`: 200 with `{id, deleted}`, as for objects; built-ins are
/// refused (403 `read-only`).
pub async fn hands_delete(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Deleted>, ApiError> {
    let service = state.service.clone();
    let id2 = id.clone();
    super::objects::blocking(move || service.hands.delete(&id2)).await?;
    Ok(Json(Deleted { id, deleted: true }))
}

#[cfg(test)]
mod tests {
    use super::YAML_MEDIA;
    use crate::api::extract::prefers;
    use axum::http::{HeaderMap, HeaderValue, header};

    fn prefers_yaml(h: &HeaderMap) -> bool {
        prefers(h, YAML_MEDIA)
    }

    macro_rules! accept {
        ($name:ident, $accept:expr, $yaml:expr) => {
            #[test]
            fn $name() {
                let mut h = HeaderMap::new();
                if let Some(a) = $accept {
                    h.insert(header::ACCEPT, HeaderValue::from_static(a));
                }
                assert_eq!(prefers_yaml(&h), $yaml, "{:?}", $accept);
            }
        };
    }
    accept!(none, None::<&'static str>, false);
    accept!(yaml, Some("application/yaml"), true);
    accept!(x_yaml, Some("application/x-yaml"), true);
    accept!(text_yaml, Some("text/yaml; charset=utf-8"), true);
    accept!(json, Some("application/json"), false);
    accept!(any, Some("*/*"), false);
    accept!(yaml_over_any, Some("application/yaml, */*;q=0.8"), true);
    accept!(
        json_preferred,
        Some("application/yaml;q=0.5, application/json"),
        false
    );
    accept!(
        tie_is_json,
        Some("application/json, application/yaml"),
        false
    );
    accept!(yaml_refused, Some("application/yaml;q=0"), false);
    accept!(other_only, Some("text/html"), false);
}
