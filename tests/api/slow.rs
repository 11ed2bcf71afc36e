//! Slow and idle clients cannot hold the server (issue 25): a request head that trickles
//! in, or a kept-alive connection left idle, is closed after the header read timeout;
//! past `max_connections` new connections wait while the open ones are served.

use crate::util::TestServer;
use graspd::service::{Config, Limits};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

fn server(header_read_timeout: Duration, max_connections: usize) -> TestServer {
    TestServer::start(Config {
        limits: Limits {
            header_read_timeout,
            max_connections,
            ..Limits::default()
        },
        ..Config::default()
    })
}

/// How long until the server closes `s` (reads see the end), at most `limit`.
fn closed_within(s: &mut TcpStream, limit: Duration) -> Option<Duration> {
    let start = Instant::now();
    s.set_read_timeout(Some(Duration::from_millis(100)))
        .unwrap();
    let mut buf = [0u8; 4096];
    while start.elapsed() < limit {
        match s.read(&mut buf) {
            Ok(0) => return Some(start.elapsed()),
            Ok(_) => {}
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) => {}
            Err(_) => return Some(start.elapsed()),
        }
    }
    None
}

/// Sends a whole GET on `s` (kept alive) and reads its status line.
fn get(s: &mut TcpStream, addr: SocketAddr, path: &str) -> Option<String> {
    s.set_read_timeout(Some(Duration::from_secs(5))).ok()?;
    write!(s, "GET {path} HTTP/1.1\r\nHost: {addr}\r\n\r\n").ok()?;
    let mut got = Vec::new();
    let mut buf = [0u8; 4096];
    while !got.windows(4).any(|w| w == b"\r\n\r\n") {
        let n = s.read(&mut buf).ok()?;
        if n == 0 {
            return None;
        }
        got.extend_from_slice(&buf[..n]);
    }
    String::from_utf8_lossy(&got)
        .lines()
        .next()
        .map(str::to_owned)
}

#[test]
fn a_request_head_that_trickles_in_is_cut_off() {
    let s = server(Duration::from_millis(600), 64);
    let mut c = TcpStream::connect(s.addr).unwrap();
    c.write_all(b"GET /healthz HTTP/1.1\r\n").unwrap();
    // A header line every 200 ms would go on for ever; the server stops it.
    let start = Instant::now();
    let mut cut = false;
    for i in 0..40 {
        std::thread::sleep(Duration::from_millis(200));
        if write!(c, "x-slow-{i}: 1\r\n").is_err() {
            cut = true;
            break;
        }
        if closed_within(&mut c, Duration::from_millis(1)).is_some() {
            cut = true;
            break;
        }
    }
    assert!(
        cut,
        "a trickling head kept its connection for {:?}",
        start.elapsed()
    );
    assert!(
        start.elapsed() < Duration::from_secs(4),
        "{:?}",
        start.elapsed()
    );
}

#[test]
fn an_idle_kept_alive_connection_is_closed() {
    let s = server(Duration::from_millis(600), 64);
    let mut c = TcpStream::connect(s.addr).unwrap();
    let status = get(&mut c, s.addr, "/healthz").expect("an answer");
    assert!(status.contains(" 200 "), "{status}");
    // Kept alive, then nothing: closed after the header read timeout.
    let closed = closed_within(&mut c, Duration::from_secs(5)).expect("closed");
    assert!(
        closed >= Duration::from_millis(300),
        "closed too soon: {closed:?}"
    );
}

#[test]
fn past_max_connections_new_ones_wait_and_open_ones_are_served() {
    let s = server(Duration::from_secs(10), 3);
    let mut open: Vec<TcpStream> = (0..3)
        .map(|_| TcpStream::connect(s.addr).unwrap())
        .collect();
    for c in &mut open {
        assert!(
            get(c, s.addr, "/healthz")
                .expect("served")
                .contains(" 200 ")
        );
    }
    // A fourth connects (the kernel's backlog) but is not served while three are open.
    let mut late = TcpStream::connect(s.addr).unwrap();
    late.set_read_timeout(Some(Duration::from_millis(800)))
        .unwrap();
    write!(late, "GET /healthz HTTP/1.1\r\nHost: {}\r\n\r\n", s.addr).unwrap();
    let mut buf = [0u8; 256];
    assert!(
        matches!(late.read(&mut buf), Err(_)),
        "a connection past the limit was served"
    );
    // The open ones are unharmed.
    assert!(
        get(&mut open[0], s.addr, "/healthz")
            .expect("still served")
            .contains(" 200 ")
    );
    // One closes: the waiting one is served.
    drop(open.pop());
    late.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let n = late
        .read(&mut buf)
        .expect("served once a connection closed");
    assert!(String::from_utf8_lossy(&buf[..n]).starts_with("HTTP/1.1 200"));
}

/// This process's limit of open files (Linux), to size the connection flood to it.
fn open_files_limit() -> usize {
    std::fs::read_to_string("/proc/self/limits")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("Max open files"))
                .and_then(|l| l.split_whitespace().nth(3).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(1024)
}

/// The peak resident memory of process `pid` (kB), from /proc.
fn peak_rss_kb(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|t| {
            t.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.split_whitespace().next().and_then(|n| n.parse().ok()))
        })
        .unwrap_or(0)
}

/// One `/healthz` on a fresh connection: its latency, `None` when unanswered in 3 s.
fn healthz(addr: SocketAddr) -> Option<Duration> {
    let start = Instant::now();
    let r = crate::util::http_within(addr, "GET", "/healthz", Duration::from_secs(3))?;
    (r.status == 200).then(|| start.elapsed())
}

#[test]
fn a_slowloris_flood_is_closed_and_the_probes_stay_answered() {
    // 2,000 connections as the issue measured, fewer where this process may not open
    // that many files (the server and the test each hold one per connection).
    let flood = 2000.min(open_files_limit().saturating_sub(200) / 2);
    let addr = crate::util::free_addr();
    let server = crate::util::Killed(
        std::process::Command::new(env!("CARGO_BIN_EXE_graspd"))
            .args(["serve", "--addr", &addr.to_string()])
            .args(["--header-read-timeout-ms", "1500"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap(),
    );
    let start = Instant::now();
    while healthz(addr).is_none() {
        assert!(start.elapsed() < Duration::from_secs(20), "never answered");
        std::thread::sleep(Duration::from_millis(20));
    }
    let mut slow: Vec<TcpStream> = (0..flood)
        .map(|_| {
            let mut c = TcpStream::connect(addr).unwrap();
            c.write_all(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
                .unwrap();
            c
        })
        .collect();
    // A header line every 250 ms from every connection, a probe each round.
    let mut latencies = Vec::new();
    let flood_start = Instant::now();
    while flood_start.elapsed() < Duration::from_secs(3) {
        for c in &mut slow {
            let _ = c.write_all(b"x-slow: 1\r\n");
        }
        latencies.push(healthz(addr).expect("/healthz answers during the flood"));
        std::thread::sleep(Duration::from_millis(250));
    }
    // Every trickling connection has been cut off by now (1.5 s without a whole head).
    let open = slow
        .iter_mut()
        .map(|c| closed_within(c, Duration::from_millis(200)))
        .filter(Option::is_none)
        .count();
    assert_eq!(
        open, 0,
        "{open} of {flood} trickling connections still open"
    );
    latencies.sort();
    let p99 = latencies[(latencies.len() * 99 / 100).min(latencies.len() - 1)];
    let rss_mb = peak_rss_kb(server.0.id()) as f64 / 1024.0;
    eprintln!(
        "slowloris: {flood} connections, {} probes, /healthz max {:?} p99 {p99:?}, peak RSS {rss_mb:.1} MB",
        latencies.len(),
        latencies.last().unwrap()
    );
    // Memory stays bounded: the flood costs a few kB a connection.
    assert!(rss_mb < 256.0, "peak RSS {rss_mb:.1} MB");
}
