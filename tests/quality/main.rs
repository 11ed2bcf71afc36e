//! Grasp quality measures (src/quality, docs/quality.md): closed forms on a sphere, a
//! brute-force hull, the exact two-contact test against the hull, invariances, the GraspNet
//! score and the robust epsilon.

use graspd_test_util::quality as common;

mod brute;
mod closed_form;
mod degenerate;
mod graspnet;
mod invariance;
mod nearest;
mod pair;
mod robust;
