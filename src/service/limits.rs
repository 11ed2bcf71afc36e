//! The limits of the service: what one request may ask for and how much work runs
//! at once.

use std::time::Duration;

/// The default `--max-request-cost`, work units: 20 core-seconds, which admits every
/// documented example, test and bench request (the largest the API tests send is
/// estimated at 4.3e5) and refuses a robust search with 63 cone edges (4.95e7).
pub const DEFAULT_MAX_REQUEST_COST: f64 = 2e7;

/// The configurable limits. Every one of them turns an over-the-limit request into a
/// 4xx/5xx problem response, never into unbounded work.
#[derive(Clone, Debug)]
pub struct Limits {
    /// Largest JSON request body (`/v1/evaluate`, `/v1/search`), bytes.
    pub json_body_bytes: usize,
    /// Largest upload body (`POST /v1/objects`), bytes.
    pub upload_body_bytes: usize,
    /// Largest number of triangles an uploaded object may have.
    pub max_triangles: usize,
    /// Largest `search.candidates` a search may ask for.
    pub max_candidates: usize,
    /// Largest estimated cost (work units, about a microsecond of one core each: see
    /// `service::cost`) of one evaluate, search, pose check or job item; a request
    /// over it is refused with 422 before it runs. `None`: no limit (the CLI).
    pub max_request_cost: Option<f64>,
    /// Most cloud points one request's scene (or one stored scene) may hold.
    pub max_scene_points: usize,
    /// Longest time one request may take before it is answered with 503.
    pub request_timeout: Duration,
    /// CPU-heavy requests (searches, optimal baselines, projections, uploads)
    /// running at once.
    pub cpu_jobs: usize,
    /// CPU-heavy requests allowed to wait for a slot; one more is answered 429.
    pub cpu_queue: usize,
    /// Longest wait for a slot before the request is answered 503.
    pub queue_wait: Duration,
    /// Time in-flight requests get to finish after SIGTERM / Ctrl-C.
    pub shutdown_grace: Duration,
    /// Most items one batch job may have.
    pub job_items: usize,
    /// Most batch jobs queued or running at once.
    pub jobs_active: usize,
    /// The share of the CPU slots batch jobs may take (0 to 1; at least one worker):
    /// interactive requests keep the rest.
    pub job_cpu_share: f64,
    /// Bytes of prepared objects kept in memory (least recently used out first): a
    /// search on a cached object does not read or re-prepare it.
    pub object_cache_bytes: usize,
    /// Longest time a client may take to send a request's head (request line and
    /// headers), and so also to start its next request on a kept-alive connection: past
    /// it the connection is closed. A slow body is bounded by `request_timeout`.
    pub header_read_timeout: Duration,
    /// Connections served at once; more wait in the listen backlog until one closes,
    /// and the open ones are unharmed.
    pub max_connections: usize,
}

impl Limits {
    /// The limits of the job queue these limits give.
    pub fn job_limits(&self) -> super::jobs::JobLimits {
        super::jobs::JobLimits {
            max_items: self.job_items,
            max_active: self.jobs_active,
            workers: ((self.cpu_jobs as f64 * self.job_cpu_share).floor() as usize).max(1),
            threads: self.cpu_jobs,
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Limits {
            json_body_bytes: 1 << 20,
            upload_body_bytes: 64 << 20,
            max_triangles: 1_000_000,
            max_candidates: 200_000,
            max_request_cost: Some(DEFAULT_MAX_REQUEST_COST),
            max_scene_points: crate::wire::obstacles::validate::DEFAULT_MAX_SCENE_POINTS,
            request_timeout: Duration::from_secs(30),
            cpu_jobs: cores,
            cpu_queue: 4 * cores,
            queue_wait: Duration::from_secs(2),
            shutdown_grace: Duration::from_secs(10),
            job_items: 100_000,
            jobs_active: 16,
            job_cpu_share: 0.5,
            object_cache_bytes: 256 << 20,
            header_read_timeout: Duration::from_secs(10),
            max_connections: 8192,
        }
    }
}
