//! A log sink that stops reading never stops the server (issue 25): `graspd serve` with
//! stderr a pipe nobody reads keeps answering, counts the lines it dropped, says so once
//! the sink reads again, and stops on SIGTERM.

use std::io::Read;
use std::net::SocketAddr;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// One GET with short timeouts: its status and body, `None` when the server does not
/// answer in time.
fn answer(addr: SocketAddr, path: &str) -> Option<(u16, String)> {
    crate::util::http_within(addr, "GET", path, Duration::from_secs(3))
        .map(|r| (r.status, r.text()))
}

#[test]
fn a_stalled_log_sink_drops_lines_and_never_stops_the_server() {
    let addr = crate::util::free_addr();
    let mut server = crate::util::Killed(
        Command::new(env!("CARGO_BIN_EXE_graspd"))
            .args(["serve", "--addr", &addr.to_string()])
            .env_remove("RUST_LOG")
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let child = &mut server.0;
    let start = Instant::now();
    while answer(addr, "/readyz").is_none_or(|(s, _)| s != 200) {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "never became ready"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    // Each refused request logs a line at info: far more than a pipe (64 KiB) and the
    // writer's queue hold. Before issue 25 the server stopped answering after about 370.
    let requests = 10_000;
    assert!(requests > graspd::api::logs::QUEUED_LINES + 1000);
    let mut probes = Vec::new();
    for i in 0..requests {
        let got = answer(addr, &format!("/no/such/route/{i}"));
        assert_eq!(
            got.map(|(s, _)| s),
            Some(404),
            "request {i} with a stalled log sink"
        );
        if i % 100 == 0 {
            let t = Instant::now();
            let (status, _) = answer(addr, "/healthz").expect("healthz answers");
            assert_eq!(status, 200);
            probes.push(t.elapsed());
        }
    }
    probes.sort();
    eprintln!(
        "stalled log sink: {requests} requests answered, /healthz p99 {:?} max {:?} over {} probes",
        probes[probes.len() * 99 / 100],
        probes[probes.len() - 1],
        probes.len()
    );
    let (status, _) = answer(addr, "/healthz").expect("healthz answers");
    assert_eq!(status, 200);
    let (_, metrics) = answer(addr, "/metrics").expect("metrics answer");
    let dropped: u64 = metrics
        .lines()
        .find_map(|l| l.strip_prefix("graspd_log_lines_dropped_total "))
        .expect("the dropped-lines counter")
        .trim()
        .parse()
        .unwrap();
    assert!(dropped > 1000, "{dropped} lines dropped");
    // A COLLADA file that makes the third-party parser panic: the loader catches it and
    // answers 422, and the panic's message goes through the lossy queue too (the
    // standard panic hook would wait for the stalled sink, holding the CPU slot).
    let dae = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/fuzz/dae-c5638a9a99584c5331600fa06aafbc80662cbb54"
    ))
    .unwrap();
    for i in 0..4 {
        let t = Instant::now();
        let r = crate::util::http(
            addr,
            "POST",
            "/v1/objects?format=dae",
            &[("content-type", "application/octet-stream")],
            &dae,
        );
        assert_eq!(r.status, 422, "upload {i}: {}", r.text());
        assert!(
            t.elapsed() < Duration::from_secs(5),
            "upload {i} took {:?}",
            t.elapsed()
        );
    }
    // The sink reads again: one line says how many were lost.
    let mut stderr = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut all = String::new();
        let _ = stderr.read_to_string(&mut all);
        all
    });
    std::thread::sleep(Duration::from_secs(3));
    let term = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(term.success());
    let stop = Instant::now();
    let code = child.wait().unwrap();
    assert!(code.success(), "graspd exited with {code:?}");
    assert!(
        stop.elapsed() < Duration::from_secs(10),
        "SIGTERM took {:?}",
        stop.elapsed()
    );
    let log = reader.join().unwrap();
    assert!(
        log.contains("log lines were dropped"),
        "no line about the drops in: {}",
        &log[log.len().saturating_sub(2000)..]
    );
    assert!(
        log.contains("graspd stopped"),
        "the last lines were written"
    );
}
