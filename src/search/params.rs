//! The validated inputs of a search: the hand, the settings and the ranking weights.
//!
//! These are the engine's own types; `wire::search` turns JSON into them and names the
//! offending field when it cannot.

use crate::force::{ContactModel, Real};
pub use crate::object::HalfSpace;

/// The most fingers a search considers: the most a hand description may have.
pub const MAX_FINGERS: usize = crate::hand::MAX_HAND_FINGERS;
/// The fewest fingers a search considers.
pub const MIN_FINGERS: usize = 2;

/// What the hand can do.
#[derive(Clone, Debug, PartialEq)]
pub struct Hand {
    /// Inclusive range of finger counts to try, within `MIN_FINGERS..=MAX_FINGERS`.
    pub fingers_min: usize,
    pub fingers_max: usize,
    /// Real friction coefficient of the finger pads on the object.
    pub mu: Real,
    /// How every finger touches: point, or soft with a torsional friction length.
    pub contact: ContactModel,
    /// Whether a soft jaw pad's torsion comes from the patch it touches once the jaw is
    /// closed (`(2/3)·mu·radius`), rather than staying `contact`'s (a length the caller
    /// gave). Before the pose stage every candidate is ranked with `contact`.
    pub patch_torsion: bool,
    /// The forces are built for the design mu `mu / safety` (>= 1 leaves a margin).
    pub safety: Real,
    /// Largest force one finger may push, newtons.
    pub max_finger_force: Option<Real>,
    /// Smallest distance between any two contacts, metres (0: no limit).
    pub min_spacing: Real,
    /// Largest distance between any two contacts, metres.
    pub max_span: Option<Real>,
    /// The hand model's opening range `[min, max]` (m): the contacts' largest distance
    /// must lie inside it (`None` without a hand model).
    pub aperture: Option<(Real, Real)>,
    pub keep_out: Vec<HalfSpace>,
}

/// How candidate contact sets are generated (`search.strategy`, in lower case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Strategy {
    /// A third of the candidates from each of the other three.
    Mixed,
    /// Every contact uniform by area over the surface.
    Uniform,
    /// Two contacts with opposing normals (a ray through the object along the first
    /// normal), the others uniform.
    Antipodal,
    /// Kumar & Waldron's heuristic as a generator: contacts around the wrench axis on a
    /// plane across it, so that their centroid lies on the axis.
    Axis,
}

/// Weights of the combined ranking score (see `score::combined`); `search.weights`,
/// each 1 unless given.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Weights {
    pub friction: Real,
    pub symmetry: Real,
    pub force: Real,
    pub alignment: Real,
    /// Ferrari-Canny ε (objective `both`; the whole score under `closure`).
    pub quality: Real,
    /// Two-contact grasps under gravity: hanging below the pads' line beats balancing
    /// above it.
    pub stability: Real,
    /// The share of perturbed hand poses that still hold (a jaw's finalists).
    pub robustness: Real,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            friction: 1.0,
            symmetry: 1.0,
            force: 1.0,
            alignment: 1.0,
            quality: 1.0,
            stability: 1.0,
            robustness: 1.0,
        }
    }
}

/// What a grasp must do and what ranks it (`search.objective`, in lower case).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Objective {
    /// Hold this load; ranked by the paper's scores (friction, symmetry, force,
    /// alignment, stability).
    Load,
    /// Force closure, with no particular load; ranked by ε.
    Closure,
    /// Hold the load; ε joins the ranking with `weights.quality`. The default.
    #[default]
    Both,
}

/// How the search runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Candidate contact sets to generate, over all finger counts.
    pub candidates: usize,
    pub seed: u64,
    /// How many ranked grasps to return.
    pub top_k: usize,
    pub strategy: Strategy,
    pub objective: Objective,
    pub weights: Weights,
    /// Two results are near-duplicates when every contact of one lies within this
    /// distance (metres) of a contact of the other; `None`: 10% of the object's
    /// bounding radius.
    pub diversity: Option<Real>,
    /// Local refinement of the best candidates (contacts moved over the surface).
    pub refine: bool,
    /// Solve the SOCP optimum (true cones) for the returned grasps.
    pub optimal: bool,
    /// Candidates whose combined score is below this are rejected (`min_score`).
    pub min_score: Option<Real>,
    /// Pose-level non-maximum suppression of the results (with a hand model).
    pub pose_nms: Option<PoseNms>,
    /// How a jaw's finalists are re-checked under hand-pose error; `None`: not.
    pub robustness: Option<PoseNoise>,
    /// On an object seen by a camera: where contacts may lie.
    pub contacts_on: ContactsOn,
}

/// Where the contacts of a search on an object seen by a camera may lie
/// (`search.contacts_on`); a mesh's whole surface is given, so this changes nothing
/// there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactsOn {
    /// Only on what the points saw (within 2 mm of one).
    #[default]
    Observed,
    /// Anywhere on the reconstructed solid, the inferred back too.
    Any,
}

/// Hand-pose error for the robustness of a grasp (`search.pose_noise`): each sample
/// moves the hand by a normal offset of `position` (m, per axis) and turns it about
/// its TCP by a rotation vector normal with `rotation_deg` per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseNoise {
    /// Standard deviation of the position error per axis (m).
    pub position: Real,
    /// Standard deviation of the rotation error per axis (degrees).
    pub rotation_deg: Real,
    /// Perturbed poses per grasp.
    pub samples: usize,
}

impl Default for PoseNoise {
    /// 2 mm, 2°, 32 samples: an arm's placement error, as Dex-Net's robust metrics
    /// model it.
    fn default() -> Self {
        PoseNoise {
            position: 0.002,
            rotation_deg: 2.0,
            samples: 32,
        }
    }
}

/// Of two results whose hand poses are within both thresholds, only the better is kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseNms {
    /// Translation threshold between the pose origins (m).
    pub translation: Real,
    /// Rotation threshold (degrees).
    pub rotation_deg: Real,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            candidates: 10_000,
            seed: 1,
            top_k: 10,
            strategy: Strategy::Mixed,
            objective: Objective::Both,
            weights: Weights::default(),
            diversity: None,
            refine: true,
            optimal: true,
            min_score: None,
            pose_nms: None,
            robustness: Some(PoseNoise::default()),
            contacts_on: ContactsOn::Observed,
        }
    }
}
