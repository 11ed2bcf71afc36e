//! Service configuration: where to listen, where objects live, the bearer token and
//! every limit. Built by the CLI (`graspd serve` flags or `GRASPD_*` variables) or
//! by tests with [`Config::default`].

pub use crate::service::Limits;
use std::net::SocketAddr;
use std::path::PathBuf;

/// Everything `graspd serve` needs to run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Address to listen on.
    pub addr: SocketAddr,
    /// Directory of the object store; `None`: a scratch directory of its own, removed
    /// when the service stops (tests).
    pub data_dir: Option<PathBuf>,
    /// When set, every route except `/healthz` and `/readyz` needs
    /// `Authorization: Bearer <token>`.
    pub token: Option<String>,
    /// Log one JSON object per line instead of the human format.
    pub json_logs: bool,
    /// Request, work and concurrency limits.
    pub limits: Limits,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            addr: SocketAddr::from(([127, 0, 0, 1], 8080)),
            data_dir: None,
            token: None,
            json_logs: false,
            limits: Limits::default(),
        }
    }
}
