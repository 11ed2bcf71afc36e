//! Service configuration: where to listen, where objects live, the bearer token and
//! every limit. Built by the CLI (`graspd serve` flags or `GRASPD_*` variables) or
//! by tests with [`Config::default`].

use super::Limits;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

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
    /// An object store URL (`s3://bucket/prefix`, `gs://…`, `az://…`, `file:///…`) for
    /// objects, hands and job results, shared by replicas; `None`: the data directory.
    pub store: Option<String>,
    /// A PostgreSQL URL for the shared job queue; `None`: the embedded queue.
    pub queue: Option<String>,
    /// This replica's name, in leases and in the results it computes.
    pub replica: String,
    /// How long a shared-queue claim holds without a heartbeat.
    pub lease: Duration,
}

/// The default replica name: the host's name (a pod's name in Kubernetes) and the
/// process id, so that two replicas on one host differ.
pub fn default_replica() -> String {
    let host = std::env::var("HOSTNAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .map(|h| h.trim().to_owned())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "graspd".to_owned());
    format!("{host}-{}", std::process::id())
}

impl Default for Config {
    fn default() -> Self {
        Config {
            addr: SocketAddr::from(([127, 0, 0, 1], 8080)),
            data_dir: None,
            token: None,
            json_logs: false,
            limits: Limits::default(),
            store: None,
            queue: None,
            replica: default_replica(),
            lease: Duration::from_secs(30),
        }
    }
}
