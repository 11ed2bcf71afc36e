//! The object tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of `tests/`.

mod util;

#[path = "object_builtin.rs"]
mod builtin;
#[path = "object_clean.rs"]
mod clean;
#[path = "object_errors.rs"]
mod errors;
#[path = "object_formats.rs"]
mod formats;
#[path = "object_real.rs"]
mod real;
#[path = "object_sampling.rs"]
mod sampling;
#[path = "object_store.rs"]
mod store;
#[path = "object_urdf.rs"]
mod urdf;
