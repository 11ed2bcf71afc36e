//! Cost before work, and work that stops when nobody waits for it (issue 25), on the
//! real binary: a request estimated over `--max-request-cost` is refused with 422 before
//! it runs, naming the product and the field to lower; a search whose client hangs up
//! stops and frees its CPU slot.

use crate::util::{Killed, metric, post_json};
use serde_json::{Value, json};
use std::io::Write;
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

/// `graspd serve` on a free port with `args`, once it is ready.
fn serve(args: &[&str]) -> (Killed, SocketAddr) {
    crate::util::serve_ready(env!("CARGO_BIN_EXE_graspd"), args)
}

/// A robust ε search on the can: with 63 cone edges and 10,000 samples, about 3 s on two
/// cores (BENCHMARKS.md, "Request cost").
fn robust_can(cone_edges: u32, samples: u32) -> Value {
    json!({
        "object": "builtin:can",
        "load": {"gravity": [0, 0, -9.81], "mass": 0.3},
        "quality": {"robust": {"samples": samples}, "cone_edges": cone_edges}
    })
}

#[test]
fn a_request_over_the_cost_limit_is_refused_before_it_runs_naming_what_to_lower() {
    let (_server, addr) = serve(&[]);
    let start = Instant::now();
    let mut costly = robust_can(63, 10_000);
    costly["search"] = json!({"top_k": 100});
    let r = post_json(addr, "/v1/search", &costly);
    let took = start.elapsed();
    eprintln!("the 63-edge robust search refused in {took:?}");
    assert_eq!(r.status, 422, "{}", r.text());
    let p = r.json();
    assert_eq!(p["type"], "urn:graspd:problem:too-costly");
    assert_eq!(p["pointer"], "/quality/robust/samples");
    let detail = p["detail"].as_str().unwrap();
    for part in [
        "--max-request-cost of 2.00e7",
        "10000 robust samples",
        "63 cone edges",
        "Lower quality.robust.samples, quality.cone_edges, search.top_k",
    ] {
        assert!(detail.contains(part), "{part:?} not in {detail}");
    }
    // Ran, it takes seconds; refused, it never reaches a CPU slot.
    assert!(took < Duration::from_millis(100), "refused after {took:?}");
    assert_eq!(metric(addr, "graspd_requests_too_costly_total"), 1.0);
    assert_eq!(metric(addr, "graspd_candidates_evaluated_total"), 0.0);

    // The same check guards the pose check and the contact-set evaluation (whose largest
    // requests, tens of thousands of hulls of a few tens of microseconds, a lower limit
    // shows).
    let (_low, low) = serve(&["--max-request-cost", "1e5"]);
    let contacts: Vec<Value> = (0..4)
        .map(|i| {
            let a = std::f64::consts::FRAC_PI_2 * i as f64;
            json!({"position": [0.03 * a.cos(), 0.03 * a.sin(), 0.0], "mu": 0.5})
        })
        .collect();
    let evaluate = json!({
        "object": "builtin:can", "contacts": contacts,
        "load": {"force": [0, 0, 10], "point": [0, 0, 0]},
        "quality": {"cone_edges": 64, "robust": {"samples": 10000}}
    });
    let r = post_json(low, "/v1/evaluate", &evaluate);
    assert_eq!(r.status, 422, "{}", r.text());
    assert_eq!(r.json()["type"], "urn:graspd:problem:too-costly");
    // 19 poses × 1000 samples is inside the pose check's own cap of 20,000 ε
    // evaluations; with 63 cone edges each is a large hull.
    let poses: Vec<Value> = (0..19)
        .map(|i| json!({"position": [0, 0, 0.2 + 0.001 * i as f64], "quaternion": [0, 0, 0, 1]}))
        .collect();
    let check = json!({
        "object": "builtin:can", "hand": "builtin:robotiq-2f-85", "poses": poses,
        "load": {"gravity": [0, 0, -9.81], "mass": 0.3},
        "quality": {"cone_edges": 63, "robust": {"samples": 1000}}
    });
    let r = post_json(low, "/v1/evaluate", &check);
    assert_eq!(r.status, 422, "{}", r.text());
    assert_eq!(r.json()["pointer"], "/quality/robust/samples");

    // A cheaper form of the same search is admitted and answered.
    let r = post_json(addr, "/v1/search", &robust_can(8, 20));
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(r.json()["grasps"].as_array().map(Vec::len), Some(10));
}

#[test]
fn a_search_whose_client_hangs_up_stops_and_frees_its_slot() {
    // One CPU slot: while the slot is held, a second search would wait.
    let (_server, addr) = serve(&["--cpu-jobs", "1", "--max-request-cost", "1e9"]);
    // Admitted under this limit (about 4.7e7 units), and seconds of work on two cores.
    let long = robust_can(63, 10_000).to_string();
    let mut client = TcpStream::connect(addr).unwrap();
    write!(
        client,
        "POST /v1/search HTTP/1.1\r\nHost: {addr}\r\ncontent-type: application/json\r\n\
         content-length: {}\r\n\r\n{long}",
        long.len()
    )
    .unwrap();
    let start = Instant::now();
    while metric(addr, "graspd_cpu_jobs_running") < 1.0 {
        assert!(
            start.elapsed() < Duration::from_secs(5),
            "the search never started"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    // A second in, the search is in its robust samples (97% of its 10 s), each a hull
    // of a few milliseconds with the flag read between them.
    std::thread::sleep(Duration::from_millis(1000));
    drop(client);
    let hung_up = Instant::now();
    let mut seen_gone = None;
    while metric(addr, "graspd_cpu_jobs_running") > 0.0 {
        if seen_gone.is_none() && metric(addr, "graspd_cpu_jobs_cancelled_total") > 0.0 {
            seen_gone = Some(hung_up.elapsed());
        }
        assert!(
            hung_up.elapsed() < Duration::from_secs(1),
            "the slot is still held {:?} after the client hung up",
            hung_up.elapsed()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let freed = hung_up.elapsed();
    eprintln!(
        "a hung-up search freed its slot {freed:?} after the client left \
         (the server saw it gone after {seen_gone:?})"
    );
    assert_eq!(metric(addr, "graspd_cpu_jobs_cancelled_total"), 1.0);
    // The next search finds the slot free: it is answered, not queued behind the
    // abandoned one (the queue wait is 2 s; the abandoned search had seconds to go).
    let r = post_json(addr, "/v1/search", &robust_can(8, 1));
    assert_eq!(r.status, 200, "{}", r.text());
    assert_eq!(metric(addr, "graspd_cpu_rejected_overloaded_total"), 0.0);
}

#[test]
fn a_search_past_the_request_timeout_stops_and_frees_its_slot() {
    let (_server, addr) = serve(&[
        "--cpu-jobs",
        "1",
        "--request-timeout-ms",
        "400",
        "--max-request-cost",
        "1e9",
    ]);
    let r = post_json(addr, "/v1/search", &robust_can(63, 10_000));
    assert_eq!(r.status, 503, "{}", r.text());
    assert_eq!(r.json()["type"], "urn:graspd:problem:timeout");
    let answered = Instant::now();
    while metric(addr, "graspd_cpu_jobs_running") > 0.0 {
        assert!(
            answered.elapsed() < Duration::from_secs(3),
            "the slot is still held {:?} after the timeout",
            answered.elapsed()
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    assert_eq!(metric(addr, "graspd_cpu_jobs_cancelled_total"), 1.0);
    let r = post_json(addr, "/v1/search", &robust_can(8, 1));
    assert_eq!(r.status, 200, "{}", r.text());
}
