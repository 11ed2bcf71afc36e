//! The helpers graspd's test binaries share (each says `use graspd_test_util as util;`):
//! a real server on a free port (in its own runtime thread), a tiny raw HTTP/1.1 client
//! over `std::net::TcpStream`, Router `oneshot` calls, the openapi.yaml response
//! validator ([`contract`]), and the objects, hands, contacts and physics checks of the
//! domain tests ([`force`], [`hand`], [`object`], [`quality`], [`search`]).

pub mod camera;
pub mod contract;
pub mod force;
pub mod hand;
pub mod object;
pub mod qhull;
pub mod quality;
pub mod search;

use graspd::api::AppState;
use graspd::service::Config;
use serde_json::Value;
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

/// A `multipart/form-data` body, one part per `(name, bytes)` (sent with [`MULTIPART`]).
pub fn multipart(parts: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = Vec::new();
    for (name, bytes) in parts {
        out.extend_from_slice(
            format!(
                "--BOUNDARY\r\nContent-Disposition: form-data; name=\"{name}\"; filename=\"{name}\"\r\n\r\n"
            )
            .as_bytes(),
        );
        out.extend_from_slice(bytes);
        out.extend_from_slice(b"\r\n");
    }
    out.extend_from_slice(b"--BOUNDARY--\r\n");
    out
}

/// The content type of a [`multipart`] body.
pub const MULTIPART: &[(&str, &str)] =
    &[("content-type", "multipart/form-data; boundary=BOUNDARY")];

/// One HTTP response, read whole.
#[derive(Debug)]
pub struct Resp {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Resp {
    /// The first header named `name` (case-insensitive).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
    /// The body as JSON (panics with the body when it is not JSON).
    pub fn json(&self) -> Value {
        serde_json::from_slice(&self.body)
            .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&self.body)))
    }
    /// The body as text.
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
}

/// A server running on 127.0.0.1 on a free port; stopped (gracefully) on drop.
pub struct TestServer {
    pub addr: SocketAddr,
    pub state: AppState,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl TestServer {
    /// Starts `config` (its `addr` is ignored) and waits until it listens.
    pub fn start(config: Config) -> TestServer {
        let state = AppState::new(config).expect("state");
        let (addr_tx, addr_rx) = std::sync::mpsc::channel();
        let (stop_tx, stop_rx) = tokio::sync::oneshot::channel::<()>();
        let st = state.clone();
        let thread = std::thread::spawn(move || {
            let rt = tokio::runtime::Builder::new_multi_thread()
                .worker_threads(2)
                .enable_all()
                .build()
                .expect("runtime");
            rt.block_on(async move {
                let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
                    .await
                    .expect("bind");
                addr_tx
                    .send(listener.local_addr().expect("addr"))
                    .expect("send addr");
                graspd::api::serve_on(listener, st, async move {
                    let _ = stop_rx.await;
                })
                .await
                .expect("serve");
            });
        });
        let addr = addr_rx
            .recv_timeout(Duration::from_secs(10))
            .expect("server did not start");
        TestServer {
            addr,
            state,
            stop: Some(stop_tx),
            thread: Some(thread),
        }
    }

    /// Signals a graceful shutdown (what SIGTERM does) without waiting.
    pub fn signal_shutdown(&mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
    }

    /// Signals shutdown and waits for the server to return.
    pub fn stop(mut self) {
        self.signal_shutdown();
        if let Some(t) = self.thread.take() {
            t.join().expect("server thread");
        }
    }

    /// Sends one request and reads the whole response.
    pub fn call(&self, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> Resp {
        http(self.addr, method, path, headers, body)
    }

    /// `GET path`.
    pub fn get(&self, path: &str) -> Resp {
        self.call("GET", path, &[], b"")
    }

    /// `POST path` with a JSON body.
    pub fn post_json(&self, path: &str, body: &str) -> Resp {
        self.call(
            "POST",
            path,
            &[("content-type", "application/json")],
            body.as_bytes(),
        )
    }
}

impl Drop for TestServer {
    fn drop(&mut self) {
        self.signal_shutdown();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Writes a request (`Connection: close`, `Content-Length` unless given) and
/// parses the response.
pub fn http(
    addr: SocketAddr,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> Resp {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30)))
        .expect("timeout");
    let mut req = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n");
    // An empty value only suppresses the automatic header (e.g. Content-Length
    // for a chunked body).
    for (k, v) in headers.iter().filter(|(_, v)| !v.is_empty()) {
        req.push_str(&format!("{k}: {v}\r\n"));
    }
    if !headers
        .iter()
        .any(|(k, _)| k.eq_ignore_ascii_case("content-length"))
    {
        req.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    req.push_str("\r\n");
    s.write_all(req.as_bytes()).expect("write head");
    // The server may answer (413, 401) before reading a large body and close.
    let _ = s.write_all(body);
    read_response(&mut s)
}

/// Reads one whole response (the server closes the connection after it).
pub fn read_response(s: &mut TcpStream) -> Resp {
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    parse_response(&raw)
}

/// Parses a raw HTTP/1.1 response with a `Content-Length` or chunked body.
pub fn parse_response(raw: &[u8]) -> Resp {
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("no header end in response");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let mut lines = head.split("\r\n");
    let status_line = lines.next().expect("status line");
    let status: u16 = status_line
        .split(' ')
        .nth(1)
        .expect("status")
        .parse()
        .expect("status code");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_owned(), v.trim().to_owned()))
        .collect();
    let rest = &raw[split + 4..];
    let chunked = headers.iter().any(|(k, v)| {
        k.eq_ignore_ascii_case("transfer-encoding") && v.eq_ignore_ascii_case("chunked")
    });
    let body = if chunked {
        dechunk(rest)
    } else {
        rest.to_vec()
    };
    let resp = Resp {
        status,
        headers,
        body,
    };
    record_problem(&resp);
    resp
}

/// Appends a problem+json body to `target/problems/<pid>.jsonl`, one a line, which
/// `tests/plain-words.sh` scans for Rust type names and parser jargon after the suites
/// (every answer a client reads is in plain words).
pub fn record_problem(resp: &Resp) {
    use std::io::Write as _;
    if !resp
        .header("content-type")
        .is_some_and(|t| t.starts_with("application/problem+json"))
    {
        return;
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target"));
    let dir = target.join("problems");
    let _ = std::fs::create_dir_all(&dir);
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.join(format!("{}.jsonl", std::process::id())));
    if let Ok(mut f) = file {
        let mut line: Vec<u8> = resp.body.iter().copied().filter(|b| *b != b'\n').collect();
        line.push(b'\n');
        let _ = f.write_all(&line);
    }
}

fn dechunk(mut rest: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    while let Some(eol) = rest.windows(2).position(|w| w == b"\r\n") {
        let size =
            usize::from_str_radix(String::from_utf8_lossy(&rest[..eol]).trim(), 16).unwrap_or(0);
        if size == 0 {
            break;
        }
        let start = eol + 2;
        out.extend_from_slice(&rest[start..(start + size).min(rest.len())]);
        rest = &rest[(start + size + 2).min(rest.len())..];
    }
    out
}

/// Sends one request through the router without a server (axum's `oneshot`).
pub async fn oneshot(
    state: &AppState,
    method: &str,
    path: &str,
    headers: &[(&str, &str)],
    body: Vec<u8>,
) -> Resp {
    use tower::ServiceExt;
    let mut req = axum::http::Request::builder().method(method).uri(path);
    for (k, v) in headers {
        req = req.header(*k, *v);
    }
    let req = req.body(axum::body::Body::from(body)).expect("request");
    let resp = graspd::api::app(state.clone())
        .oneshot(req)
        .await
        .expect("infallible");
    let status = resp.status().as_u16();
    let headers = resp
        .headers()
        .iter()
        .map(|(k, v)| (k.as_str().to_owned(), v.to_str().unwrap_or("").to_owned()))
        .collect();
    let body = axum::body::to_bytes(resp.into_body(), usize::MAX)
        .await
        .expect("body")
        .to_vec();
    let resp = Resp {
        status,
        headers,
        body,
    };
    record_problem(&resp);
    resp
}

/// A ready state with default limits and no data dir.
pub fn ready_state(config: Config) -> AppState {
    let state = AppState::new(config).expect("state");
    state.set_ready(true);
    state
}

/// The Example (a) request (docs/method.md, "Reproducing the printed examples"): the
/// exact regular hexagon of radius 25 mm, contacts at alternate corners (330°, 210°,
/// 90°, in that order) with radial outward normals, +10 N along z at the origin,
/// +1 N·m about z, mu = 0.25.
pub const EXAMPLE_A: &str = r#"{
  "contacts": [
    {"position": [0.021650635094610966, -0.0125, 0.0], "normal": [0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [-0.021650635094610966, -0.0125, 0.0], "normal": [-0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}
  ],
  "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}
}"#;

impl Resp {
    /// The `type` of a problem body, or `""` for any other body.
    pub fn json_type(&self) -> String {
        serde_json::from_slice::<Value>(&self.body)
            .ok()
            .and_then(|v| v.get("type").and_then(Value::as_str).map(str::to_owned))
            .unwrap_or_default()
    }
}

/// [`http`] without a body, or `None` while nothing answers at `addr`: nothing listens
/// yet, or a connection was taken and closed without an answer (a server binding or
/// stopping).
pub fn http_try(addr: SocketAddr, method: &str, path: &str) -> Option<Resp> {
    http_within(addr, method, path, Duration::from_secs(30))
}

/// [`http_try`] with `timeout` on the connect and on each read and write: `None` when
/// the server does not answer a whole response head in time.
pub fn http_within(addr: SocketAddr, method: &str, path: &str, timeout: Duration) -> Option<Resp> {
    let mut s = TcpStream::connect_timeout(&addr, timeout).ok()?;
    s.set_read_timeout(Some(timeout)).ok()?;
    s.set_write_timeout(Some(timeout)).ok()?;
    let req = format!("{method} {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n");
    s.write_all(req.as_bytes()).ok()?;
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    raw.windows(4)
        .any(|w| w == b"\r\n\r\n")
        .then(|| parse_response(&raw))
}

/// A loopback address whose port was free a moment ago.
pub fn free_addr() -> SocketAddr {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
}

/// A child process (a `graspd serve`), killed and reaped when dropped, so a failing test
/// leaves no server behind.
pub struct Killed(pub std::process::Child);

impl Drop for Killed {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `bin serve --addr <a free port> args…` (the test binary's `CARGO_BIN_EXE_graspd`),
/// output discarded, once `/readyz` answers 200 (at most 20 s).
pub fn serve_ready<S: AsRef<std::ffi::OsStr>>(bin: &str, args: &[S]) -> (Killed, SocketAddr) {
    use std::process::{Command, Stdio};
    let addr = free_addr();
    let server = Killed(
        Command::new(bin)
            .args(["serve", "--addr", &addr.to_string()])
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("the graspd binary starts"),
    );
    let start = std::time::Instant::now();
    while http_within(addr, "GET", "/readyz", Duration::from_secs(1))
        .is_none_or(|r| r.status != 200)
    {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "never became ready"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    (server, addr)
}

/// The value of the unlabelled metric `name` on the server's `/metrics`.
pub fn metric(addr: SocketAddr, name: &str) -> f64 {
    let text = http(addr, "GET", "/metrics", &[], b"").text();
    text.lines()
        .find_map(|l| l.strip_prefix(name)?.strip_prefix(' ')?.parse().ok())
        .unwrap_or_else(|| panic!("no metric {name}"))
}

/// `POST path` with `body` as JSON, on a fresh connection.
pub fn post_json(addr: SocketAddr, path: &str, body: &Value) -> Resp {
    http(
        addr,
        "POST",
        path,
        &[("content-type", "application/json")],
        body.to_string().as_bytes(),
    )
}

/// Every file under `dir`, recursively (a data directory's records, temp files).
pub fn files_under(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out
}
