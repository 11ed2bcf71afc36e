//! The search tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of this folder, and `util` is the shared `tests/util/` crate.

use graspd_test_util as util;

mod behaviour;
mod candidates;
mod links;
mod pads;
mod scene_check;
mod scenes;
mod tips;
