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

#[test]
fn serve_starts_ready_and_stops_on_sigterm() {
    let dir = tempfile::tempdir().unwrap();
    let addr = util::free_addr().to_string();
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

/// A response body without the one field that differs between runs.
fn steady_line(line: &str) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
    if let Some(stats) = v["response"]
        .get_mut("stats")
        .and_then(|s| s.as_object_mut())
    {
        stats.remove("elapsed_ms");
    }
    v
}

/// The lines of NDJSON files, each without `elapsed_ms`, sorted by `index`.
fn union(files: &[std::path::PathBuf]) -> Vec<serde_json::Value> {
    let mut all: Vec<serde_json::Value> = files
        .iter()
        .flat_map(|f| {
            std::fs::read_to_string(f)
                .unwrap()
                .lines()
                .map(steady_line)
                .collect::<Vec<_>>()
        })
        .collect();
    all.sort_by_key(|v| v["index"].as_u64());
    all
}

/// `graspd batch ARGS` in `dir`; (status, stdout, stderr).
fn batch(args: &[&str], envs: &[(&str, String)]) -> (i32, String, String) {
    let out = graspd()
        .arg("batch")
        .args(args)
        .envs(envs.iter().map(|(k, v)| (*k, v.as_str())))
        .env_remove("JOB_COMPLETION_INDEX")
        .env_remove("JOB_COMPLETIONS")
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn batch_shards_union_to_the_whole_and_resume_skips_what_is_there() {
    let dir = tempfile::tempdir().unwrap();
    let manifest = dir.path().join("job.yaml");
    std::fs::write(
        &manifest,
        "objects: [builtin:can, builtin:nope, builtin:box]\n\
         hands: [builtin:robotiq-2f-85]\n\
         loads: [{mass: 0.2}, {mass: 0.3}]\n\
         search: {candidates: 300, seed: 2, top_k: 2}\n",
    )
    .unwrap();
    let m = manifest.to_str().unwrap();
    let all = dir.path().join("all.ndjson");
    let summary = dir.path().join("summary.json");
    let (code, stdout, stderr) = batch(
        &[
            m,
            "--out",
            all.to_str().unwrap(),
            "--summary",
            summary.to_str().unwrap(),
        ],
        &[],
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.starts_with("object") && stdout.contains("builtin:nope"),
        "{stdout}"
    );
    assert!(
        stderr.contains("6/6 items"),
        "plain progress lines off a terminal: {stderr}"
    );
    let whole = union(std::slice::from_ref(&all));
    assert_eq!(whole.len(), 6);
    assert_eq!(whole[2]["status"], "failed");
    assert_eq!(whole[2]["problem"]["status"], 404);
    let rows: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&summary).unwrap()).unwrap();
    assert_eq!(rows["rows"][1]["failures"]["not-found"], 2, "{rows}");

    let shards: Vec<std::path::PathBuf> = (0..3)
        .map(|k| {
            let out = dir.path().join(format!("shard-{k}.ndjson"));
            let shard = format!("{k}/3");
            let (code, _, stderr) =
                batch(&[m, "--out", out.to_str().unwrap(), "--shard", &shard], &[]);
            assert_eq!(code, 0, "{stderr}");
            out
        })
        .collect();
    assert_eq!(union(&shards), whole, "the shards' union is the whole");

    // A stop mid-line: --resume keeps the whole lines, runs the rest, appends.
    let text = std::fs::read_to_string(&all).unwrap();
    let cut = text.match_indices('\n').nth(2).unwrap().0 + 40;
    let partial = dir.path().join("partial.ndjson");
    std::fs::write(&partial, &text[..cut]).unwrap();
    let (code, _, stderr) = batch(&[m, "--out", partial.to_str().unwrap(), "--resume"], &[]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(union(&[partial.clone()]), whole);
    // Another manifest's file is refused rather than mixed in.
    let other = dir.path().join("other.yaml");
    std::fs::write(&other, "objects: [builtin:mug]\n").unwrap();
    let (code, _, stderr) = batch(
        &[
            other.to_str().unwrap(),
            "--out",
            partial.to_str().unwrap(),
            "--resume",
        ],
        &[],
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("request_hash"), "{stderr}");
    let (code, _, stderr) = batch(
        &[m, "--out", partial.to_str().unwrap(), "--shard", "3/3"],
        &[],
    );
    assert_eq!(code, 2);
    assert!(stderr.contains("--shard"), "{stderr}");
}

#[test]
fn the_indexed_job_manifest_runs_as_its_pods_would() {
    use serde::Deserialize;
    let text = include_str!("../../deploy/indexed-job.yaml");
    let docs: Vec<serde_json::Value> = serde_norway::Deserializer::from_str(text)
        .map(|d| serde_json::Value::deserialize(d).unwrap())
        .collect();
    let config = docs.iter().find(|d| d["kind"] == "ConfigMap").unwrap();
    let job = docs.iter().find(|d| d["kind"] == "Job").unwrap();
    assert_eq!(job["spec"]["completionMode"], "Indexed");
    let completions = job["spec"]["completions"].as_u64().unwrap();
    let container = &job["spec"]["template"]["spec"]["containers"][0];
    let command: Vec<String> = serde_json::from_value(container["command"].clone()).unwrap();
    assert_eq!(&command[..2], ["graspd", "batch"]);
    let env: Vec<(String, String)> = container["env"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["name"].as_str().unwrap().to_owned(),
                e["value"].as_str().unwrap().to_owned(),
            )
        })
        .collect();

    let dir = tempfile::tempdir().unwrap();
    let (manifest_dir, results) = (dir.path().join("manifest"), dir.path().join("results"));
    std::fs::create_dir_all(&manifest_dir).unwrap();
    std::fs::create_dir_all(&results).unwrap();
    let manifest = config["data"]["job.yaml"].as_str().unwrap();
    std::fs::write(manifest_dir.join("job.yaml"), manifest).unwrap();
    let local = |arg: &str, k: u64| {
        arg.replace("/manifest", manifest_dir.to_str().unwrap())
            .replace("/results", results.to_str().unwrap())
            .replace("$(JOB_COMPLETION_INDEX)", &k.to_string())
    };
    for k in 0..completions {
        let args: Vec<String> = command[2..].iter().map(|a| local(a, k)).collect();
        let mut envs: Vec<(&str, String)> =
            env.iter().map(|(n, v)| (n.as_str(), v.clone())).collect();
        envs.push(("JOB_COMPLETION_INDEX", k.to_string()));
        let out = graspd()
            .arg("batch")
            .args(&args)
            .envs(envs.iter().map(|(k, v)| (*k, v.as_str())))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let shards: Vec<std::path::PathBuf> = (0..completions)
        .map(|k| results.join(format!("shard-{k}.ndjson")))
        .collect();
    let whole = dir.path().join("whole.ndjson");
    let m = manifest_dir.join("job.yaml");
    let (code, _, stderr) = batch(
        &[m.to_str().unwrap(), "--out", whole.to_str().unwrap()],
        &[],
    );
    assert_eq!(code, 0, "{stderr}");
    let whole = union(&[whole]);
    assert_eq!(whole.len(), 12);
    assert_eq!(union(&shards), whole);
}

#[test]
fn a_job_survives_kill_9_complete_and_without_duplicate_lines() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("data");
    let sock = util::free_addr();
    let addr = sock.to_string();
    let start = |share: &str| {
        let child = graspd()
            .args([
                "serve",
                "--addr",
                &addr,
                "--job-cpu-share",
                share,
                "--data-dir",
            ])
            .arg(&data)
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let t = Instant::now();
        while util::http_try(sock, "GET", "/readyz").map(|r| r.status) != Some(200) {
            assert!(t.elapsed() < Duration::from_secs(20), "never ready");
            std::thread::sleep(Duration::from_millis(10));
        }
        child
    };
    let view = |id: &str| util::http(sock, "GET", &format!("/v1/jobs/{id}"), &[], b"").json();
    let mut server = start("0.01");
    let loads: Vec<String> = (0..24)
        .map(|k| format!("{{\"mass\": {}}}", 0.1 + 0.01 * k as f64))
        .collect();
    let job = format!(
        "{{\"objects\": [\"builtin:mug\"], \"hands\": [\"builtin:robotiq-2f-85\"], \"loads\": [{}], \
         \"search\": {{\"candidates\": 1500}}}}",
        loads.join(", ")
    );
    let r = util::http(
        sock,
        "POST",
        "/v1/jobs",
        &[("content-type", "application/json")],
        job.as_bytes(),
    );
    assert_eq!(r.status, 202, "{}", r.text());
    let id = r.json()["id"].as_str().unwrap().to_owned();
    let t = Instant::now();
    while view(&id)["done"].as_u64().unwrap() < 3 {
        assert!(t.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
    }
    server.kill().unwrap(); // SIGKILL
    server.wait().unwrap();
    let mut server = start("0.5");
    let t = Instant::now();
    let done = loop {
        let v = view(&id);
        if v["status"] == "done" {
            break v;
        }
        assert!(t.elapsed() < Duration::from_secs(120), "{v}");
        std::thread::sleep(Duration::from_millis(20));
    };
    assert_eq!(done["done"], 24);
    let results = util::http(sock, "GET", &format!("/v1/jobs/{id}/results"), &[], b"");
    let indices: Vec<u64> = results
        .text()
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()["index"]
                .as_u64()
                .unwrap()
        })
        .collect();
    assert_eq!(
        indices,
        (0..24).collect::<Vec<_>>(),
        "every item once, in order"
    );
    server.kill().unwrap();
    server.wait().unwrap();
}

/// The variables `graspd serve` reads: each `[env: NAME=…]` of its help.
fn serve_env_names() -> std::collections::BTreeSet<String> {
    let out = graspd().args(["serve", "--help"]).output().unwrap();
    let help = String::from_utf8_lossy(&out.stdout).into_owned();
    help.split("[env: ")
        .skip(1)
        .map(|rest| rest.split(['=', ']']).next().unwrap().to_owned())
        .collect()
}

/// A variable the binary reads: one of its flags', or one the object store's client
/// takes from the environment (AWS_*, GOOGLE_*, AZURE_*: object_store's own keys).
fn read_by_graspd(name: &str, flags: &std::collections::BTreeSet<String>) -> bool {
    use std::str::FromStr;
    let key = name.to_ascii_lowercase();
    flags.contains(name)
        || (name.starts_with("AWS_")
            && object_store::aws::AmazonS3ConfigKey::from_str(&key).is_ok())
        || (name.starts_with("GOOGLE_")
            && object_store::gcp::GoogleConfigKey::from_str(&key).is_ok())
        || (name.starts_with("AZURE_")
            && object_store::azure::AzureConfigKey::from_str(&key).is_ok())
}

fn yaml_docs(text: &str) -> Vec<serde_json::Value> {
    use serde::Deserialize;
    serde_norway::Deserializer::from_str(text)
        .map(|d| {
            let mut v = serde_norway::Value::deserialize(d).unwrap();
            v.apply_merge().unwrap();
            serde_json::to_value(v).unwrap()
        })
        .collect()
}

/// The port of a `host:port` address.
fn port_of(addr: &str) -> u64 {
    addr.rsplit(':').next().unwrap().parse().unwrap()
}

#[test]
fn the_deployment_and_compose_files_match_what_the_binary_reads() {
    let flags = serve_env_names();
    for must in [
        "GRASPD_STORE",
        "GRASPD_QUEUE",
        "GRASPD_REPLICA",
        "GRASPD_ADDR",
        "GRASPD_TOKEN",
    ] {
        assert!(flags.contains(must), "serve reads {must}: {flags:?}");
    }
    let routes: Vec<&str> = graspd::api::ROUTES.iter().map(|r| r.path).collect();
    let dockerfile = include_str!("../../Dockerfile");
    assert!(
        dockerfile.contains("EXPOSE 8080"),
        "the image listens on 8080"
    );

    // --- Kubernetes: ConfigMap, Secret, Deployment, Service ---------------------
    let docs = yaml_docs(include_str!("../../deploy/replicas.yaml"));
    let kind = |k: &str| {
        docs.iter()
            .find(|d| d["kind"] == k)
            .unwrap_or_else(|| panic!("no {k}"))
    };
    let (config, secret, deployment, service) = (
        kind("ConfigMap"),
        kind("Secret"),
        kind("Deployment"),
        kind("Service"),
    );
    assert!(deployment["spec"]["replicas"].as_u64().unwrap() >= 2);
    let pod = &deployment["spec"]["template"]["spec"];
    let c = &pod["containers"][0];
    let batch_job = yaml_docs(include_str!("../../deploy/indexed-job.yaml"));
    let job = batch_job.iter().find(|d| d["kind"] == "Job").unwrap();
    assert_eq!(
        c["image"],
        job["spec"]["template"]["spec"]["containers"][0]["image"]
    );
    assert_eq!(c["args"][0], "serve");
    let mut env: Vec<(String, Option<String>)> = c["env"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| {
            (
                e["name"].as_str().unwrap().to_owned(),
                e["value"].as_str().map(str::to_owned),
            )
        })
        .collect();
    for from in c["envFrom"].as_array().unwrap() {
        let source = match (&from["configMapRef"]["name"], &from["secretRef"]["name"]) {
            (serde_json::Value::String(n), _) if *n == config["metadata"]["name"] => {
                &config["data"]
            }
            (_, serde_json::Value::String(n)) if *n == secret["metadata"]["name"] => {
                &secret["stringData"]
            }
            other => panic!("envFrom names nothing in the file: {other:?}"),
        };
        for (k, v) in source.as_object().unwrap() {
            env.push((k.clone(), v.as_str().map(str::to_owned)));
        }
    }
    for (name, _) in &env {
        assert!(
            read_by_graspd(name, &flags),
            "the Deployment sets {name}, which graspd does not read"
        );
    }
    let value = |n: &str| env.iter().find(|e| e.0 == n).and_then(|e| e.1.clone());
    for needed in ["GRASPD_STORE", "GRASPD_QUEUE", "GRASPD_TOKEN"] {
        assert!(value(needed).is_some(), "the Deployment sets {needed}");
    }
    assert!(
        env.iter().any(|e| e.0 == "GRASPD_REPLICA"),
        "each pod names its replica"
    );
    let port = &c["ports"][0];
    assert_eq!(
        port["containerPort"].as_u64().unwrap(),
        port_of(&value("GRASPD_ADDR").unwrap())
    );
    for (probe, path) in [("livenessProbe", "/healthz"), ("readinessProbe", "/readyz")] {
        let get = &c[probe]["httpGet"];
        assert_eq!(get["path"], path, "{probe}");
        assert!(routes.contains(&path));
        assert_eq!(
            get["port"], port["name"],
            "{probe} probes the container's port"
        );
    }
    assert_eq!(
        service["spec"]["selector"],
        deployment["spec"]["selector"]["matchLabels"]
    );
    assert_eq!(service["spec"]["ports"][0]["targetPort"], port["name"]);

    // --- docker compose: graspd x2, PostgreSQL, an S3-compatible server ----------
    let compose = yaml_docs(include_str!("../../docker-compose.yml")).remove(0);
    let services = compose["services"].as_object().unwrap();
    let graspds: Vec<_> = services
        .iter()
        .filter(|(_, s)| s["image"] == c["image"])
        .collect();
    assert_eq!(graspds.len(), 2, "two graspd replicas");
    assert!(
        services
            .values()
            .any(|s| s["image"].as_str().unwrap_or("").starts_with("postgres:"))
    );
    assert!(
        services
            .values()
            .any(|s| s["image"].as_str().unwrap_or("").starts_with("minio/minio"))
    );
    let mut names = Vec::new();
    for (name, s) in &graspds {
        let env = s["environment"].as_object().unwrap();
        for k in env.keys() {
            assert!(
                read_by_graspd(k, &flags),
                "{name} sets {k}, which graspd does not read"
            );
        }
        for k in ["GRASPD_STORE", "GRASPD_QUEUE", "GRASPD_REPLICA"] {
            assert!(env.contains_key(k), "{name} sets {k}");
        }
        names.push(env["GRASPD_REPLICA"].clone());
        let inner = port_of(env["GRASPD_ADDR"].as_str().unwrap());
        let mapped = s["ports"][0].as_str().unwrap();
        assert_eq!(
            port_of(mapped),
            inner,
            "{name} publishes the port it listens on"
        );
        let check = s["healthcheck"]["test"].as_array().unwrap();
        let url = check.last().unwrap().as_str().unwrap();
        assert!(url.ends_with(":8080/readyz") && port_of(url.trim_end_matches("/readyz")) == inner);
    }
    assert_ne!(names[0], names[1], "the replicas have names of their own");
}

#[test]
fn search_and_evaluate_take_a_scene_and_name_its_mistakes() {
    // The built-in box (100 x 60 x 40 mm) on a table, a wall 15 mm beyond its +x end.
    let scene = serde_json::json!({
        "obstacles": [
            {"name": "table", "plane": {"normal": [0, 0, 1], "point": [0, 0, 0]}},
            {"name": "wall", "box": {"size": [0.01, 0.4, 0.3]}, "pose": {"position": [0.07, 0, 0.15]}}
        ]
    });
    let request = |scene: &serde_json::Value| {
        serde_json::json!({
            "object": "builtin:box",
            "object_pose": {"frame_id": "world", "position": [0, 0, 0.0205], "quaternion": [0, 0, 0, 1]},
            "hand": {"gripper": "builtin:robotiq-2f-85", "mu": 0.8},
            "search": {"candidates": 2000, "seed": 3, "top_k": 5},
            "scene": scene
        })
        .to_string()
    };
    let (code, out, err) = run(&["search", "-"], &request(&scene));
    assert_eq!(code, 0, "{err}");
    let answer: serde_json::Value = serde_json::from_str(&out).unwrap();
    let grasps = answer["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{out}");
    for g in grasps {
        let d = g["scene"]["min_distance"].as_f64().unwrap();
        assert!(d >= 0.005, "a grasp within the clearance: {d}");
        // No approach from below the table or through the wall.
        let approach = &g["pre_grasp_approach"]["direction"];
        let az = approach[2].as_f64().unwrap();
        assert!(az < 0.5, "approach from under the table: {approach}");
    }
    let refused: u64 = answer["stats"]["by_obstacle"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["refused"].as_u64().unwrap())
        .sum();
    assert!(refused > 0, "the table and the wall refuse nothing: {out}");

    // The first grasp's pose, checked by `evaluate` with the same scene, is ok.
    let g = &grasps[0];
    let check = serde_json::json!({
        "object": "builtin:box",
        "object_pose": {"frame_id": "world", "position": [0, 0, 0.0205], "quaternion": [0, 0, 0, 1]},
        "hand": "builtin:robotiq-2f-85",
        "mu": 0.8,
        "poses": [{"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}],
        "scene": scene
    });
    let (code, out, err) = run(&["evaluate", "-"], &check.to_string());
    assert_eq!(code, 0, "{err}");
    let checked: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(checked["results"][0]["status"], "ok", "{out}");

    // A mistake in the scene is a one-line message naming its pointer, exit 2.
    let mut bad = scene.clone();
    bad["obstacles"][1]["box"]["size"][0] = serde_json::json!(0.0);
    let (code, out, err) = run(&["search", "-"], &request(&bad));
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.starts_with("graspd: /scene/obstacles/1/box/size"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}
