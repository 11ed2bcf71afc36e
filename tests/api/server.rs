//! The real server on a free port, called over HTTP/1.1 with a raw TCP client:
//! probes, request ids, auth, body limits, media types, timeouts, the CPU gate,
//! metrics and graceful shutdown.

use crate::util;

use graspd::service::Config;
use std::io::Write;
use std::net::TcpStream;
use std::time::Duration;
use util::{TestServer, http, read_response};

fn server() -> TestServer {
    TestServer::start(Config::default())
}

#[test]
fn probes_answer_and_carry_a_request_id() {
    let s = server();
    let h = s.get("/healthz");
    assert_eq!(h.status, 200);
    assert_eq!(h.json()["status"], "ok");
    let r = s.get("/readyz");
    assert_eq!(r.status, 200);
    assert_eq!(r.json()["status"], "ready");
    let a = h.header("x-request-id").expect("request id").to_owned();
    let b = r.header("x-request-id").expect("request id").to_owned();
    assert_ne!(a, b, "each request gets its own id");
    // A client's id is kept, so it can be followed across services.
    let c = s.call("GET", "/healthz", &[("x-request-id", "planner-42")], b"");
    assert_eq!(c.header("x-request-id"), Some("planner-42"));
    // One that is not printable ASCII is replaced.
    let d = s.call("GET", "/healthz", &[("x-request-id", "a b")], b"");
    assert_ne!(d.header("x-request-id"), Some("a b"));
}

#[test]
fn openapi_is_served_as_yaml() {
    let s = server();
    let r = s.get("/openapi.yaml");
    assert_eq!(r.status, 200);
    assert_eq!(r.header("content-type"), Some("application/yaml"));
    assert_eq!(r.text(), graspd::api::health::OPENAPI_YAML);
}

#[test]
fn unknown_routes_and_methods_are_problems() {
    let s = server();
    let r = s.get("/v2/nothing");
    assert_eq!(r.status, 404);
    assert_eq!(r.header("content-type"), Some("application/problem+json"));
    assert_eq!(r.json()["type"], "urn:graspd:problem:no-route");
    let r = s.call("DELETE", "/v1/evaluate", &[], b"");
    assert_eq!(r.status, 405);
    assert_eq!(r.json()["status"], 405);
}

#[test]
fn token_guards_every_route_but_the_probes_and_the_viewer() {
    let s = TestServer::start(Config {
        token: Some("correct horse".into()),
        ..Config::default()
    });
    assert_eq!(s.get("/healthz").status, 200);
    assert_eq!(s.get("/readyz").status, 200);
    // The viewer's static page and assets are public; its API calls are not.
    for path in ["/viewer", "/viewer/viewer.js", "/viewer/style.css"] {
        assert_eq!(s.get(path).status, 200, "{path}");
    }
    assert_eq!(s.get("/viewerx").status, 401);
    let none = s.get("/v1/objects");
    assert_eq!(none.status, 401);
    assert_eq!(none.header("www-authenticate"), Some("Bearer"));
    assert_eq!(none.json()["type"], "urn:graspd:problem:unauthorized");
    for bad in [
        "Bearer wrong",
        "Bearer correct hors",
        "Bearer correct horse!",
        "Basic Y29ycmVjdCBob3JzZQ==",
        "Bearer",
    ] {
        let r = s.call("GET", "/v1/objects", &[("authorization", bad)], b"");
        assert_eq!(r.status, 401, "{bad}");
    }
    let ok = s.call(
        "GET",
        "/v1/objects",
        &[("authorization", "Bearer correct horse")],
        b"",
    );
    assert_eq!(ok.status, 200, "{}", ok.text());
    // The scheme is case-insensitive (RFC 9110).
    let ok = s.call(
        "GET",
        "/metrics",
        &[("authorization", "bearer correct horse")],
        b"",
    );
    assert_eq!(ok.status, 200);
    // The token is checked before the body is looked at.
    let r = s.call(
        "POST",
        "/v1/evaluate",
        &[("content-type", "application/json")],
        b"{",
    );
    assert_eq!(r.status, 401);
}

#[test]
fn json_bodies_over_the_limit_are_413_declared_or_streamed() {
    let mut config = Config::default();
    config.limits.json_body_bytes = 1024;
    let s = TestServer::start(config);
    let body = format!("{{\"pad\": \"{}\"}}", "x".repeat(4000));
    let r = s.post_json("/v1/evaluate", &body);
    assert_eq!(r.status, 413);
    assert_eq!(r.json()["type"], "urn:graspd:problem:body-too-large");
    // Chunked, so the size is only known while reading.
    let chunk = format!("{:x}\r\n{body}\r\n0\r\n\r\n", body.len());
    let r = s.call(
        "POST",
        "/v1/search",
        &[
            ("content-type", "application/json"),
            ("transfer-encoding", "chunked"),
            ("content-length", ""),
        ],
        chunk.as_bytes(),
    );
    assert_eq!(r.status, 413, "{}", r.text());
    // A body under the limit reaches the parser.
    let r = s.post_json("/v1/evaluate", "{\"contacts\": ");
    assert_eq!(r.status, 400);
}

#[test]
fn uploads_have_their_own_limit() {
    let mut config = Config::default();
    config.limits.json_body_bytes = 1024;
    config.limits.upload_body_bytes = 4096;
    let s = TestServer::start(config);
    let big = vec![b'a'; 8000];
    let r = s.call(
        "POST",
        "/v1/objects?format=stl",
        &[("content-type", "application/octet-stream")],
        &big,
    );
    assert_eq!(r.status, 413);
    let mut part = b"--B\r\nContent-Disposition: form-data; name=\"robot.urdf\"\r\n\r\n".to_vec();
    part.extend_from_slice(&big);
    part.extend_from_slice(b"\r\n--B--\r\n");
    let r = s.call(
        "POST",
        "/v1/objects?format=urdf",
        &[("content-type", "multipart/form-data; boundary=B")],
        &part,
    );
    assert_eq!(r.status, 413, "{}", r.text());
}

#[test]
fn malformed_json_names_the_place() {
    let s = server();
    // A wrong type: the pointer names the field.
    let r = s.post_json(
        "/v1/evaluate",
        r#"{"contacts": "three", "load": {"force": [0, 0, 1]}}"#,
    );
    assert_eq!(r.status, 400);
    let p = r.json();
    assert_eq!(p["type"], "urn:graspd:problem:malformed");
    assert_eq!(p["pointer"], "/contacts");
    assert!(p["detail"].as_str().unwrap().contains("expected"), "{p}");
    // Not JSON at all: the detail says where it broke.
    let r = s.post_json("/v1/search", "{\"object\": builtin}");
    assert_eq!(r.status, 400);
    assert!(
        r.json()["detail"].as_str().unwrap().contains("line 1"),
        "{}",
        r.text()
    );
}

#[test]
fn wrong_media_types_are_415() {
    let s = server();
    for (path, ct) in [
        ("/v1/evaluate", "text/plain"),
        ("/v1/evaluate", "application/x-www-form-urlencoded"),
        ("/v1/search", "multipart/form-data; boundary=x"),
        ("/v1/objects?format=obj", "application/json"),
        (
            "/v1/objects?format=ply",
            "application/x-www-form-urlencoded",
        ),
        ("/v1/objects?format=urdf", "application/octet-stream"),
    ] {
        let r = s.call("POST", path, &[("content-type", ct)], b"{}");
        assert_eq!(r.status, 415, "{path} with {ct}: {}", r.text());
        assert_eq!(r.json()["type"], "urn:graspd:problem:media-type");
    }
    let r = s.call("POST", "/v1/evaluate", &[], b"{}");
    assert_eq!(r.status, 415, "no content-type at all");
}

#[test]
fn bundle_part_names_cannot_escape() {
    let s = server();
    for name in [
        "../evil.stl",
        "/etc/passwd",
        "meshes/../../x.stl",
        "..\\x.stl",
        "C:/x.stl",
        "a//b.stl",
    ] {
        let body = format!(
            "--B\r\nContent-Disposition: form-data; name=\"robot.urdf\"\r\n\r\n<robot name=\"r\"/>\r\n\
             --B\r\nContent-Disposition: form-data; name=\"{name}\"\r\n\r\nsolid x\r\n--B--\r\n"
        );
        let r = s.call(
            "POST",
            "/v1/objects?format=urdf",
            &[("content-type", "multipart/form-data; boundary=B")],
            body.as_bytes(),
        );
        assert_eq!(r.status, 422, "{name}: {}", r.text());
        let p = r.json();
        assert_eq!(p["pointer"], "/parts/1", "{p}");
        assert_eq!(p["type"], "urn:graspd:problem:invalid");
    }
}

#[test]
fn slow_requests_time_out_with_503() {
    let mut config = Config::default();
    config.limits.request_timeout = Duration::from_millis(300);
    let s = TestServer::start(config);
    let mut conn = TcpStream::connect(s.addr).unwrap();
    conn.set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    // Declares 100 bytes, sends 10, then stalls.
    write!(conn, "POST /v1/evaluate HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100\r\nConnection: close\r\n\r\n{{\"contacts").unwrap();
    let r = read_response(&mut conn);
    assert_eq!(r.status, 503);
    assert_eq!(r.header("retry-after"), Some("1"));
    assert_eq!(r.json()["type"], "urn:graspd:problem:timeout");
    let m = s.get("/metrics").text();
    assert!(m.contains("graspd_request_timeouts_total 1"), "{m}");
}

#[test]
fn healthz_answers_while_the_cpu_gate_is_full_and_excess_work_is_refused() {
    let mut config = Config::default();
    config.limits.cpu_jobs = 2;
    config.limits.cpu_queue = 1;
    // Long enough that the waiter is surely still queued when the fourth arrives,
    // however slow the machine.
    config.limits.queue_wait = Duration::from_secs(2);
    let s = TestServer::start(config);
    let gate = s.state.cpu.clone();
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .unwrap();
    let (release_tx, release_rx) = std::sync::mpsc::channel::<()>();
    let release_rx = std::sync::Arc::new(std::sync::Mutex::new(release_rx));
    // Two long jobs take both slots (they block until released).
    let mut running = Vec::new();
    for _ in 0..2 {
        let g = gate.clone();
        let rx = release_rx.clone();
        running.push(rt.spawn(async move {
            g.run(move || {
                let _ = rx.lock().unwrap().recv_timeout(Duration::from_secs(20));
            })
            .await
        }));
    }
    while gate.running() < 2 {
        std::thread::sleep(Duration::from_millis(5));
    }
    // The probe does not need a slot.
    let h = s.get("/healthz");
    assert_eq!(h.status, 200);
    assert_eq!(
        gate.running(),
        2,
        "both jobs were still running when /healthz answered"
    );
    // A third waits (queue of 1) and gives up after the queue wait: 503.
    let g = gate.clone();
    let waiter = rt.spawn(async move { g.run(|| ()).await });
    while gate.waiting() < 1 {
        std::thread::sleep(Duration::from_millis(5));
    }
    // A fourth finds the queue full: 429.
    let busy = rt.block_on(gate.run(|| ()));
    assert!(
        matches!(busy, Err(graspd::api::ApiError::Busy { .. })),
        "{busy:?}"
    );
    let waited = rt.block_on(waiter).unwrap();
    assert!(
        matches!(waited, Err(graspd::api::ApiError::Overloaded { .. })),
        "{waited:?}"
    );
    let m = s.get("/metrics").text();
    assert!(m.contains("graspd_cpu_jobs_running 2"), "{m}");
    assert!(m.contains("graspd_cpu_rejected_busy_total 1"), "{m}");
    assert!(m.contains("graspd_cpu_rejected_overloaded_total 1"), "{m}");
    drop(release_tx);
    for j in running {
        assert!(rt.block_on(j).unwrap().is_ok());
    }
    assert_eq!(gate.running(), 0);
    // With the slots free, work runs again, and a panic in it is an error, not a crash.
    assert_eq!(rt.block_on(gate.run(|| 6 * 7)).unwrap(), 42);
    let panicked = rt.block_on(gate.run(|| -> u8 { panic!("boom") }));
    assert!(matches!(panicked, Err(graspd::api::ApiError::Internal(ref m)) if m.contains("boom")));
    assert_eq!(gate.running(), 0);
}

#[test]
fn busy_and_overloaded_answers_carry_retry_after() {
    use axum::response::IntoResponse;
    for (e, status) in [
        (graspd::api::ApiError::Busy { retry_after: 1 }, 429),
        (
            graspd::api::ApiError::Overloaded {
                waited: Duration::from_secs(2),
                retry_after: 2,
            },
            503,
        ),
    ] {
        let r = e.into_response();
        assert_eq!(r.status().as_u16(), status);
        assert!(r.headers().get("retry-after").is_some());
        assert_eq!(r.headers()["content-type"], "application/problem+json");
    }
}

#[test]
fn metrics_count_requests_by_route_and_status() {
    let s = server();
    for _ in 0..3 {
        assert_eq!(s.get("/healthz").status, 200);
    }
    assert_eq!(s.get("/v1/objects/nope").status, 404);
    assert_eq!(s.get("/random/path").status, 404);
    let m = s.get("/metrics");
    assert_eq!(
        m.header("content-type"),
        Some("text/plain; version=0.0.4; charset=utf-8")
    );
    let m = m.text();
    assert!(
        m.contains(r#"graspd_http_requests_total{route="/healthz",method="GET",status="200"} 3"#),
        "{m}"
    );
    assert!(
        m.contains(
            r#"graspd_http_requests_total{route="/v1/objects/{id}",method="GET",status="404"} 1"#
        ),
        "{m}"
    );
    assert!(
        m.contains(r#"graspd_http_requests_total{route="unmatched",method="GET",status="404"} 1"#),
        "{m}"
    );
    assert!(
        m.contains(
            r#"graspd_http_request_duration_seconds_count{route="/healthz",method="GET"} 3"#
        ),
        "{m}"
    );
    assert!(m.contains(
        r#"graspd_http_request_duration_seconds_bucket{route="/healthz",method="GET",le="+Inf"} 3"#
    ));
    for name in [
        "graspd_candidates_evaluated_total",
        "graspd_objects_stored",
        "graspd_object_store_bytes",
        "graspd_uptime_seconds",
    ] {
        assert!(m.contains(&format!("# TYPE {name} ")), "{name} missing");
    }
    // Every sample line is `name{labels} value` with a finite value.
    for line in m.lines().filter(|l| !l.starts_with('#')) {
        let v: f64 = line
            .rsplit(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap_or_else(|_| panic!("{line}"));
        assert!(v.is_finite(), "{line}");
    }
}

#[test]
fn shutdown_finishes_in_flight_requests_and_refuses_new_ones() {
    let mut s = server();
    let addr = s.addr;
    let mut conn = TcpStream::connect(addr).unwrap();
    conn.set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    let body = b"[\"in flight\"]";
    write!(conn, "POST /v1/evaluate HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n", body.len()).unwrap();
    conn.write_all(&body[..4]).unwrap();
    std::thread::sleep(Duration::from_millis(100));
    s.signal_shutdown();
    // Readiness drops as soon as shutdown begins.
    let t = std::time::Instant::now();
    while s.state.is_ready() && t.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(!s.state.is_ready());
    conn.write_all(&body[4..]).unwrap();
    let r = read_response(&mut conn);
    assert_eq!(
        r.status,
        400,
        "the in-flight request was answered: {}",
        r.text()
    );
    s.stop();
    assert!(
        TcpStream::connect(addr).is_err(),
        "no new connections after shutdown"
    );
    let _ = http; // keep the helper referenced for this file
}
