//! The `graspd` binary: `evaluate` / `search` exit codes and messages, and `serve`
//! started as a process, ready, then stopped by SIGTERM.

use crate::util;

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn graspd() -> Command {
    Command::new(env!("CARGO_BIN_EXE_graspd"))
}

/// Runs `graspd <args>` with `stdin`, returning (status, stdout, stderr).
fn run(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = graspd()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn graspd");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn bad_input_exits_2_with_a_message_and_nothing_on_stdout() {
    for cmd in ["evaluate", "search"] {
        for input in ["", "{", "[1, 2]", "{\"contacts\": [}", "\u{0}\u{1}binary"] {
            let (code, out, err) = run(&[cmd, "-"], input);
            assert_eq!(code, 2, "{cmd} {input:?}: {err}");
            assert!(out.is_empty(), "{cmd} {input:?} printed {out:?}");
            assert!(err.starts_with("graspd: "), "{err}");
            assert_eq!(err.lines().count(), 1, "one line: {err}");
        }
    }
}

#[test]
fn unreadable_file_exits_2_naming_it() {
    let (code, out, err) = run(&["evaluate", "/no/such/request.json"], "");
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.contains("/no/such/request.json"), "{err}");
}

#[test]
fn search_over_the_candidate_limit_names_the_field() {
    let (code, out, err) = run(
        &["search", "-"],
        r#"{"object": "builtin:box", "search": {"candidates": 99999999999}}"#,
    );
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.starts_with("graspd: /search/candidates: "), "{err}");
}

#[test]
fn serve_flags_are_documented() {
    let out = graspd().args(["serve", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--addr",
        "--data-dir",
        "--json-logs",
        "--token",
        "--max-json-bytes",
        "--max-upload-bytes",
        "--max-triangles",
        "--max-candidates",
        "--request-timeout-ms",
        "--cpu-jobs",
        "GRASPD_TOKEN",
    ] {
        assert!(help.contains(flag), "{flag} missing from serve --help");
    }
    let bad = graspd()
        .args(["serve", "--cpu-jobs", "0"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--cpu-jobs"));
}

/// A port that was free a moment ago.
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn serve_starts_ready_and_stops_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let port = free_port();
    let addr = format!("127.0.0.1:{port}");
    let mut child = graspd()
        .args(["serve", "--addr", &addr, "--json-logs", "--data-dir"])
        .arg(dir.path().join("store"))
        .env("GRASPD_TOKEN", "t0ken")
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let sock: std::net::SocketAddr = addr.parse().unwrap();
    let start = Instant::now();
    let ready = loop {
        if let Ok(s) = std::net::TcpStream::connect(sock) {
            drop(s);
            let r = util::http(sock, "GET", "/readyz", &[], b"");
            if r.status == 200 {
                break r;
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "never became ready"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    assert_eq!(ready.json()["status"], "ready");
    assert!(dir.path().join("store").is_dir(), "data dir created");
    // The token came from GRASPD_TOKEN.
    assert_eq!(util::http(sock, "GET", "/v1/objects", &[], b"").status, 401);
    let ok = util::http(
        sock,
        "GET",
        "/v1/objects",
        &[("authorization", "Bearer t0ken")],
        b"",
    );
    assert_eq!(ok.status, 200);
    let status = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let code = child.wait().unwrap();
    assert!(code.success(), "graspd exited with {code:?}");
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    // JSON logs: every line is one JSON object; the requests were logged with ids.
    for line in err.lines() {
        let v: serde_json::Value =
            serde_json::from_str(line).unwrap_or_else(|_| panic!("not JSON: {line}"));
        assert!(v.get("level").is_some(), "{line}");
    }
    assert!(err.contains("\"id\":"), "request ids in the logs: {err}");
    assert!(err.contains("graspd stopped"), "{err}");
}
