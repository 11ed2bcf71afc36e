//! The api tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of `tests/`.

mod util;

#[path = "api_cli.rs"]
mod cli;
#[path = "api_contract.rs"]
mod contract;
#[path = "api_domain.rs"]
mod domain;
#[path = "api_fuzz.rs"]
mod fuzz;
#[path = "api_golden.rs"]
mod golden;
#[path = "api_hands.rs"]
mod hands;
#[path = "api_jobs.rs"]
mod jobs;
#[path = "api_scene.rs"]
mod scene;
#[path = "api_server.rs"]
mod server;
