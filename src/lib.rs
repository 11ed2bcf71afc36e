//! graspd: grasp evaluation for multifingered grippers.
//!
//! Layers, dependencies pointing one way (a module uses only those to its left):
//! `force` (pure maths: the sub-optimal force distribution and its optimal baselines,
//! docs/method.md) ← `object` (meshes, URDFs, sampling, store) ← `hand` (gripper
//! descriptions, hand poses, collision checks) ← `search` (candidates, scores, ranking)
//! ← `wire` (JSON models shared by the CLI and HTTP) ← `api` (HTTP, and the domain
//! calls the CLI shares) ← the CLI in `main.rs` and `cli.rs`.
//!
//! `quality` (force closure, epsilon, volume, the GraspNet score; docs/quality.md)
//! sits beside that chain: it uses only `force`, and `search` and `wire` use it.

pub mod api;
pub mod force;
pub mod hand;
pub mod object;
pub mod quality;
pub mod search;
pub mod wire;
