//! A full disk (issue 25), on the real binary and a real file system: the data directory
//! is a small tmpfs, so the kernel itself answers ENOSPC. An upload that does not fit is
//! a 507 that leaves no half-written record; everything stored before stays readable,
//! across a restart too. A job whose result write fails retries it, and once space is
//! freed finishes with nothing lost.
//!
//! Mounting needs root, which the CI machine (and `tests/run-all.sh`'s package installs)
//! has.

use crate::util::{Killed, files_under, http, metric, post_json};
use serde_json::{Value, json};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// A tmpfs of `kib` KiB mounted on a fresh directory, unmounted on drop.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(tag: &str, kib: u32) -> Tmpfs {
        let dir = std::env::temp_dir().join(format!("graspd-full-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(&dir)
            .status()
            .is_ok_and(|s| s.success());
        assert!(
            ok,
            "the full-disk tests mount a tmpfs on {dir:?}: run them as root"
        );
        Tmpfs(dir)
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
        let _ = std::fs::remove_dir(&self.0);
    }
}

fn serve(data: &Path) -> (Killed, SocketAddr) {
    let args = [std::ffi::OsStr::new("--data-dir"), data.as_os_str()];
    crate::util::serve_ready(env!("CARGO_BIN_EXE_graspd"), &args)
}

/// Fills what is left of the file system under `dir` with one file.
fn fill(dir: &Path) -> PathBuf {
    use std::io::Write;
    let path = dir.join("filler");
    let mut f = std::fs::File::create(&path).unwrap();
    let block = vec![0u8; 4096];
    while f.write_all(&block).is_ok() {}
    path
}

/// `n` Robotiq searches on the mug, a few hundred milliseconds each.
fn mug_items(n: u64) -> Vec<Value> {
    (0..n)
        .map(|seed| {
            json!({"search": {"object": "builtin:mug", "hand": {"gripper": "builtin:robotiq-2f-85"},
                "load": {"mass": 0.2}, "search": {"candidates": 3000, "top_k": 3, "seed": seed}}})
        })
        .collect()
}

fn job(addr: SocketAddr, id: &str) -> Value {
    http(addr, "GET", &format!("/v1/jobs/{id}"), &[], b"").json()
}

/// The job's status once it is neither queued nor running.
fn finished(addr: SocketAddr, id: &str) -> Value {
    let start = Instant::now();
    loop {
        let s = job(addr, id);
        if s["status"] != "running" && s["status"] != "queued" {
            return s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "never finished: {s}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn an_upload_to_a_full_disk_is_a_507_and_everything_stored_before_stays() {
    let disk = Tmpfs::mount("upload", 1024);
    let data = disk.0.join("data");
    let (server, addr) = serve(&data);
    let can = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/can.obj")).unwrap();
    let mut stored = Vec::new();
    let mut refusal = None;
    for i in 0..400 {
        let r = http(
            addr,
            "POST",
            // Another crease angle is another object (a name would not be: it is metadata).
            &format!(
                "/v1/objects?format=obj&name=part-{i}&crease_angle_deg={}",
                1.0 + i as f64 * 0.4
            ),
            &[("content-type", "application/octet-stream")],
            &can,
        );
        match r.status {
            200 | 201 => stored.push(r.json()["id"].as_str().unwrap().to_owned()),
            _ => {
                refusal = Some(r);
                break;
            }
        }
    }
    let r = refusal.expect("1 MiB filled up within 400 uploads");
    eprintln!("the disk was full after {} uploads", stored.len());
    assert!(stored.len() >= 2, "{} uploads fit", stored.len());
    assert_eq!(r.status, 507, "{}", r.text());
    let p = r.json();
    assert_eq!(p["type"], "urn:graspd:problem:insufficient-storage");
    let detail = p["detail"].as_str().unwrap();
    assert!(detail.contains("nothing was stored"), "{detail}");
    assert!(
        !detail.contains(disk.0.to_str().unwrap()),
        "a server path in {detail}"
    );
    // No half-written record, no temp file left behind.
    let left: Vec<_> = files_under(&data)
        .into_iter()
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(".tmp-")
        })
        .collect();
    assert!(left.is_empty(), "temp files left: {left:?}");
    // A hand meets the same wall once the disk is quite full.
    let mut hand: Value =
        serde_json::from_str(include_str!("../../fuzz/seeds/hand/robotiq-2f-85.json")).unwrap();
    hand["name"] = json!("full");
    let filler = fill(&disk.0);
    let h = post_json(addr, "/v1/hands", &hand);
    assert_eq!(h.status, 507, "{}", h.text());
    // Everything stored before is listed and readable, and searchable.
    let check = |addr: SocketAddr| {
        let listed = http(addr, "GET", "/v1/objects", &[], b"").json();
        let ids: Vec<&str> = listed["objects"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|o| o["id"].as_str())
            .collect();
        for id in &stored {
            assert!(ids.contains(&id.as_str()), "{id} not listed: {ids:?}");
            let r = http(addr, "GET", &format!("/v1/objects/{id}"), &[], b"");
            assert_eq!(r.status, 200, "{id}: {}", r.text());
        }
        let body = json!({"object": stored[0], "load": {"mass": 0.2},
            "search": {"candidates": 500, "top_k": 2}});
        let r = post_json(addr, "/v1/search", &body);
        assert_eq!(r.status, 200, "{}", r.text());
    };
    check(addr);
    drop(server);
    // Restarted on the same (still full) directory: the same records.
    let (_server, addr) = serve(&data);
    check(addr);
    std::fs::remove_file(filler).unwrap();
}

#[test]
fn a_job_whose_result_write_fails_retries_it_and_loses_nothing() {
    let disk = Tmpfs::mount("job", 4096);
    let data = disk.0.join("data");
    let (_server, addr) = serve(&data);
    let items = mug_items(12);
    let r = post_json(addr, "/v1/jobs", &json!({ "items": items }));
    assert_eq!(r.status, 202, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_owned();
    // The disk fills while the job runs: its next result write fails and is retried.
    let filler = fill(&disk.0);
    let start = Instant::now();
    while metric(addr, "graspd_job_result_write_retries_total") < 1.0 {
        let status = job(addr, &id);
        assert!(
            status["status"] == "running" || status["status"] == "queued",
            "the job ended before the disk was full: {status}"
        );
        assert!(start.elapsed() < Duration::from_secs(60), "no retry");
        std::thread::sleep(Duration::from_millis(10));
    }
    // Space comes back before the retries run out: the job finishes, every item once.
    std::fs::remove_file(filler).unwrap();
    let status = finished(addr, &id);
    assert_eq!(status["status"], "done", "{status}");
    assert_eq!(status["done"], 12, "{status}");
    assert_eq!(status["failed"], 0, "{status}");
    let lines = http(addr, "GET", &format!("/v1/jobs/{id}/results"), &[], b"").text();
    let indices: Vec<u64> = lines
        .lines()
        .map(|l| {
            serde_json::from_str::<Value>(l).unwrap()["index"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(indices, (0..12).collect::<Vec<_>>());
    let retries = metric(addr, "graspd_job_result_write_retries_total");
    eprintln!("the job finished after {retries} result-write retries");
}

#[test]
fn a_job_whose_result_writes_keep_failing_fails_and_keeps_what_it_stored() {
    let disk = Tmpfs::mount("job-full", 4096);
    let data = disk.0.join("data");
    let (server, addr) = serve(&data);
    let manifest = json!({ "items": mug_items(12) });
    let submit = |addr| post_json(addr, "/v1/jobs", &manifest);
    let r = submit(addr);
    assert_eq!(r.status, 202, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_owned();
    // Let a few results land, then fill the disk for good.
    let start = Instant::now();
    while job(addr, &id)["done"].as_u64().unwrap() < 2 {
        assert!(start.elapsed() < Duration::from_secs(60), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let filler = fill(&disk.0);
    let status = finished(addr, &id);
    assert_eq!(status["status"], "failed", "{status}");
    let error = status["error"].as_str().unwrap();
    assert!(
        error.contains("could not be stored after 4 attempts"),
        "{error}"
    );
    assert!(error.contains("storage is full"), "{error}");
    assert!(
        !error.contains(disk.0.to_str().unwrap()),
        "a path in {error}"
    );
    assert!(metric(addr, "graspd_job_result_write_retries_total") >= 3.0);
    let kept = status["done"].as_u64().unwrap();
    assert!((2..12).contains(&kept), "{status}");
    // What was acknowledged is there: the results stream serves every finished item.
    let lines = http(addr, "GET", &format!("/v1/jobs/{id}/results"), &[], b"").text();
    assert_eq!(lines.lines().count() as u64, kept, "{lines}");
    // Space freed, the same job submitted again goes on where it stopped.
    std::fs::remove_file(filler).unwrap();
    let r = submit(addr);
    assert_eq!(r.status, 200, "{}", r.text());
    let again = finished(addr, &id);
    assert_eq!(again["status"], "done", "{again}");
    assert_eq!(again["done"], 12, "{again}");
    assert!(again["error"].is_null(), "{again}");
    // Each item was computed once, but the one whose write failed (and those that
    // were running beside it), which were computed again.
    let computed = metric(addr, "graspd_job_items_computed_total");
    assert!((12.0..=14.0).contains(&computed), "{computed} computations");
    // And after a restart, all of it is read back.
    drop(server);
    let (_server, addr) = serve(&data);
    let back = finished(addr, &id);
    assert_eq!(back["done"], 12, "{back}");
    let lines = http(addr, "GET", &format!("/v1/jobs/{id}/results"), &[], b"").text();
    assert_eq!(lines.lines().count(), 12);
}
