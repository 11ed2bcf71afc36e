//! The object routes: upload a mesh or a URDF bundle, list, show, delete.

use super::error::ApiError;
use super::evaluate::{json_bytes, stored_response};
use super::extract::{declared_length, drain_refused, media_type, query_map, read_body};
use super::state::AppState;
use crate::service::cloud::{self, CloudFormat, CloudParams};
use crate::service::{BundlePart, Stored};
use crate::service::{MeshFormat, ObjectFormat, Surface, Units, ply_has_no_faces};
use crate::wire::WireError;
use crate::wire::listing::{Deleted, ObjectList, UploadResponse};
use axum::Json;
use axum::extract::{FromRequest, Multipart, Path, Request, State};
use axum::http::StatusCode;
use axum::response::Response;
use std::collections::BTreeMap;

/// Longest accepted `name`, and longest path of a bundle part.
const MAX_NAME: usize = 200;

/// Media types accepted for a raw mesh body (anything that is plainly not a mesh,
/// such as JSON, a form or multipart, is refused with 415).
const MESH_MEDIA: &[&str] = &[
    "application/octet-stream",
    "application/sla",
    "application/vnd.ms-pki.stl",
    "application/x-ply",
    "text/plain",
];

fn bad_query(parameter: &str, message: impl Into<String>) -> ApiError {
    ApiError::BadQuery {
        parameter: parameter.to_owned(),
        message: message.into(),
    }
}

/// Checks a bundle part's path: relative, `/`-separated, no `.`/`..`/empty
/// components, no backslashes, drive letters or control characters. The object
/// loader resolves paths only inside the bundle as well; this refuses escapes
/// before any byte is looked at, so nothing can ever name a file outside it.
pub fn check_part_path(path: &str) -> Result<(), String> {
    if path.is_empty() {
        return Err("a part has no name; name each part by its path in the bundle".into());
    }
    if path.len() > MAX_NAME {
        return Err(format!("part name longer than {MAX_NAME} bytes"));
    }
    if path
        .chars()
        .any(|c| c.is_control() || c == '\\' || c == ':')
    {
        return Err(format!(
            "part name {path:?} has a control character, '\\' or ':'"
        ));
    }
    if path.starts_with('/') {
        return Err(format!(
            "part name {path:?} is absolute; use a path relative to the bundle"
        ));
    }
    if path
        .split('/')
        .any(|c| c.is_empty() || c == "." || c == "..")
    {
        return Err(format!(
            "part name {path:?} has an empty, '.' or '..' component"
        ));
    }
    Ok(())
}

/// `POST /v1/objects?format=stl|obj|ply|dae|gltf|glb|urdf&units=m|cm|mm|in&surface=auto|visual|collision&name=...&crease_angle_deg=...`.
/// A single mesh file may leave `format` out: it is detected from the bytes, and the
/// report's `detected_format` says what was found.
pub async fn objects_create(
    State(state): State<AppState>,
    req: Request,
) -> Result<Response, ApiError> {
    let query = query_map(req.uri())?;
    for key in query.keys() {
        if !matches!(
            key.as_str(),
            "format"
                | "units"
                | "name"
                | "surface"
                | "crease_angle_deg"
                | "viewpoint"
                | "depth_scale"
        ) {
            return Err(bad_query(
                key,
                format!(
                    "unknown parameter {key:?}; accepted: format, units, surface, name, \
                     crease_angle_deg, viewpoint, depth_scale"
                ),
            ));
        }
    }
    let declared = match query.get("format") {
        None => None,
        Some(f) => Some(named::<ObjectFormat>(f).ok_or_else(|| {
            bad_query(
                "format",
                format!("{f:?} is not supported; one of {}", ObjectFormat::ACCEPTED),
            )
        })?),
    };
    let units = match query.get("units") {
        None => Units::M,
        Some(u) => named::<Units>(u).ok_or_else(|| {
            bad_query(
                "units",
                format!("{u:?} is not a unit; one of m, cm, mm, in"),
            )
        })?,
    };
    let surface = match query.get("surface") {
        None => Surface::Auto,
        Some(v) => v.parse::<Surface>().map_err(|m| bad_query("surface", m))?,
    };
    if declared != Some(ObjectFormat::Urdf) && surface != Surface::Auto {
        return Err(bad_query(
            "surface",
            "chooses between a URDF link's visual and collision geometry; a mesh file has \
             one surface, so leave it out (or use format=urdf)",
        ));
    }
    let name = query.get("name").cloned();
    if let Some(n) = &name
        && (n.is_empty() || n.len() > MAX_NAME || n.chars().any(char::is_control))
    {
        return Err(bad_query(
            "name",
            format!("must be 1 to {MAX_NAME} printable characters"),
        ));
    }
    let crease = match query.get("crease_angle_deg") {
        None => None,
        Some(c) => Some(
            c.parse::<f64>()
                .ok()
                .filter(|d| d.is_finite() && (0.0..=180.0).contains(d))
                .ok_or_else(|| {
                    bad_query(
                        "crease_angle_deg",
                        format!("{c:?} is not an angle in degrees from 0 to 180 (default 30)"),
                    )
                })?,
        ),
    };
    let limit = state.config.limits.upload_body_bytes;
    let service = state.service.clone();
    let multipart = media_type(req.headers()).as_deref() == Some("multipart/form-data");
    let mut detected = None;
    let cloud_only = |key: &str, formats: &str| -> Result<(), ApiError> {
        if query.contains_key(key) {
            return Err(bad_query(key, format!("only for {formats} uploads")));
        }
        Ok(())
    };
    let is_cloud = matches!(declared, Some(ObjectFormat::Pcd | ObjectFormat::Xyz));
    if declared != Some(ObjectFormat::Depth) {
        cloud_only("depth_scale", "format=depth")?;
    }
    let viewpoint = match query.get("viewpoint") {
        None => CloudParams::default(),
        Some(_) if declared == Some(ObjectFormat::Depth) => {
            return Err(bad_query(
                "viewpoint",
                "a depth image's viewpoint is its camera_pose part; leave viewpoint out",
            ));
        }
        Some(v) => parse_viewpoint(v)?,
    };
    if !is_cloud && declared != Some(ObjectFormat::Mesh(MeshFormat::Ply)) && declared.is_some() {
        cloud_only("viewpoint", "point cloud (pcd, xyz, ply without faces)")?;
    }
    let no_crease = || -> Result<(), ApiError> {
        match crease {
            Some(_) => Err(bad_query(
                "crease_angle_deg",
                "a point cloud has no edges to crease; leave it out",
            )),
            None => Ok(()),
        }
    };
    let stored: Stored = if declared == Some(ObjectFormat::Depth) {
        no_crease()?;
        let scale = match query.get("depth_scale") {
            None => 0.001,
            Some(v) => v
                .parse::<f64>()
                .ok()
                .filter(|s| s.is_finite() && *s > 0.0)
                .ok_or_else(|| {
                    bad_query(
                        "depth_scale",
                        format!(
                            "{v:?} is not a positive number of metres per unit (default 0.001)"
                        ),
                    )
                })?,
        };
        let parts = read_bundle(&state, req, None).await?;
        let (files, params) = depth_parts(parts, scale)?;
        state
            .cpu
            .run(move || service.objects.put_depth(files, name.as_deref(), params))
            .await??
    } else if declared == Some(ObjectFormat::Urdf) {
        let parts = read_bundle(&state, req, Some(".urdf")).await?;
        state
            .cpu
            .run(move || {
                service
                    .objects
                    .put_urdf(parts, units, surface, name.as_deref(), crease)
            })
            .await??
    } else if multipart && declared.is_none() {
        return Err(bad_query(
            "format",
            "missing: a multipart bundle needs it, format=urdf (a URDF and its meshes) or \
             format=gltf (a .gltf and its buffers)",
        ));
    } else if declared == Some(ObjectFormat::Mesh(MeshFormat::Gltf)) && multipart {
        let format = ObjectFormat::Mesh(MeshFormat::Gltf);
        // A .gltf with its .bin buffers: a bundle, like a URDF's.
        let parts = read_bundle(&state, req, Some(".gltf")).await?;
        state
            .cpu
            .run(move || {
                service
                    .objects
                    .put_mesh_bundle(parts, format, units, name.as_deref(), crease)
            })
            .await??
    } else {
        let got = media_type(req.headers());
        if let Some(m) = &got
            && !MESH_MEDIA.contains(&m.as_str())
            && !m.starts_with("model/")
            && !(declared.is_none_or(|f| f == ObjectFormat::Mesh(MeshFormat::Gltf))
                && m == "application/json")
        {
            return Err(ApiError::UnsupportedMediaType {
                expected: "application/octet-stream (or model/*, text/plain) with the raw mesh file",
                got,
            });
        }
        let (parts, body) = req.into_parts();
        let bytes = read_body(&parts.headers, body, limit).await?;
        let format = match declared {
            Some(f) => f,
            None => {
                let found =
                    crate::service::detect_format(&bytes).map_err(|m| bad_query("format", m))?;
                detected = Some(found);
                ObjectFormat::Mesh(found)
            }
        };
        let cloud = match format {
            ObjectFormat::Pcd => Some(CloudFormat::Pcd),
            ObjectFormat::Xyz => Some(CloudFormat::Xyz),
            ObjectFormat::Mesh(MeshFormat::Ply) if ply_has_no_faces(&bytes) => {
                Some(CloudFormat::Ply)
            }
            _ => None,
        };
        match cloud {
            Some(cloud) => {
                no_crease()?;
                state
                    .cpu
                    .run(move || {
                        service
                            .objects
                            .put_cloud(&bytes, cloud, units, name.as_deref(), viewpoint)
                    })
                    .await??
            }
            None => {
                if query.contains_key("viewpoint") {
                    return Err(bad_query(
                        "viewpoint",
                        "only for point clouds (pcd, xyz, or a ply without faces); this upload is a mesh",
                    ));
                }
                state
                    .cpu
                    .run(move || {
                        service
                            .objects
                            .put_mesh(&bytes, format, units, name.as_deref(), crease)
                    })
                    .await??
            }
        }
    };
    let mut body: UploadResponse = stored.detail;
    body.report.detected_format = detected;
    let location = format!("/v1/objects/{}", body.summary.id);
    stored_response(stored.created, &body, &location)
}

/// The member of a closed set a query value names, by the set's own JSON names (exact,
/// as openapi.yaml lists them).
fn named<T: serde::de::DeserializeOwned>(value: &str) -> Option<T> {
    serde_json::from_value(serde_json::Value::String(value.to_owned())).ok()
}

/// `viewpoint=x,y,z` (the camera's origin, in the upload's units) or `outward`.
fn parse_viewpoint(v: &str) -> Result<CloudParams, ApiError> {
    if v.eq_ignore_ascii_case("outward") {
        return Ok(CloudParams {
            outward: true,
            ..CloudParams::default()
        });
    }
    let xyz: Vec<f64> = v
        .split(',')
        .map(|c| c.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .unwrap_or_default();
    match xyz[..] {
        [x, y, z] if xyz.iter().all(|c| c.is_finite()) => Ok(CloudParams {
            viewpoint: Some([x, y, z]),
            ..CloudParams::default()
        }),
        _ => Err(bad_query(
            "viewpoint",
            format!(
                "{v:?} is neither x,y,z (the camera's origin, three numbers) nor outward (a cloud \
                 merged from several cameras)"
            ),
        )),
    }
}

/// The parts of a depth upload: `depth` (16-bit PNG), `intrinsics` (JSON `{fx, fy, cx,
/// cy}`), optional `camera_pose` (JSON `{position, quaternion}`) and `mask` (PNG).
fn depth_parts(
    parts: Vec<BundlePart>,
    depth_scale: f64,
) -> Result<(BTreeMap<String, Vec<u8>>, CloudParams), ApiError> {
    let mut files = BTreeMap::new();
    let (mut intrinsics, mut camera_pose) = (None, None);
    let json = |name: &str, bytes: &[u8]| -> Result<serde_json::Value, ApiError> {
        serde_json::from_slice(bytes).map_err(|e| {
            WireError::invalid(format!("/parts/{name}"), format!("not JSON: {e}")).into()
        })
    };
    for part in parts {
        match part.path.as_str() {
            "depth" => {
                files.insert(cloud::DEPTH_FILE.to_owned(), part.bytes);
            }
            "mask" => {
                files.insert(cloud::MASK_FILE.to_owned(), part.bytes);
            }
            "intrinsics" => {
                let v = json("intrinsics", &part.bytes)?;
                intrinsics = Some(serde_json::from_value::<cloud::Intrinsics>(v).map_err(|e| {
                    WireError::invalid(
                        "/parts/intrinsics",
                        format!("{e}; expected {{\"fx\", \"fy\", \"cx\", \"cy\"}} in pixels"),
                    )
                })?);
            }
            "camera_pose" => {
                let v = json("camera_pose", &part.bytes)?;
                camera_pose = Some(serde_json::from_value::<cloud::CameraPose>(v).map_err(|e| {
                    WireError::invalid("/parts/camera_pose", format!("{e}; expected {{\"position\": [x, y, z], \"quaternion\": [x, y, z, w]}}"))
                })?);
            }
            other => {
                return Err(WireError::invalid(
                    format!("/parts/{other}"),
                    format!("unknown part {other:?}; a depth upload has depth, intrinsics, camera_pose and mask"),
                )
                .into());
            }
        }
    }
    if !files.contains_key(cloud::DEPTH_FILE) {
        return Err(WireError::invalid("/parts/depth", "missing: the 16-bit depth PNG").into());
    }
    let intrinsics = intrinsics.ok_or_else(|| {
        WireError::invalid(
            "/parts/intrinsics",
            "missing: JSON {\"fx\", \"fy\", \"cx\", \"cy\"} in pixels",
        )
    })?;
    Ok((
        files,
        CloudParams {
            depth: Some(cloud::DepthParams {
                depth_scale,
                intrinsics,
                camera_pose,
            }),
            ..CloudParams::default()
        },
    ))
}

/// Reads a `multipart/form-data` bundle (a URDF and its meshes, a `.gltf` and its
/// buffers, or a depth image's parts): each part named by its path, exactly one ending
/// in `main_ext` when one is given.
async fn read_bundle(
    state: &AppState,
    req: Request,
    main_ext: Option<&str>,
) -> Result<Vec<BundlePart>, ApiError> {
    let got = media_type(req.headers());
    if got.as_deref() != Some("multipart/form-data") {
        return Err(ApiError::UnsupportedMediaType {
            expected: "multipart/form-data (the URDF and its mesh files, each part named by its path)",
            got,
        });
    }
    let limit = state.config.limits.upload_body_bytes;
    if declared_length(req.headers()).is_some_and(|n| n > limit as u64) {
        let (parts, body) = req.into_parts();
        drain_refused(&parts.headers, body).await;
        return Err(ApiError::BodyTooLarge { limit });
    }
    let mut multipart = Multipart::from_request(req, state)
        .await
        .map_err(|e| ApiError::BodyUnreadable(e.body_text()))?;
    let multipart_err = |e: axum::extract::multipart::MultipartError| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::BodyTooLarge { limit }
        } else {
            ApiError::BodyUnreadable(e.body_text())
        }
    };
    let mut parts: Vec<BundlePart> = Vec::new();
    let mut total = 0usize;
    while let Some(field) = multipart.next_field().await.map_err(multipart_err)? {
        let index = parts.len();
        let path = field.name().unwrap_or("").to_owned();
        check_part_path(&path).map_err(|m| WireError::invalid(format!("/parts/{index}"), m))?;
        if parts.iter().any(|p| p.path == path) {
            return Err(WireError::invalid(
                format!("/parts/{index}"),
                format!("part {path:?} appears twice"),
            )
            .into());
        }
        let bytes = field.bytes().await.map_err(multipart_err)?;
        total += bytes.len();
        if total > limit {
            return Err(ApiError::BodyTooLarge { limit });
        }
        parts.push(BundlePart {
            path,
            bytes: bytes.to_vec(),
        });
    }
    let Some(main_ext) = main_ext else {
        return Ok(parts);
    };
    let mains = parts
        .iter()
        .filter(|p| p.path.to_ascii_lowercase().ends_with(main_ext))
        .count();
    if mains != 1 {
        return Err(WireError::invalid(
            "/parts",
            format!("a bundle needs exactly one part whose name ends in {main_ext}; found {mains}"),
        )
        .into());
    }
    Ok(parts)
}

/// `GET /v1/objects`.
pub async fn objects_index(State(state): State<AppState>) -> Result<Json<ObjectList>, ApiError> {
    let service = state.service.clone();
    let objects = blocking(move || service.objects.list()).await?;
    Ok(Json(ObjectList { objects }))
}

/// `GET /v1/objects/{id}`.
pub async fn objects_show(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Response, ApiError> {
    let service = state.service.clone();
    let detail = blocking(move || service.objects.get(&id)).await?;
    let body = serde_json::to_vec(&detail).map_err(|e| ApiError::Internal(e.to_string()))?;
    Ok(json_bytes(StatusCode::OK, body))
}

/// `DELETE /v1/objects/{id}`.
pub async fn objects_delete(
    State(state): State<AppState>,
    Path(id): Path<String>,
) -> Result<Json<Deleted>, ApiError> {
    let service = state.service.clone();
    let id2 = id.clone();
    blocking(move || service.delete_object(&id2)).await?;
    Ok(Json(Deleted { id, deleted: true }))
}

/// Store I/O (small, but blocking file system calls) on tokio's blocking pool.
pub(super) async fn blocking<T: Send + 'static, E: Into<ApiError> + Send + 'static>(
    f: impl FnOnce() -> Result<T, E> + Send + 'static,
) -> Result<T, ApiError> {
    tokio::task::spawn_blocking(f)
        .await
        .map_err(|e| ApiError::Internal(format!("store task: {e}")))?
        .map_err(Into::into)
}

#[cfg(test)]
mod tests {
    use super::check_part_path;

    macro_rules! part {
        ($name:ident, $path:expr, $ok:expr) => {
            #[test]
            fn $name() {
                assert_eq!(check_part_path($path).is_ok(), $ok, "{:?}", $path);
            }
        };
    }
    part!(plain, "robot.urdf", true);
    part!(nested, "meshes/nut.stl", true);
    part!(package_dir, "my_pkg/meshes/a.obj", true);
    part!(dotdot, "../etc/passwd", false);
    part!(inner_dotdot, "meshes/../../x.stl", false);
    part!(absolute, "/etc/passwd", false);
    part!(backslash, "..\\x.stl", false);
    part!(drive, "C:/x.stl", false);
    part!(dot, "./x.stl", false);
    part!(double_slash, "meshes//x.stl", false);
    part!(empty, "", false);
    part!(nul, "x\0.stl", false);
    part!(newline, "x\n.stl", false);
}
