//! The search request as it arrives: serde types with their defaults. Validation into
//! the engine's inputs is in [`super::prepare`].

use crate::force::Real;
use crate::hand::ContactKind;
use crate::search::params::Objective;
use crate::search::{self, Strategy, Weights};
use crate::wire::obstacles::SceneField;
use crate::wire::quality::QualitySpec;

use serde::{Deserialize, Serialize};

/// A search request.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SearchRequest {
    /// `builtin:NAME` or a stored object's id.
    pub object: String,
    /// The object's pose in the planning frame: every hand pose comes back in that
    /// frame. Absent: poses are in the object frame (`frame_id` `"object"`).
    pub object_pose: Option<ObjectPoseSpec>,
    #[serde(default)]
    pub load: LoadSpec,
    /// A string is the same as `{"gripper": <string>}`.
    #[serde(default, deserialize_with = "hand_spec")]
    pub hand: HandSpec,
    #[serde(default)]
    pub search: SearchSpec,
    #[serde(default)]
    pub filters: FiltersSpec,
    /// How the quality measures of every returned grasp are taken; `true` is the
    /// defaults.
    #[serde(default, deserialize_with = "crate::wire::quality::always_taken")]
    pub quality: QualitySpec,
    /// The obstacles around the object (planning frame), or `"scene:<id>"`: with a hand
    /// model, poses that come within its clearance of one are refused.
    pub scene: Option<SceneField>,
}

/// A pose in the planning frame, as a `geometry_msgs/PoseStamped` says it.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObjectPoseSpec {
    /// The planning frame's name (`header.frame_id` of every returned pose).
    pub frame_id: String,
    /// Metres.
    pub position: [Real; 3],
    /// Unit quaternion `[x, y, z, w]`.
    pub quaternion: [Real; 4],
}

/// Filters on the returned grasps. Directions and boxes are in the planning frame
/// (`object_pose.frame_id`, or the object frame without `object_pose`).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FiltersSpec {
    /// Only hand poses whose approach (+Z of the TCP) lies in this cone.
    pub approach_cone: Option<ApproachConeSpec>,
    /// Only hand poses whose origin lies in this axis-aligned box.
    pub workspace: Option<BoxSpec>,
    /// Only grasps whose combined score is at least this.
    pub min_score: Option<Real>,
    /// Of two grasps whose hand poses are this close, only the better is kept.
    pub pose_nms: Option<PoseNmsSpec>,
}

/// A cone of approach directions.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ApproachConeSpec {
    /// The cone's axis (normalised on use), e.g. `[0, 0, -1]`: approach from above.
    pub axis: [Real; 3],
    /// Half-angle, degrees, in `(0, 180]`.
    pub half_angle_deg: Real,
}

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    pub min: [Real; 3],
    pub max: [Real; 3],
}

/// Pose-level non-maximum suppression thresholds.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PoseNmsSpec {
    /// Metres between pose origins.
    pub translation: Real,
    /// Degrees between orientations.
    pub rotation_deg: Real,
}

/// The load: gravity on the object's mass at its centre of mass, plus a task wrench the
/// fingers must supply (a thrust at a point, a couple).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LoadSpec {
    /// m/s²; default `[0, 0, -9.81]`. `[0, 0, 0]` for a task wrench alone.
    #[serde(default = "default_gravity")]
    pub gravity: [Real; 3],
    /// kg; overrides the object's.
    pub mass: Option<Real>,
    /// Centre of mass; overrides the object's.
    pub com: Option<[Real; 3]>,
    #[serde(default)]
    pub force: [Real; 3],
    #[serde(default)]
    pub point: [Real; 3],
    #[serde(default)]
    pub couple: [Real; 3],
}

fn default_gravity() -> [Real; 3] {
    [0.0, 0.0, -9.81]
}

impl Default for LoadSpec {
    fn default() -> Self {
        LoadSpec {
            gravity: default_gravity(),
            mass: None,
            com: None,
            force: [0.0; 3],
            point: [0.0; 3],
            couple: [0.0; 3],
        }
    }
}

/// A finger count, or a range of them.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged, try_from = "serde_json::Value")]
pub enum Fingers {
    Count(#[serde(deserialize_with = "crate::wire::whole::int")] i64),
    Range {
        #[serde(deserialize_with = "crate::wire::whole::int")]
        min: i64,
        #[serde(deserialize_with = "crate::wire::whole::int")]
        max: i64,
    },
}

/// The message for a `fingers` that is neither form (serde's own for an untagged enum
/// names no form).
const FINGERS_FORMS: &str =
    "must be a finger count such as 3, or a range such as {\"min\": 2, \"max\": 4}";

impl TryFrom<serde_json::Value> for Fingers {
    type Error = String;

    fn try_from(value: serde_json::Value) -> Result<Self, String> {
        use serde_json::Value;
        // A whole number as JSON Schema counts it (`5.0` too), as every integer field.
        let count = |v: &Value| {
            crate::wire::whole::int::<_, i64>(v.clone()).map_err(|_| FINGERS_FORMS.to_owned())
        };
        match &value {
            Value::Number(_) => count(&value).map(Fingers::Count),
            Value::Object(fields) => {
                if let Some(k) = fields.keys().find(|k| *k != "min" && *k != "max") {
                    return Err(format!("unknown field {k:?}: {FINGERS_FORMS}"));
                }
                match (fields.get("min"), fields.get("max")) {
                    (Some(min), Some(max)) => Ok(Fingers::Range {
                        min: count(min)?,
                        max: count(max)?,
                    }),
                    _ => Err(format!("a range needs both min and max: {FINGERS_FORMS}")),
                }
            }
            _ => Err(FINGERS_FORMS.to_owned()),
        }
    }
}

/// A keep-out half-space: `normal` points out of the forbidden region.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HalfSpaceSpec {
    pub point: [Real; 3],
    pub normal: [Real; 3],
}

/// The hand.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HandSpec {
    /// A hand model: `"builtin:NAME"`, a stored hand's id (`POST /v1/hands`), or a hand
    /// description inline. With one, every grasp gets a hand pose, the finger count,
    /// mu, force limit and aperture default to the hand's, and poses that collide,
    /// cannot open wide enough or miss the filters are rejected.
    pub gripper: Option<serde_json::Value>,
    /// Default 3, or the hand model's finger count.
    pub fingers: Option<Fingers>,
    /// Real friction coefficient of the pads; default 0.5, or the hand model's.
    pub mu: Option<Real>,
    /// Forces are built for `mu / safety`; default 1.5 (see [`DEFAULT_SAFETY`]).
    pub safety: Option<Real>,
    /// The friction coefficient the forces are built for, instead of `safety`
    /// (`safety = mu / design_mu`).
    pub design_mu: Option<Real>,
    /// Default: the hand model's `max_force`, or [`DEFAULT_MAX_FINGER_FORCE`].
    pub max_finger_force: Option<Real>,
    /// Default: what fingertips of the hand's size allow (its finger width, twice the
    /// fingertip radius; 0 for a parallel jaw, whose aperture limits it), or
    /// [`DEFAULT_MIN_SPACING`] without a hand model.
    pub min_spacing: Option<Real>,
    pub max_span: Option<Real>,
    /// `"point"` or `"soft"`; default the hand model's pads (built-in parallel jaws
    /// are soft), else point.
    pub contact_model: Option<ContactKind>,
    /// A soft pad's torsional friction length, metres (implies `"soft"`); default the
    /// hand model's `(2/3)·mu·patch_radius` for ranking, and each pad's own patch
    /// once the jaw has closed (docs/contact-models.md).
    pub torsion_gamma: Option<Real>,
    #[serde(default)]
    pub keep_out: Vec<HalfSpaceSpec>,
    /// The least share of each jaw pad over the object (0 to 1; default 0.5): below it
    /// the pad sits on an edge and the grasp is refused as `edge_contact`.
    pub min_pad_overlap: Option<Real>,
}

/// `hand` as a string (a hand's id, the same as `{"gripper": id}`) or an object; read
/// by hand, not as an untagged enum, so a mistake inside the object is reported where
/// it is.
fn hand_spec<'de, D: serde::Deserializer<'de>>(d: D) -> Result<HandSpec, D::Error> {
    struct Form;
    impl<'de> serde::de::Visitor<'de> for Form {
        type Value = HandSpec;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a hand: a string id, {\"gripper\": id} or an object")
        }
        fn visit_str<E: serde::de::Error>(self, id: &str) -> Result<HandSpec, E> {
            Ok(HandSpec {
                gripper: Some(serde_json::Value::String(id.to_owned())),
                ..HandSpec::default()
            })
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<HandSpec, A::Error> {
            HandSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_any(Form)
}

/// The finger count without a hand model.
pub const DEFAULT_FINGERS: Fingers = Fingers::Count(3);
/// The pads' friction coefficient without a hand model.
pub const DEFAULT_MU: Real = 0.5;
/// The closest two fingertips may be without a hand model (m): twice a 5 mm fingertip
/// radius.
pub const DEFAULT_MIN_SPACING: Real = 0.01;
/// The force one finger may push without a hand model (N): within what real fingers
/// push (a Barrett BH8 fingertip 20 N, a Franka pad 70 N continuous, a Robotiq 2F-85
/// pad up to 235 N), and above the 56.7 N of Kumar & Waldron's Example (a).
pub const DEFAULT_MAX_FINGER_FORCE: Real = 100.0;

/// The search's default safety factor. Kumar & Waldron build the forces so that the
/// tightest finger sits exactly at the design mu on its *postulated* normal; on a real
/// mesh the true normal differs, so with a factor of 1 almost every grasp but the
/// perfectly symmetric ones slips. 1.5 tolerates about 10° of misalignment at mu 0.5.
pub const DEFAULT_SAFETY: Real = 1.5;

impl Default for HandSpec {
    fn default() -> Self {
        HandSpec {
            gripper: None,
            fingers: None,
            mu: None,
            safety: None,
            design_mu: None,
            max_finger_force: None,
            min_spacing: None,
            max_span: None,
            contact_model: None,
            torsion_gamma: None,
            keep_out: Vec::new(),
            min_pad_overlap: None,
        }
    }
}

/// Search settings; every field absent takes the engine's default
/// ([`search::Settings::default`]).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct SearchSpec {
    #[serde(deserialize_with = "crate::wire::whole::int")]
    pub candidates: i64,
    #[serde(deserialize_with = "crate::wire::whole::int")]
    pub seed: u64,
    #[serde(deserialize_with = "crate::wire::whole::int")]
    pub top_k: i64,
    pub strategy: Strategy,
    /// `load`, `closure` or `both` (default).
    pub objective: Objective,
    /// Each >= 0, not all 0.
    pub weights: Weights,
    /// Near-duplicate distance, metres; default 10% of the object's bounding radius.
    pub diversity: Option<Real>,
    pub refine: bool,
    /// Solve the SOCP optimum for the returned grasps (default true).
    pub optimal: bool,
    /// Re-check a jaw's finalists under hand-pose error and rank by the share that
    /// holds (default true).
    pub robustness: bool,
    /// The hand-pose error of that re-check.
    pub pose_noise: PoseNoiseSpec,
    /// On an object seen by a camera: `observed` (default), contacts only where the
    /// points saw the surface; `any`, the inferred surface too.
    pub contacts_on: search::ContactsOn,
}

/// `search.pose_noise`: `{position, rotation_deg, samples}`, each optional.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PoseNoiseSpec {
    /// Standard deviation of the position error per axis (m; default 0.002).
    pub position: Real,
    /// Standard deviation of the rotation error per axis (degrees; default 2).
    pub rotation_deg: Real,
    /// Perturbed poses per grasp (default 32).
    #[serde(deserialize_with = "crate::wire::whole::int")]
    pub samples: i64,
}

impl Default for PoseNoiseSpec {
    fn default() -> Self {
        let d = search::PoseNoise::default();
        PoseNoiseSpec {
            position: d.position,
            rotation_deg: d.rotation_deg,
            samples: d.samples as i64,
        }
    }
}

impl Default for SearchSpec {
    fn default() -> Self {
        let d = search::Settings::default();
        SearchSpec {
            candidates: d.candidates as i64,
            seed: d.seed,
            top_k: d.top_k as i64,
            strategy: d.strategy,
            objective: d.objective,
            weights: d.weights,
            diversity: d.diversity,
            refine: d.refine,
            optimal: d.optimal,
            robustness: d.robustness.is_some(),
            pose_noise: PoseNoiseSpec::default(),
            contacts_on: d.contacts_on,
        }
    }
}
