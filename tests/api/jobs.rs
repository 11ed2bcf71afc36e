//! Batch jobs over HTTP (`/v1/jobs`): a job's results are the single calls' answers
//! byte for byte (but `elapsed_ms`), a bad item fails alone, the same job submitted
//! again answers from the store, a job resumes in a new process on the same data
//! directory without computing a finished item twice, cancel stops it, and the limits
//! answer 413 and 429.

use crate::util::{self, Resp, oneshot};
use graspd::api::AppState;
use graspd::service::{Config, Limits};
use serde_json::{Value, json};
use std::time::{Duration, Instant};

fn state_on(dir: &std::path::Path, limits: Limits) -> AppState {
    util::ready_state(Config {
        data_dir: Some(dir.to_path_buf()),
        limits,
        ..Config::default()
    })
}

async fn post(state: &AppState, path: &str, body: &Value) -> Resp {
    oneshot(
        state,
        "POST",
        path,
        &[("content-type", "application/json")],
        body.to_string().into_bytes(),
    )
    .await
}

async fn get(state: &AppState, path: &str) -> Resp {
    oneshot(state, "GET", path, &[], vec![]).await
}

/// Polls the job until it is no longer queued or running.
async fn wait(state: &AppState, id: &str) -> Value {
    let start = Instant::now();
    loop {
        let view = get(state, &format!("/v1/jobs/{id}")).await.json();
        if !matches!(view["status"].as_str(), Some("queued" | "running")) {
            return view;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "job stuck: {view}"
        );
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

/// The response without the one field that differs between runs.
fn steady(mut v: Value) -> Value {
    if let Some(stats) = v.get_mut("stats").and_then(Value::as_object_mut) {
        stats.remove("elapsed_ms");
    }
    v
}

fn lines(resp: &Resp) -> Vec<Value> {
    assert_eq!(resp.header("content-type"), Some("application/x-ndjson"));
    resp.text()
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON document a line"))
        .collect()
}

fn cross(candidates: u64) -> Value {
    json!({
        "objects": ["builtin:can", "builtin:nope", "builtin:box"],
        "hands": ["builtin:robotiq-2f-85", {"fingers": 3, "mu": 0.6}],
        "loads": [{"mass": 0.2}, {"mass": 0.4}],
        "search": {"candidates": candidates, "seed": 7, "top_k": 2}
    })
}

#[tokio::test]
async fn a_jobs_results_are_the_single_calls_and_a_bad_item_fails_alone() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path(), Limits::default());
    let r = post(&state, "/v1/jobs", &cross(300)).await;
    assert_eq!(r.status, 202, "{}", r.text());
    let created = r.json();
    let id = created["id"].as_str().unwrap().to_owned();
    assert_eq!(
        r.header("location"),
        Some(format!("/v1/jobs/{id}").as_str())
    );
    assert_eq!(created["total"], 12);
    let view = wait(&state, &id).await;
    assert_eq!(
        (
            view["status"].as_str(),
            view["done"].as_u64(),
            view["failed"].as_u64()
        ),
        (Some("done"), Some(12), Some(4)),
        "{view}"
    );
    let results = lines(&get(&state, &format!("/v1/jobs/{id}/results")).await);
    assert_eq!(results.len(), 12);
    for (i, line) in results.iter().enumerate() {
        assert_eq!(line["index"], i);
        let single = post(&state, "/v1/search", &line["request"]).await;
        if line["status"] == "ok" {
            assert_eq!(single.status, 200);
            assert_eq!(
                steady(line["response"].clone()),
                steady(single.json()),
                "item {i}"
            );
        } else {
            // builtin:nope: the single call's problem, at the same pointer.
            assert_eq!(line["request"]["object"], "builtin:nope");
            assert_eq!(line["problem"], single.json(), "item {i}");
            assert_eq!(line["problem"]["status"], 404);
        }
    }
    // Object-major order: can × (robotiq, 3 fingers) × 2 loads, then nope, then box.
    assert_eq!(results[4]["request"]["object"], "builtin:nope");
    assert_eq!(results[1]["request"]["load"]["mass"], 0.4);
    let summary = &view["summary"]["rows"];
    assert_eq!(summary.as_array().unwrap().len(), 6);
    assert_eq!(summary[2]["object"], "builtin:nope");
    assert_eq!(summary[2]["failures"]["not-found"], 2);

    // The same job again is the same job, answered from the store.
    let again = post(&state, "/v1/jobs", &cross(300)).await;
    assert_eq!(
        (again.status, again.json()["id"].as_str()),
        (200, Some(id.as_str()))
    );
    assert_eq!(again.json()["status"], "done");
    let list = get(&state, "/v1/jobs").await.json();
    assert_eq!(list["jobs"].as_array().unwrap().len(), 1);
    let metrics = get(&state, "/metrics").await.text();
    assert!(
        metrics.contains("graspd_job_items_computed_total 12"),
        "{metrics}"
    );
}

#[tokio::test]
async fn a_job_resumes_on_the_same_data_directory_without_computing_twice() {
    let dir = tempfile::tempdir().unwrap();
    let one_worker = Limits {
        job_cpu_share: 0.01,
        ..Limits::default()
    };
    let job = cross(2000);
    let (id, before) = {
        let state = state_on(dir.path(), one_worker.clone());
        let id = post(&state, "/v1/jobs", &job).await.json()["id"]
            .as_str()
            .unwrap()
            .to_owned();
        let start = Instant::now();
        loop {
            let v = get(&state, &format!("/v1/jobs/{id}")).await.json();
            if v["done"].as_u64().unwrap() >= 3 {
                break;
            }
            assert!(start.elapsed() < Duration::from_secs(60), "{v}");
            tokio::time::sleep(Duration::from_millis(5)).await;
        }
        let before = get(&state, "/metrics").await.text();
        (id, before)
    };
    let computed = |m: &str| -> u64 {
        m.lines()
            .find_map(|l| l.strip_prefix("graspd_job_items_computed_total "))
            .and_then(|v| v.parse().ok())
            .unwrap()
    };
    assert!(computed(&before) >= 3);
    // The first state's workers finish the item they hold and stop.
    std::thread::sleep(Duration::from_millis(300));
    let stored = std::fs::read_dir(dir.path().join("results"))
        .unwrap()
        .count() as u64;
    let state = state_on(dir.path(), one_worker);
    let view = wait(&state, &id).await;
    assert_eq!(
        (view["status"].as_str(), view["done"].as_u64()),
        (Some("done"), Some(12))
    );
    let after = get(&state, "/metrics").await.text();
    assert_eq!(
        computed(&after),
        12 - stored,
        "finished items are not computed again"
    );
    let results = lines(&get(&state, &format!("/v1/jobs/{id}/results")).await);
    let indices: Vec<u64> = results
        .iter()
        .map(|l| l["index"].as_u64().unwrap())
        .collect();
    assert_eq!(indices, (0..12).collect::<Vec<_>>());
}

#[tokio::test]
async fn cancel_stops_a_job_and_the_limits_refuse_what_is_over_them() {
    let dir = tempfile::tempdir().unwrap();
    let limits = Limits {
        job_items: 20,
        jobs_active: 1,
        job_cpu_share: 0.01,
        ..Limits::default()
    };
    let state = state_on(dir.path(), limits);
    let big = json!({"objects": ["builtin:mug"], "hands": ["builtin:robotiq-2f-85"],
        "loads": (0..20).map(|k| json!({"mass": 0.1 + 0.01 * k as f64})).collect::<Vec<_>>(),
        "search": {"candidates": 5000}});
    let id = post(&state, "/v1/jobs", &big).await.json()["id"]
        .as_str()
        .unwrap()
        .to_owned();

    let over = json!({"objects": ["builtin:can"], "loads": (0..21).map(|_| json!({})).collect::<Vec<_>>()});
    let r = post(&state, "/v1/jobs", &over).await;
    assert_eq!(
        (r.status, r.json_type().as_str()),
        (413, "urn:graspd:problem:too-large")
    );
    let second = json!({"objects": ["builtin:can"]});
    let r = post(&state, "/v1/jobs", &second).await;
    assert_eq!(
        (r.status, r.json_type().as_str()),
        (429, "urn:graspd:problem:busy")
    );

    let r = oneshot(&state, "DELETE", &format!("/v1/jobs/{id}"), &[], vec![]).await;
    assert_eq!(r.json()["status"], "cancelled");
    let view = wait(&state, &id).await;
    assert_eq!(view["status"], "cancelled");
    assert!(view["done"].as_u64().unwrap() < 20, "{view}");
    // The stream ends with the finished items; the queue takes a job again.
    let results = lines(&get(&state, &format!("/v1/jobs/{id}/results")).await);
    assert!(results.len() < 20);
    assert_eq!(post(&state, "/v1/jobs", &second).await.status, 202);
    let metrics = get(&state, "/metrics").await.text();
    for line in [
        "graspd_jobs_rejected_items_total 1",
        "graspd_jobs_rejected_queue_total 1",
        "graspd_jobs_active_limit 1",
        "graspd_job_items_limit 20",
        "graspd_job_workers 1",
    ] {
        assert!(metrics.contains(line), "{line} in {metrics}");
    }
    let missing = get(&state, "/v1/jobs/0123456789abcdef0123456789abcdef").await;
    assert_eq!(missing.status, 404);
}

#[tokio::test]
async fn events_report_progress_then_end() {
    let dir = tempfile::tempdir().unwrap();
    let state = state_on(dir.path(), Limits::default());
    let job = json!({"items": [
        {"search": {"object": "builtin:can", "search": {"candidates": 200}}},
        {"evaluate": serde_json::from_str::<Value>(util::EXAMPLE_A).unwrap()}
    ]});
    let id = post(&state, "/v1/jobs", &job).await.json()["id"]
        .as_str()
        .unwrap()
        .to_owned();
    let events = get(&state, &format!("/v1/jobs/{id}/events")).await;
    assert_eq!(events.header("content-type"), Some("text/event-stream"));
    let text = events.text();
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.strip_prefix("event: "))
        .collect();
    assert_eq!(names.last(), Some(&"end"), "{text}");
    let last = text
        .lines()
        .filter_map(|l| l.strip_prefix("data: "))
        .last()
        .unwrap();
    let view: Value = serde_json::from_str(last).unwrap();
    assert_eq!(
        (view["status"].as_str(), view["done"].as_u64()),
        (Some("done"), Some(2))
    );
    let results = lines(&get(&state, &format!("/v1/jobs/{id}/results")).await);
    assert_eq!(
        results[1]["response"]["status"], "ok",
        "the evaluation of Example (a)"
    );
}
