//! graspd: grasp evaluation for multifingered grippers.
//!
//! Layers, dependencies pointing one way (a module uses only those to its left):
//! `force` (pure maths: the sub-optimal force distribution and its optimal baselines,
//! docs/method.md) ← `object` (meshes, URDFs, sampling, store) ← `hand` (gripper
//! descriptions, hand poses, collision checks) ← `search` (candidates, scores, ranking)
//! ← `wire` (JSON models and their validation) ← `service` (the stores, lookups and
//! calls both front ends share) ← `api` (HTTP) and the CLI (`main.rs`, `cli.rs`).
//! A unit test (`src/layers.rs`) checks every `crate::` path against this order.
//!
//! `quality` (force closure, epsilon, volume, the GraspNet score; docs/quality.md)
//! sits beside that chain: it uses only `force`, and `search` and `wire` use it.

pub mod api;
pub mod force;
pub mod hand;
#[cfg(test)]
mod layers;
pub mod object;
pub mod quality;
pub mod search;
pub mod service;
pub mod wire;
