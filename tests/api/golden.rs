//! A fixed set of evaluate, pose-check and search requests (JSON and GLB answers, and
//! some refusals) whose answers must not change byte for byte: a restructuring or a
//! speed-up that moves a single bit fails here. `tests/fixtures/golden/requests.json`
//! holds the requests, `hashes.json` the SHA-256 of each answer's status and body
//! (`stats.elapsed_ms`, the one field that differs between runs, set to 0 first).
//!
//! After a change of behaviour that is meant, rewrite the hashes with
//! `GRASPD_GOLDEN_WRITE=1 cargo test --release --test api golden` and say why in the
//! commit.

use super::util::{oneshot, ready_state};
use graspd::service::Config;
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/golden")
        .join(name)
}

/// `body` with the number after every `"elapsed_ms":` replaced by `0`.
fn without_elapsed(body: &[u8]) -> Vec<u8> {
    const KEY: &[u8] = b"\"elapsed_ms\":";
    let mut out = Vec::with_capacity(body.len());
    let mut i = 0;
    while i < body.len() {
        if body[i..].starts_with(KEY) {
            out.extend_from_slice(KEY);
            out.push(b'0');
            i += KEY.len();
            while i < body.len()
                && matches!(body[i], b'0'..=b'9' | b'.' | b'-' | b'e' | b'E' | b'+')
            {
                i += 1;
            }
        } else {
            out.push(body[i]);
            i += 1;
        }
    }
    out
}

fn digest(status: u16, body: &[u8]) -> String {
    let mut h = Sha256::new();
    h.update(status.to_string().as_bytes());
    h.update(b"\n");
    h.update(without_elapsed(body));
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn golden_answers_are_unchanged() {
    let requests: Vec<Value> =
        serde_json::from_slice(&std::fs::read(fixture("requests.json")).expect("requests.json"))
            .expect("requests.json is JSON");
    assert!(
        requests.len() >= 50,
        "the set has {} requests",
        requests.len()
    );
    let state = ready_state(Config::default());
    let mut got = BTreeMap::new();
    for r in &requests {
        let name = r["name"].as_str().expect("a name").to_owned();
        let route = r["route"].as_str().expect("a route");
        let mut headers = vec![("content-type", "application/json")];
        if let Some(accept) = r["accept"].as_str() {
            headers.push(("accept", accept));
        }
        let body = r["body"].to_string().into_bytes();
        let resp = oneshot(&state, "POST", route, &headers, body).await;
        let previous = got.insert(name.clone(), digest(resp.status, &resp.body));
        assert!(previous.is_none(), "two requests are named {name}");
    }
    let path = fixture("hashes.json");
    if std::env::var_os("GRASPD_GOLDEN_WRITE").is_some() {
        let text = serde_json::to_string_pretty(&got).expect("hashes serialise");
        std::fs::write(&path, text + "\n").expect("hashes.json written");
        return;
    }
    let want: BTreeMap<String, String> =
        serde_json::from_slice(&std::fs::read(&path).expect("hashes.json")).expect("JSON");
    let changed: Vec<&String> = got
        .iter()
        .filter(|(name, hash)| want.get(*name) != Some(hash))
        .map(|(name, _)| name)
        .collect();
    assert_eq!(
        want.len(),
        got.len(),
        "the set and its hashes differ in size"
    );
    assert!(
        changed.is_empty(),
        "answers changed for: {changed:?} (see this file's top comment)"
    );
}

#[test]
fn elapsed_is_blanked_and_nothing_else() {
    let body = br#"{"a":1.5,"stats":{"elapsed_ms":63.40000001,"x":2},"elapsed_ms":1e-3}"#;
    assert_eq!(
        without_elapsed(body),
        br#"{"a":1.5,"stats":{"elapsed_ms":0,"x":2},"elapsed_ms":0}"#.to_vec()
    );
    assert_ne!(digest(200, b"{}"), digest(400, b"{}"));
}
