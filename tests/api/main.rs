//! The api tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of this folder, and `util` is the shared `tests/util/` crate.

use graspd_test_util as util;

mod cli;
mod cloud;
mod contract;
mod cost;
mod disk;
mod domain;
mod forms;
mod fuzz;
mod golden;
mod hands;
mod jobs;
mod logs;
mod obstacles;
mod plausible;
mod scene;
mod server;
mod slow;
mod sniff;
