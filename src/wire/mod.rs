//! JSON request and response models shared by the CLI and the HTTP API, with
//! validation that names the offending field by JSON pointer.

pub mod check;
pub mod contact;
pub mod error;
pub mod evaluate;
pub mod hand;
pub mod listing;
pub mod obstacles;
pub mod plain;
pub mod plausible;
pub mod poses;
pub mod quality;
pub mod scene;
pub mod search;
pub mod whole;

pub use error::{WireError, WireErrorKind};
