//! The object tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of this folder, and `util` is the shared `tests/util/` crate.

use graspd_test_util as util;

mod builtin;
mod clean;
mod cloud;
mod errors;
mod formats;
mod real;
mod sampling;
mod store;
mod urdf;
