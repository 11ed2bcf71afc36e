//! The search tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of `tests/`.

mod util;

#[path = "search_behaviour.rs"]
mod behaviour;
#[path = "search_candidates.rs"]
mod candidates;
