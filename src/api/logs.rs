//! The server's log writer. Lines go to stderr through a bounded queue drained by a
//! thread of its own, lossy: when the sink stops reading (a log shipper that hangs, a
//! pipe nobody reads, a `| less` left open) lines are dropped and counted, and no
//! request, probe or signal ever waits for the sink. A service that loses its logs keeps
//! serving; one that stops serving because of its logs takes the robot cell down.
//!
//! The count is `graspd_log_lines_dropped_total` on `/metrics`, and once the sink reads
//! again one line says how many were lost.

use std::sync::OnceLock;
use std::time::Duration;
use tracing_appender::non_blocking::{ErrorCounter, NonBlockingBuilder, WorkerGuard};

/// Lines held for a sink that is slower than the server before lines are dropped: a
/// second of a busy server's request lines, about a megabyte.
pub const QUEUED_LINES: usize = 4096;

/// How often the count of dropped lines is looked at, to say once the sink drains.
const WATCH: Duration = Duration::from_secs(1);

static DROPPED: OnceLock<ErrorCounter> = OnceLock::new();

/// Log lines dropped so far because the sink did not keep up (0 before [`init`]).
pub fn dropped() -> u64 {
    DROPPED.get().map_or(0, |c| c.dropped_lines() as u64)
}

/// Keeps the writer's thread; on drop, queued lines get about a second to be written.
pub struct Logs {
    _guard: WorkerGuard,
}

/// Installs the global subscriber: `filter` (an `EnvFilter` directive), one JSON object
/// a line when `json`, colours only on a terminal.
pub fn init(json: bool, filter: &str) -> Logs {
    use tracing_subscriber::EnvFilter;
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new(filter));
    let ansi = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let (writer, guard) = NonBlockingBuilder::default()
        .lossy(true)
        .buffered_lines_limit(QUEUED_LINES)
        .thread_name("graspd-log")
        .finish(std::io::stderr());
    let _ = DROPPED.set(writer.error_counter());
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(writer)
        .with_ansi(ansi);
    if json {
        builder.json().init();
    } else {
        builder.init();
    }
    watch_drains();
    panics_through_the_log();
    Logs { _guard: guard }
}

/// Panic messages go through the same lossy queue. The standard hook writes them to
/// stderr itself and waits for the sink, so a caught panic (the mesh loaders catch
/// their third-party parsers' panics and answer 422) would hang its CPU slot for as
/// long as the log sink does not read.
fn panics_through_the_log() {
    std::panic::set_hook(Box::new(|info| {
        let at = info
            .location()
            .map(|l| format!("{}:{}", l.file(), l.line()))
            .unwrap_or_default();
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        tracing::error!(at, message, "panic");
    }));
}

/// Says, once a second at most and only after the drops stop, how many lines were lost
/// while the sink did not read.
fn watch_drains() {
    let spawned = std::thread::Builder::new()
        .name("graspd-log-watch".to_owned())
        .spawn(|| {
            let (mut said, mut last) = (0, 0);
            loop {
                std::thread::sleep(WATCH);
                let now = dropped();
                if now > said && now == last {
                    tracing::warn!(
                        dropped = now - said,
                        total = now,
                        "log lines were dropped: the log sink did not keep up (graspd_log_lines_dropped_total)"
                    );
                    said = now;
                }
                last = now;
            }
        });
    if let Err(e) = spawned {
        tracing::warn!(error = %e, "no thread to report dropped log lines");
    }
}
