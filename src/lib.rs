//! graspd: grasp evaluation for multifingered grippers.
//!
//! Layers, dependencies pointing one way:
//! `force` (pure maths) ← `object` (meshes, URDFs, sampling, store) ← `search`
//! (candidates, scores, ranking) ← `wire` (JSON models shared by the CLI and HTTP)
//! ← `api` (HTTP) and the CLI in `main.rs`.

pub mod api;
pub mod force;
pub mod hand;
pub mod object;
pub mod quality;
pub mod search;
pub mod wire;
