//! Prometheus metrics, written by hand (text exposition format 0.0.4): requests by
//! route, method and status, latency histograms per route, candidates evaluated,
//! CPU-slot use and the object store's size.
//!
//! A mutex-guarded map is plenty here: one short lock per request, and routes are
//! labelled by their template (`/v1/objects/{id}`), so the label set stays small.

use crate::service::{Backend, LATENCY_BUCKETS};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Upper bounds of the latency buckets, seconds.
const BUCKETS: [f64; 14] = [
    0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0,
];

#[derive(Default)]
struct RouteStats {
    by_status: BTreeMap<u16, u64>,
    buckets: [u64; BUCKETS.len()],
    count: u64,
    sum_seconds: f64,
}

/// The service's counters; one per process, shared through `AppState`.
pub struct Metrics {
    started: Instant,
    routes: Mutex<BTreeMap<(String, String), RouteStats>>,
    candidates_evaluated: AtomicU64,
    cpu_rejected_busy: AtomicU64,
    cpu_rejected_overloaded: AtomicU64,
    timeouts: AtomicU64,
    cancelled: AtomicU64,
    too_costly: AtomicU64,
}

impl Default for Metrics {
    fn default() -> Self {
        Metrics {
            started: Instant::now(),
            routes: Mutex::new(BTreeMap::new()),
            candidates_evaluated: AtomicU64::new(0),
            cpu_rejected_busy: AtomicU64::new(0),
            cpu_rejected_overloaded: AtomicU64::new(0),
            timeouts: AtomicU64::new(0),
            cancelled: AtomicU64::new(0),
            too_costly: AtomicU64::new(0),
        }
    }
}

impl Metrics {
    /// Records one finished request.
    pub fn record(&self, route: &str, method: &str, status: u16, latency: Duration) {
        let secs = latency.as_secs_f64();
        let mut routes = self.routes.lock().unwrap_or_else(|p| p.into_inner());
        let stats = routes
            .entry((route.to_owned(), method.to_owned()))
            .or_default();
        *stats.by_status.entry(status).or_default() += 1;
        stats.count += 1;
        stats.sum_seconds += secs;
        if let Some(i) = BUCKETS.iter().position(|&b| secs <= b) {
            stats.buckets[i] += 1;
        }
    }

    /// Adds to the number of candidate contact sets scored by searches.
    pub fn add_candidates(&self, n: u64) {
        self.candidates_evaluated.fetch_add(n, Ordering::Relaxed);
    }

    /// Counts a request refused for want of a CPU slot (`busy`: queue full, 429;
    /// otherwise the queue wait ran out, 503).
    pub fn cpu_rejected(&self, busy: bool) {
        let c = if busy {
            &self.cpu_rejected_busy
        } else {
            &self.cpu_rejected_overloaded
        };
        c.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts a CPU job told to stop because its request was dropped (the client hung
    /// up, or the request timed out) before it answered.
    pub fn cancelled(&self) {
        self.cancelled.fetch_add(1, Ordering::Relaxed);
    }

    /// Counts a call that failed because its estimated cost was over
    /// `--max-request-cost` (refused before it ran); other failures are counted by
    /// status in the request counters.
    pub fn count_refusal(&self, e: &crate::service::Error) {
        if matches!(e, crate::service::Error::TooCostly { .. }) {
            self.too_costly.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// Counts a request that ran past the request timeout.
    pub fn timed_out(&self) {
        self.timeouts.fetch_add(1, Ordering::Relaxed);
    }

    /// Renders every metric in the Prometheus text format, the store's calls too when
    /// `store` is given.
    pub fn render(&self, gauges: &Gauges, store: Option<&Backend>) -> String {
        let mut out = String::with_capacity(4096);
        let routes = self.routes.lock().unwrap_or_else(|p| p.into_inner());
        out.push_str("# HELP graspd_http_requests_total HTTP requests by route template, method and status.\n");
        out.push_str("# TYPE graspd_http_requests_total counter\n");
        for ((route, method), s) in routes.iter() {
            for (status, n) in &s.by_status {
                let _ = writeln!(
                    out,
                    "graspd_http_requests_total{{route=\"{route}\",method=\"{method}\",status=\"{status}\"}} {n}"
                );
            }
        }
        out.push_str("# HELP graspd_http_request_duration_seconds Time from request to response, by route.\n");
        out.push_str("# TYPE graspd_http_request_duration_seconds histogram\n");
        for ((route, method), s) in routes.iter() {
            let labels = format!("route=\"{route}\",method=\"{method}\"");
            let mut cumulative = 0;
            for (b, n) in BUCKETS.iter().zip(s.buckets) {
                cumulative += n;
                let _ = writeln!(
                    out,
                    "graspd_http_request_duration_seconds_bucket{{{labels},le=\"{b}\"}} {cumulative}"
                );
            }
            let _ = writeln!(
                out,
                "graspd_http_request_duration_seconds_bucket{{{labels},le=\"+Inf\"}} {}",
                s.count
            );
            let _ = writeln!(
                out,
                "graspd_http_request_duration_seconds_sum{{{labels}}} {}",
                s.sum_seconds
            );
            let _ = writeln!(
                out,
                "graspd_http_request_duration_seconds_count{{{labels}}} {}",
                s.count
            );
        }
        drop(routes);
        let counters = [
            (
                "graspd_candidates_evaluated_total",
                "Candidate contact sets scored by searches.",
                self.candidates_evaluated.load(Ordering::Relaxed),
            ),
            (
                "graspd_cpu_rejected_busy_total",
                "CPU-heavy requests answered 429 because the wait queue was full.",
                self.cpu_rejected_busy.load(Ordering::Relaxed),
            ),
            (
                "graspd_cpu_rejected_overloaded_total",
                "CPU-heavy requests answered 503 because no slot freed in time.",
                self.cpu_rejected_overloaded.load(Ordering::Relaxed),
            ),
            (
                "graspd_request_timeouts_total",
                "Requests answered 503 after the request timeout.",
                self.timeouts.load(Ordering::Relaxed),
            ),
            (
                "graspd_cpu_jobs_cancelled_total",
                "CPU-heavy requests stopped because their client hung up or their time ran out.",
                self.cancelled.load(Ordering::Relaxed),
            ),
            (
                "graspd_requests_too_costly_total",
                "Requests answered 422 before running: estimated cost over --max-request-cost.",
                self.too_costly.load(Ordering::Relaxed),
            ),
            (
                "graspd_log_lines_dropped_total",
                "Log lines dropped because the log sink (stderr) did not keep up.",
                super::logs::dropped(),
            ),
        ];
        let j = &gauges.jobs;
        let job_counters = [
            (
                "graspd_job_items_computed_total",
                "Batch job items computed (each item is computed once, then read from the store).",
                j.computed,
            ),
            (
                "graspd_job_items_reused_total",
                "Batch job items answered from a result stored before.",
                j.reused,
            ),
            (
                "graspd_job_result_write_retries_total",
                "Job result writes that failed (a full disk, a store down) and were tried again.",
                j.write_retries,
            ),
            (
                "graspd_jobs_rejected_items_total",
                "Jobs refused for having more items than --max-job-items.",
                j.rejected_items,
            ),
            (
                "graspd_jobs_rejected_queue_total",
                "Jobs refused (429) because --max-jobs were queued or running.",
                j.rejected_queue,
            ),
            (
                "graspd_job_items_claimed_total",
                "Batch job items this replica took from the queue.",
                j.claimed,
            ),
            (
                "graspd_job_items_expired_total",
                "Items taken over from another replica whose lease had run out (shared queue).",
                j.expired,
            ),
            (
                "graspd_job_items_retried_total",
                "Items taken that had been taken before: by a replica that died, stopped or failed.",
                j.retried,
            ),
        ];
        for (name, help, v) in counters.into_iter().chain(job_counters) {
            let _ = writeln!(
                out,
                "# HELP {name} {help}\n# TYPE {name} counter\n{name} {v}"
            );
        }
        let gauges = [
            (
                "graspd_objects_stored",
                "Objects in the store (uploads, not built-ins).",
                gauges.objects_stored as f64,
            ),
            (
                "graspd_object_store_bytes",
                "Bytes of stored object files.",
                gauges.store_bytes as f64,
            ),
            (
                "graspd_hands_stored",
                "Hand descriptions in the store (not built-ins).",
                gauges.hands_stored as f64,
            ),
            (
                "graspd_cpu_jobs_running",
                "CPU-heavy requests running now.",
                gauges.cpu_running as f64,
            ),
            (
                "graspd_cpu_jobs_waiting",
                "CPU-heavy requests waiting for a slot.",
                gauges.cpu_waiting as f64,
            ),
            (
                "graspd_jobs_active",
                "Batch jobs queued or running now.",
                j.active as f64,
            ),
            (
                "graspd_job_queue_depth",
                "Items of active jobs not finished yet (every replica's, with a shared queue).",
                j.depth as f64,
            ),
            (
                "graspd_jobs_active_limit",
                "Most batch jobs queued or running at once (--max-jobs).",
                j.max_active as f64,
            ),
            (
                "graspd_job_items_limit",
                "Most items a batch job may have (--max-job-items).",
                j.max_items as f64,
            ),
            (
                "graspd_job_workers",
                "Batch items computed at once: the job share of the CPU slots (--job-cpu-share).",
                j.workers as f64,
            ),
            (
                "graspd_uptime_seconds",
                "Seconds since the service started.",
                self.started.elapsed().as_secs_f64(),
            ),
        ];
        for (name, help, v) in gauges {
            let _ = writeln!(out, "# HELP {name} {help}\n# TYPE {name} gauge\n{name} {v}");
        }
        if let Some(backend) = store {
            render_store(&mut out, backend);
        }
        out
    }
}

/// The store's calls: a latency histogram and an error counter, labelled by backend.
fn render_store(out: &mut String, backend: &Backend) {
    let s = &backend.stats;
    let labels = format!("backend=\"{}\"", backend.kind);
    let calls = s.calls.load(Ordering::Relaxed);
    out.push_str("# HELP graspd_store_call_duration_seconds Time of each call to the object and result store.\n");
    out.push_str("# TYPE graspd_store_call_duration_seconds histogram\n");
    let mut cumulative = 0;
    for (b, n) in LATENCY_BUCKETS.iter().zip(&s.buckets) {
        cumulative += n.load(Ordering::Relaxed);
        let _ = writeln!(
            out,
            "graspd_store_call_duration_seconds_bucket{{{labels},le=\"{b}\"}} {cumulative}"
        );
    }
    let _ = writeln!(
        out,
        "graspd_store_call_duration_seconds_bucket{{{labels},le=\"+Inf\"}} {calls}\n\
         graspd_store_call_duration_seconds_sum{{{labels}}} {}\n\
         graspd_store_call_duration_seconds_count{{{labels}}} {calls}",
        s.micros.load(Ordering::Relaxed) as f64 / 1e6
    );
    let _ = writeln!(
        out,
        "# HELP graspd_store_errors_total Store calls that failed (unreachable, timed out, refused).\n\
         # TYPE graspd_store_errors_total counter\n\
         graspd_store_errors_total{{{labels}}} {}",
        s.errors.load(Ordering::Relaxed)
    );
}

/// Point-in-time values read when `/metrics` is scraped.
#[derive(Clone, Copy, Debug, Default)]
pub struct Gauges {
    pub objects_stored: usize,
    pub store_bytes: u64,
    pub hands_stored: usize,
    pub cpu_running: usize,
    pub cpu_waiting: usize,
    pub jobs: crate::service::jobs::JobMetrics,
}
