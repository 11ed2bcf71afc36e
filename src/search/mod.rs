//! Grasp search: sample contact sets on the object, keep those that satisfy the hand's
//! constraints and hold by friction on the mesh's true normals, score and rank them.
//!
//! - [`params`]: the hand, the settings and the ranking weights.
//! - [`load`]: the wrench the fingers must supply (gravity plus a task wrench).
//! - [`candidates`]: uniform, antipodal and axis-guided generators.
//! - [`chunks`]: seeded chunks of candidates, generated and scored.
//! - [`constraints`]: hard filters and rejection counts by reason.
//! - [`assess`]: one candidate through the constraints and the force core.
//! - [`score`]: the separate scores and the combined ranking score.
//! - [`rank`]: the bounded, diverse best list.
//! - [`refine`]: local refinement of the best candidates.
//! - [`hint`]: what to relax when nothing survived.
//! - [`gripper`]: hand poses for a contact set, with a hand model (`crate::hand`).
//! - [`posing`]: the pose stage: poses planned in rank order until the best list is full.
//! - [`problem`], [`outcome`]: what a search is asked and what it answers.
//! - [`engine`]: the parallel, deterministic search itself.
//! - [`verify`]: the verdict on one hand pose a planner proposes (the pose check).

pub mod assess;
pub mod candidates;
pub mod chunks;
pub mod constraints;
pub mod engine;
pub mod finalists;
pub mod gripper;
pub mod hint;
pub mod load;
pub mod outcome;
pub mod params;
pub mod posing;
pub mod problem;
pub mod rank;
pub mod refine;
pub mod refusal;
pub mod robustness;
pub mod score;
pub mod verdict;
pub mod verify;

pub use constraints::{Rejection, Rejections};
pub use engine::{run, run_until};
pub use gripper::{Gripper, HandPlan};
pub use load::TaskLoad;
pub use outcome::{Grasp, Outcome, SceneClearance, Stats};
pub use params::{ContactsOn, HalfSpace, Hand, PoseNms, PoseNoise, Settings, Strategy, Weights};
pub use problem::{Problem, SearchError};
pub use score::Scores;
