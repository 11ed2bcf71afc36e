//! Grasp quality measures (src/quality, docs/quality.md): closed forms on a sphere, a
//! brute-force hull, the exact two-contact test against the hull, invariances, the GraspNet
//! score and the robust epsilon.

#[path = "quality/common.rs"]
mod common;

#[path = "quality/brute.rs"]
mod brute;
#[path = "quality/closed_form.rs"]
mod closed_form;
#[path = "quality/degenerate.rs"]
mod degenerate;
#[path = "quality/graspnet.rs"]
mod graspnet;
#[path = "quality/invariance.rs"]
mod invariance;
#[path = "quality/nearest.rs"]
mod nearest;
#[path = "quality/pair.rs"]
mod pair;
#[path = "quality/robust.rs"]
mod robust;
