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
//! - [`engine`]: the parallel, deterministic search itself.

pub mod assess;
pub mod candidates;
pub mod chunks;
pub mod constraints;
pub mod engine;
pub mod gripper;
pub mod hint;
pub mod load;
pub mod params;
pub mod posing;
pub mod rank;
pub mod refine;
pub mod score;

pub use constraints::{Rejection, Rejections};
pub use engine::{Grasp, Outcome, Problem, SearchError, Stats, run};
pub use gripper::{Gripper, HandPlan};
pub use load::TaskLoad;
pub use params::{HalfSpace, Hand, PoseNms, Settings, Strategy, Weights};
pub use score::Scores;
