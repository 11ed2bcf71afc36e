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
