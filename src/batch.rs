//! `graspd batch MANIFEST --out results.ndjson`: a job without a server. The manifest is
//! the body of `POST /v1/jobs` (JSON or YAML); each finished item is appended to
//! `--out` as the line `GET /v1/jobs/{id}/results` streams, flushed as it is written,
//! so `--resume` after any stop skips what is there. `--shard i/N` (or an Indexed
//! Job's `JOB_COMPLETION_INDEX` and `JOB_COMPLETIONS`) runs the items whose index is
//! `i` modulo `N`.

use crate::cli::BatchArgs;
use graspd::service::jobs::{Item, Outcome, Tally, expand, line, run_item};
use graspd::service::{self, Limits, Service};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeSet;
use std::io::{BufRead, IsTerminal, Write};
use std::time::{Duration, Instant};

/// Why a batch stopped: the exit status and the message.
pub struct Failure {
    pub code: u8,
    pub message: String,
}

fn input(message: String) -> Failure {
    Failure { code: 2, message }
}

fn ours(message: String) -> Failure {
    Failure { code: 1, message }
}

/// This run's slice: `(i, N)` from `--shard i/N`, else from an Indexed Job's variables.
fn shard(args: &BatchArgs) -> Result<(usize, usize), Failure> {
    let (text, source) = match &args.shard {
        Some(s) => (s.clone(), "--shard"),
        None => match (
            std::env::var("JOB_COMPLETION_INDEX"),
            std::env::var("JOB_COMPLETIONS"),
        ) {
            (Ok(i), Ok(n)) => (format!("{i}/{n}"), "JOB_COMPLETION_INDEX/JOB_COMPLETIONS"),
            _ => return Ok((0, 1)),
        },
    };
    let parsed = text.split_once('/').and_then(|(i, n)| {
        Some((
            i.trim().parse::<usize>().ok()?,
            n.trim().parse::<usize>().ok()?,
        ))
    });
    match parsed {
        Some((i, n)) if n > 0 && i < n => Ok((i, n)),
        _ => Err(input(format!(
            "{source}: {text:?} is not a shard i/N with 0 <= i < N"
        ))),
    }
}

/// The items already in `path` (index and outcome; each line's `request_hash` must be
/// that item's of `items`, or the file belongs to another manifest), the file cut back
/// to its last whole line so appends continue cleanly.
fn resume(path: &std::path::Path, items: &[Item]) -> Result<Vec<(usize, Outcome)>, Failure> {
    let Ok(file) = std::fs::File::open(path) else {
        return Ok(Vec::new());
    };
    let mut kept = Vec::new();
    let mut whole = 0u64;
    let mut reader = std::io::BufReader::new(file);
    let mut buf = String::new();
    loop {
        buf.clear();
        let n = reader
            .read_line(&mut buf)
            .map_err(|e| ours(format!("cannot read {}: {e}", path.display())))?;
        // A line cut short by a stop is dropped and its item run again.
        let Some(v) = buf
            .ends_with('\n')
            .then(|| serde_json::from_str::<serde_json::Value>(&buf).ok())
            .flatten()
        else {
            break;
        };
        let index = v["index"].as_u64().map(|i| i as usize);
        let Some(index) = index.filter(|&i| i < items.len()) else {
            return Err(input(format!(
                "{}: a line without a valid index",
                path.display()
            )));
        };
        if v["request_hash"].as_str() != Some(items[index].hash().as_str()) {
            return Err(input(format!(
                "{}: line of item {index} is not this manifest's (request_hash differs)",
                path.display()
            )));
        }
        let ok = v["status"] == "ok";
        let body = if ok { &v["response"] } else { &v["problem"] };
        let body = serde_json::to_vec(body).unwrap_or_default();
        kept.push((
            index,
            Outcome {
                ok,
                body,
                replica: None,
            },
        ));
        whole += n as u64;
    }
    let file = std::fs::OpenOptions::new()
        .write(true)
        .open(path)
        .map_err(|e| ours(format!("cannot open {}: {e}", path.display())))?;
    file.set_len(whole).map_err(|e| {
        ours(format!(
            "cannot cut {} back to its whole lines: {e}",
            path.display()
        ))
    })?;
    Ok(kept)
}

/// Progress on stderr: a bar with rate and ETA on a terminal, a plain line every few
/// seconds otherwise.
struct Progress {
    bar: Option<ProgressBar>,
    total: u64,
    done: u64,
    started: Instant,
    last_line: Instant,
}

impl Progress {
    fn new(total: u64, done: u64) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total).with_position(done);
            if let Ok(style) =
                ProgressStyle::with_template("{bar:40} {pos}/{len} items, {per_sec}, ETA {eta}")
            {
                bar.set_style(style);
            }
            bar
        });
        Progress {
            bar,
            total,
            done,
            started: Instant::now(),
            last_line: Instant::now(),
        }
    }

    fn step(&mut self, done_here: u64) {
        self.done += 1;
        if let Some(bar) = &self.bar {
            bar.inc(1);
            return;
        }
        if self.last_line.elapsed() >= Duration::from_secs(5) || self.done == self.total {
            let secs = self.started.elapsed().as_secs_f64();
            let rate = done_here as f64 / secs.max(1e-9);
            let eta = (self.total - self.done) as f64 / rate.max(1e-9);
            eprintln!(
                "graspd batch: {}/{} items, {rate:.1} items/s, ETA {eta:.0} s",
                self.done, self.total
            );
            self.last_line = Instant::now();
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
}

/// Runs the batch; prints the summary table on stdout.
pub fn run(args: &BatchArgs) -> Result<(), Failure> {
    let bytes = if args.manifest.as_os_str() == "-" {
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut b).map(|_| b)
    } else {
        std::fs::read(&args.manifest)
    }
    .map_err(|e| input(format!("cannot read {}: {e}", args.manifest.display())))?;
    let yaml = !bytes
        .iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b == b'{');
    let limits = Limits::default();
    let items = expand(&bytes, yaml, limits.job_items)
        .map_err(|e| input(format!("{}: {e}", args.manifest.display())))?;
    let (shard, shards) = shard(args)?;
    let kept = if args.resume {
        resume(&args.out, &items)?
    } else {
        Vec::new()
    };
    let done: BTreeSet<usize> = kept.iter().map(|(i, _)| *i).collect();
    let mine: Vec<usize> = (0..items.len()).filter(|i| i % shards == shard).collect();
    let todo: Vec<usize> = mine.iter().copied().filter(|i| !done.contains(i)).collect();
    let service = service::backend(args.store.as_deref(), args.data_dir.as_deref())
        .and_then(|b| Service::open_in(b, limits))
        .map_err(|e| ours(e.to_string()))?;
    let mut out = std::fs::OpenOptions::new()
        .create(true)
        .append(args.resume)
        .write(true)
        .truncate(!args.resume)
        .open(&args.out)
        .map_err(|e| ours(format!("cannot write {}: {e}", args.out.display())))?;
    let mut tally = Tally::default();
    for (index, outcome) in &kept {
        tally.add(&items[*index], outcome);
    }
    let mut progress = Progress::new(mine.len() as u64, (mine.len() - todo.len()) as u64);
    for (n, &index) in todo.iter().enumerate() {
        let item = &items[index];
        let outcome = run_item(&service, item);
        out.write_all(&line(index, item, &item.hash(), &outcome))
            .and_then(|_| out.flush())
            .map_err(|e| ours(format!("cannot write {}: {e}", args.out.display())))?;
        tally.add(item, &outcome);
        progress.step(n as u64 + 1);
    }
    out.sync_all()
        .map_err(|e| ours(format!("cannot write {}: {e}", args.out.display())))?;
    progress.finish();
    let summary = tally.summary();
    print!("{}", summary.table());
    if let Some(path) = &args.summary {
        let json = serde_json::to_vec_pretty(&summary).unwrap_or_default();
        std::fs::write(path, json)
            .map_err(|e| ours(format!("cannot write {}: {e}", path.display())))?;
    }
    Ok(())
}
