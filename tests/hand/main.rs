//! The hand tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of this folder, and `util` is the shared `tests/util/` crate.

use graspd_test_util as util;

mod collision;
mod description;
mod effort;
mod evaluate;
mod jaw;
mod moveit;
mod palm;
mod pose;
mod robust;
mod scans;
mod search;
mod urdf;
