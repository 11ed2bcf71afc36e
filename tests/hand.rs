//! The hand tests, one binary (linking each test file on its own cost CI minutes):
//! each module is one file of `tests/`.

mod util;

#[path = "hand_collision.rs"]
mod collision;
#[path = "hand_description.rs"]
mod description;
#[path = "hand_effort.rs"]
mod effort;
#[path = "hand_evaluate.rs"]
mod evaluate;
#[path = "hand_jaw.rs"]
mod jaw;
#[path = "hand_moveit.rs"]
mod moveit;
#[path = "hand_palm.rs"]
mod palm;
#[path = "hand_pose.rs"]
mod pose;
#[path = "hand_robust.rs"]
mod robust;
#[path = "hand_scans.rs"]
mod scans;
#[path = "hand_search.rs"]
mod search;
#[path = "hand_urdf.rs"]
mod urdf;
