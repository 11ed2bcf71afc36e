//! Command-line arguments as clap parses them (ripgrep's "low args"), then turned
//! into the service's [`Config`] (the "high args").

use clap::{Args, Parser, Subcommand};
use graspd::service::{Config, DEFAULT_MAX_REQUEST_COST, Limits};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

/// Grasp evaluation for multifingered grippers (Kumar & Waldron force distribution).
#[derive(Debug, Parser)]
#[command(name = "graspd", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// What to do.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Serve the HTTP API.
    Serve(ServeArgs),
    /// Evaluate one contact set: read a JSON request from FILE (or `-` for stdin),
    /// print the JSON response.
    Evaluate(FileArgs),
    /// Search grasps on an object: read a JSON request from FILE (or `-`), print the
    /// JSON response.
    Search(FileArgs),
    /// Run a batch job without a server: the manifest is the body of POST /v1/jobs
    /// (JSON or YAML); results go to --out as NDJSON, the summary table to stdout.
    Batch(BatchArgs),
}

/// `graspd batch` arguments.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// The manifest (JSON or YAML), or `-` for standard input.
    pub manifest: PathBuf,
    /// Where the results go, one NDJSON line per item.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Object and hand store to resolve stored ids in (built-ins need none).
    #[arg(long, env = "GRASPD_DATA_DIR")]
    pub data_dir: Option<PathBuf>,
    /// An object store URL to resolve stored ids in instead (as `serve --store`).
    #[arg(long, env = "GRASPD_STORE")]
    pub store: Option<String>,
    /// Run one slice: the items whose index is I modulo N (default: an Indexed Job's
    /// JOB_COMPLETION_INDEX/JOB_COMPLETIONS when set, else everything).
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Skip the items already in --out (a line cut short is run again).
    #[arg(long)]
    pub resume: bool,
    /// Also write the summary as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub summary: Option<PathBuf>,
}

/// `graspd evaluate` / `graspd search` arguments.
#[derive(Debug, Args)]
pub struct FileArgs {
    /// The request file, or `-` for standard input.
    pub file: PathBuf,
    /// Object store to resolve stored object ids in (built-ins need none).
    #[arg(long, env = "GRASPD_DATA_DIR")]
    pub data_dir: Option<PathBuf>,
    /// An object store URL to resolve stored ids in instead (as `serve --store`).
    #[arg(long, env = "GRASPD_STORE")]
    pub store: Option<String>,
    /// Also write the answer's scene (glTF 2.0 binary) to this file.
    #[arg(long, value_name = "FILE")]
    pub glb: Option<PathBuf>,
}

/// `graspd serve` arguments; every one also as a `GRASPD_*` variable.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "GRASPD_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Directory of the object store (created when missing).
    #[arg(long, env = "GRASPD_DATA_DIR", default_value = "data")]
    pub data_dir: PathBuf,
    /// Log one JSON object per line.
    #[arg(long, env = "GRASPD_JSON_LOGS")]
    pub json_logs: bool,
    /// Bearer token every route but /healthz and /readyz requires (prefer the
    /// variable: a flag shows in `ps`).
    #[arg(long, env = "GRASPD_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// Largest JSON request body, bytes.
    #[arg(long, env = "GRASPD_MAX_JSON_BYTES", default_value_t = Limits::default().json_body_bytes)]
    pub max_json_bytes: usize,
    /// Largest upload body, bytes.
    #[arg(long, env = "GRASPD_MAX_UPLOAD_BYTES", default_value_t = Limits::default().upload_body_bytes)]
    pub max_upload_bytes: usize,
    /// Largest number of triangles per object.
    #[arg(long, env = "GRASPD_MAX_TRIANGLES", default_value_t = Limits::default().max_triangles)]
    pub max_triangles: usize,
    /// Largest number of candidates per search.
    #[arg(long, env = "GRASPD_MAX_CANDIDATES", default_value_t = Limits::default().max_candidates)]
    pub max_candidates: usize,
    /// Largest estimated cost of one evaluate, search, pose check or job item, in work
    /// units (about a microsecond of one core each); a request over it is refused with
    /// 422 before it runs, naming what to lower. 0: no limit.
    #[arg(long, env = "GRASPD_MAX_REQUEST_COST", default_value_t = DEFAULT_MAX_REQUEST_COST)]
    pub max_request_cost: f64,
    /// Most cloud points one request's scene (or one stored scene) may hold.
    #[arg(long, env = "GRASPD_MAX_SCENE_POINTS", default_value_t = Limits::default().max_scene_points)]
    pub max_scene_points: usize,
    /// Longest time one request may take, milliseconds.
    #[arg(long, env = "GRASPD_REQUEST_TIMEOUT_MS", default_value_t = 30_000)]
    pub request_timeout_ms: u64,
    /// CPU-heavy requests running at once (default: the number of cores).
    #[arg(long, env = "GRASPD_CPU_JOBS")]
    pub cpu_jobs: Option<usize>,
    /// CPU-heavy requests allowed to wait for a slot (default: 4 per slot).
    #[arg(long, env = "GRASPD_CPU_QUEUE")]
    pub cpu_queue: Option<usize>,
    /// Longest wait for a CPU slot before answering 503, milliseconds.
    #[arg(long, env = "GRASPD_QUEUE_WAIT_MS", default_value_t = 2_000)]
    pub queue_wait_ms: u64,
    /// Time in-flight requests get after SIGTERM / Ctrl-C, milliseconds.
    #[arg(long, env = "GRASPD_SHUTDOWN_GRACE_MS", default_value_t = 10_000)]
    pub shutdown_grace_ms: u64,
    /// Most items one batch job may have.
    #[arg(long, env = "GRASPD_MAX_JOB_ITEMS", default_value_t = Limits::default().job_items)]
    pub max_job_items: usize,
    /// Most batch jobs queued or running at once; one more is answered 429.
    #[arg(long, env = "GRASPD_MAX_JOBS", default_value_t = Limits::default().jobs_active)]
    pub max_jobs: usize,
    /// Share of the CPU slots batch jobs may take, 0 to 1 (at least one worker).
    #[arg(long, env = "GRASPD_JOB_CPU_SHARE", default_value_t = Limits::default().job_cpu_share)]
    pub job_cpu_share: f64,
    /// Bytes of prepared objects kept in memory, least recently used out first.
    #[arg(long, env = "GRASPD_OBJECT_CACHE_BYTES", default_value_t = Limits::default().object_cache_bytes)]
    pub object_cache_bytes: usize,
    /// Longest time a client may take to send a request's head, and to start its next
    /// request on a kept-alive connection, milliseconds; then the connection is closed.
    #[arg(long, env = "GRASPD_HEADER_READ_TIMEOUT_MS", default_value_t = 10_000)]
    pub header_read_timeout_ms: u64,
    /// Connections served at once; more wait in the listen backlog.
    #[arg(long, env = "GRASPD_MAX_CONNECTIONS", default_value_t = Limits::default().max_connections)]
    pub max_connections: usize,
    /// Keep objects, hands and job results in this object store instead of
    /// --data-dir: s3://bucket/prefix, gs://bucket/prefix, az://container/prefix or
    /// file:///path. Credentials and endpoints come from the AWS_*, GOOGLE_* and AZURE_*
    /// variables.
    #[arg(long, env = "GRASPD_STORE")]
    pub store: Option<String>,
    /// Share the job queue through PostgreSQL (postgres://user:password@host/db; needs
    /// --store). Without it, jobs stay in this process.
    #[arg(long, env = "GRASPD_QUEUE", hide_env_values = true)]
    pub queue: Option<String>,
    /// This replica's name in leases and results (default: host name and process id).
    #[arg(long, env = "GRASPD_REPLICA")]
    pub replica: Option<String>,
    /// Seconds a claimed job item stays this replica's without a heartbeat; after that
    /// another replica takes it over.
    #[arg(long, env = "GRASPD_LEASE_SECS", default_value_t = 30.0)]
    pub lease_secs: f64,
}

impl ServeArgs {
    /// The validated service configuration.
    pub fn into_config(self) -> anyhow::Result<Config> {
        let d = Limits::default();
        let cpu_jobs = self.cpu_jobs.unwrap_or(d.cpu_jobs);
        if cpu_jobs == 0 {
            anyhow::bail!("--cpu-jobs must be at least 1");
        }
        if self.request_timeout_ms == 0 {
            anyhow::bail!("--request-timeout-ms must be at least 1");
        }
        if !(self.job_cpu_share > 0.0 && self.job_cpu_share <= 1.0) {
            anyhow::bail!("--job-cpu-share must be above 0 and at most 1");
        }
        if self.max_jobs == 0 || self.max_job_items == 0 {
            anyhow::bail!("--max-jobs and --max-job-items must be at least 1");
        }
        if self.header_read_timeout_ms == 0 || self.max_connections == 0 {
            anyhow::bail!("--header-read-timeout-ms and --max-connections must be at least 1");
        }
        if !(self.lease_secs.is_finite() && self.lease_secs >= 1.0) {
            anyhow::bail!("--lease-secs must be at least 1");
        }
        let replica = self
            .replica
            .unwrap_or_else(graspd::service::default_replica);
        if replica.is_empty()
            || replica.len() > 64
            || !replica
                .bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"._:-".contains(&b))
        {
            anyhow::bail!(
                "--replica {replica:?}: use 1 to 64 letters, digits, '.', '_', ':' or '-'"
            );
        }
        Ok(Config {
            addr: self.addr,
            data_dir: Some(self.data_dir),
            token: self.token.filter(|t| !t.is_empty()),
            store: self.store.filter(|s| !s.is_empty()),
            queue: self.queue.filter(|q| !q.is_empty()),
            replica,
            lease: Duration::from_secs_f64(self.lease_secs),
            json_logs: self.json_logs,
            limits: Limits {
                json_body_bytes: self.max_json_bytes,
                upload_body_bytes: self.max_upload_bytes,
                max_triangles: self.max_triangles,
                max_candidates: self.max_candidates,
                max_request_cost: (self.max_request_cost > 0.0).then_some(self.max_request_cost),
                max_scene_points: self.max_scene_points,
                request_timeout: Duration::from_millis(self.request_timeout_ms),
                cpu_jobs,
                cpu_queue: self.cpu_queue.unwrap_or(4 * cpu_jobs),
                queue_wait: Duration::from_millis(self.queue_wait_ms),
                shutdown_grace: Duration::from_millis(self.shutdown_grace_ms),
                job_items: self.max_job_items,
                jobs_active: self.max_jobs,
                job_cpu_share: self.job_cpu_share,
                object_cache_bytes: self.object_cache_bytes,
                header_read_timeout: Duration::from_millis(self.header_read_timeout_ms),
                max_connections: self.max_connections,
            },
        })
    }
}
