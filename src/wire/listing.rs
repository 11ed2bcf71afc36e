//! The answers of the object and hand routes (`/v1/objects...`, `/v1/hands...`):
//! listings, details, uploads and deletes. Every float goes through [`finite`], so no
//! NaN or infinity reaches JSON.

use crate::object::ValidationReport;
use serde::Serialize;

/// Replaces a non-finite float by `None` (JSON `null`).
pub fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Replaces a vector with any non-finite component by `None`.
pub fn finite3(v: [f64; 3]) -> Option<[f64; 3]> {
    v.iter().all(|x| x.is_finite()).then_some(v)
}

/// What an object is: `builtin`, or the format it was uploaded as (`stl`, `obj`, `ply`,
/// `dae`, `gltf`, `glb`, `urdf`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ListedFormat {
    /// Part of the service.
    Builtin,
    /// Uploaded.
    #[serde(untagged)]
    Stored(crate::object::ObjectFormat),
}

/// One line of `GET /v1/objects`.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectSummary {
    /// `builtin:NAME` or the content address of an upload.
    pub id: String,
    pub name: String,
    /// Built-ins are always there and cannot be deleted.
    pub builtin: bool,
    pub format: ListedFormat,
    pub triangles: Option<u64>,
    /// kg, when known.
    pub mass: Option<f64>,
    /// Centre of mass in the object frame, metres, when known.
    pub com: Option<[f64; 3]>,
}

/// `GET /v1/objects` answer.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectList {
    pub objects: Vec<ObjectSummary>,
}

/// `GET /v1/objects/{id}` answer.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectDetail {
    #[serde(flatten)]
    pub summary: ObjectSummary,
    pub report: ValidationReport,
}

/// `POST /v1/objects` answer (201 when new, 200 when already stored): the same
/// document as `GET /v1/objects/{id}`.
pub type UploadResponse = ObjectDetail;

/// `DELETE /v1/objects/{id}` and `DELETE /v1/hands/{id}` answer.
#[derive(Clone, Debug, Serialize)]
pub struct Deleted {
    pub id: String,
    pub deleted: bool,
}

/// One line of `GET /v1/hands`.
#[derive(Clone, Debug, Serialize)]
pub struct HandSummary {
    /// `builtin:NAME` or the content id of a stored hand.
    pub id: String,
    pub name: String,
    /// `parallel_jaw` or `multi_finger`.
    #[serde(rename = "type")]
    pub kind: crate::hand::HandKind,
    pub fingers: usize,
    /// Largest opening (m).
    pub max_aperture: f64,
    /// Largest force of one finger (N).
    pub max_force: f64,
}

impl HandSummary {
    /// The summary of a validated description (its numbers are finite).
    pub fn of(id: &str, d: &crate::hand::HandDescription) -> HandSummary {
        HandSummary {
            id: id.to_owned(),
            name: d.name.clone(),
            kind: d.kind,
            fingers: d.finger_count(),
            max_aperture: d.max_aperture,
            max_force: d.max_force,
        }
    }
}

/// `GET /v1/hands` answer.
#[derive(Clone, Debug, Serialize)]
pub struct HandList {
    pub hands: Vec<HandSummary>,
}

/// `POST /v1/hands` answer (201 when new, 200 when already stored).
#[derive(Clone, Debug, Serialize)]
pub struct HandCreated {
    pub id: String,
    pub name: String,
    #[serde(rename = "type")]
    pub kind: crate::hand::HandKind,
    pub fingers: usize,
    /// The validated description as stored (URDF-derived fields filled in).
    pub description: crate::hand::HandDescription,
    /// Lengths that look like millimetres (`crate::wire::plausible`); left out when
    /// there is none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<crate::wire::plausible::Warning>,
}

/// One line of `GET /v1/scenes`, and the answer of `POST /v1/scenes` (201 when new,
/// 200 when this scene was stored before).
#[derive(Clone, Debug, Serialize)]
pub struct SceneSummary {
    /// The scene's content id; a request names it as `"scene:<id>"`.
    pub id: String,
    /// What answers and hints call each obstacle: `obstacles` first, then `objects`.
    pub obstacles: Vec<String>,
    /// The distance the hand keeps from every obstacle (m).
    pub clearance: f64,
    /// Points of its clouds, as given (before voxelising).
    pub points: usize,
}

impl SceneSummary {
    /// The summary of a stored scene.
    pub fn of(id: &str, spec: &crate::wire::obstacles::SceneSpec) -> SceneSummary {
        SceneSummary {
            id: id.to_owned(),
            obstacles: spec.labels(),
            clearance: spec.clearance.unwrap_or(crate::scene::DEFAULT_CLEARANCE),
            points: spec.points(),
        }
    }
}

/// `GET /v1/scenes` answer.
#[derive(Clone, Debug, Serialize)]
pub struct SceneList {
    pub scenes: Vec<SceneSummary>,
}
