//! graspd: grasp evaluation for multifingered grippers.
//!
//! Layers, dependencies pointing one way (a module uses only those to its left):
//!
//! - the domain: `force` (pure maths: the sub-optimal force distribution and its
//!   optimal baselines, docs/method.md) ← `quality` (force closure, ε, volume, the
//!   GraspNet score; docs/quality.md) ← `object` (meshes, URDFs, sampling, store) ←
//!   `scene` (obstacles around the object: shapes, clouds, clearance) ← `hand` (gripper descriptions, hand poses, collision checks) ← `search`
//!   (candidates, scores, ranking, and the verdict on a proposed pose);
//! - ← `wire`: the JSON models; it parses and validates requests and builds answers,
//!   and runs nothing;
//! - ← `service`: runs the requests (the evaluation, the pose check, the search, the
//!   jobs) on its stores and lookups;
//! - ← `api` (HTTP) and the CLI (`main.rs`, `cli.rs`, `batch.rs`), which reach the
//!   domain only through `service` (and read and write `wire`'s models).
//!
//! `cancel`, the flag a long computation polls, is a leaf every layer may use.
//!
//! Unit tests (`src/layers/`) check every `crate::` path against this order, that
//! `wire` calls no pipeline, and that no two files import each other.

pub mod api;
pub mod cancel;
pub mod force;
pub mod hand;
#[cfg(test)]
mod layers;
pub mod object;
pub mod quality;
pub mod scene;
pub mod search;
pub mod service;
pub mod wire;
