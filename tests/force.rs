//! The force tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of `tests/`.

mod util;

#[path = "force_edge.rs"]
mod edge;
#[path = "force_optimal.rs"]
mod optimal;
#[path = "force_paper.rs"]
mod paper;
#[path = "force_pinv.rs"]
mod pinv;
#[path = "force_props.rs"]
mod props;
#[path = "force_robust.rs"]
mod robust;
#[path = "force_wire.rs"]
mod wire;
