"""Batch-job figures for BENCHMARKS.md ("Batch jobs"), against the release binary.

A job of 1,000 searches (10 objects x 4 hands x 25 loads, 2,000 candidates each) is run
three ways, each on a fresh data directory so nothing is answered from a stored result:
- one by one: the 1,000 requests POSTed to /v1/search in order, one at a time;
- through /v1/jobs (the job's share of the CPU slots, the default 0.5: one worker on 2
  cores), timed from the POST to the job's status "done";
- through `graspd batch`, no server.
Then the latency of /healthz and of a plain /v1/evaluate (Example (a)) is sampled idle
and while a job runs (p50 and p99 of 200 requests each).

    cargo build --release && python3 benches/jobs/bench.py [--objects 10 --loads 25]

Traffic goes to 127.0.0.1 only; every loop is bounded.
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import threading
import time
import urllib.error
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("GRASPD_BIN") or os.path.join(
    os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "release", "graspd")
BUILTINS = ["builtin:hex-nut", "builtin:unit-sphere", "builtin:ball-40mm", "builtin:can",
            "builtin:box", "builtin:mug", "builtin:screwdriver"]
HANDS = ["builtin:robotiq-2f-85", "builtin:franka-hand", "builtin:barrett-bh8", "builtin:allegro"]
EXAMPLE_A = {"contacts": [
    {"position": [0.021650635094610966, -0.0125, 0.0], "normal": [0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [-0.021650635094610966, -0.0125, 0.0], "normal": [-0.8660254037844386, -0.5, 0.0], "mu": 0.25},
    {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}],
    "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}}


def call(base, method, path, body=None, ctype="application/json"):
    data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
    req = urllib.request.Request(base + path, data=data, method=method)
    if data is not None:
        req.add_header("content-type", ctype)
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:  # a refused item counts like any other answer
        return e.code, e.read()


class Server:
    def __init__(self, data):
        self.proc = subprocess.Popen(
            [BIN, "serve", "--addr", "127.0.0.1:0", "--data-dir", data, "--json-logs",
             "--max-job-items", "100000"],
            stderr=subprocess.PIPE, text=True)
        for line in self.proc.stderr:
            fields = json.loads(line).get("fields", {})
            if fields.get("message") == "graspd listening":
                self.base = "http://" + fields["addr"]
                break
        threading.Thread(target=lambda: [None for _ in self.proc.stderr], daemon=True).start()

    def stop(self):
        self.proc.terminate()
        self.proc.wait(timeout=30)


def objects(base, count):
    """The built-ins, then closed meshes uploaded (built-ins scaled by 1.3, so each has a
    centre of mass the loads' gravity acts at), up to `count` object ids."""
    ids = BUILTINS[:count]
    for name in ["can", "box", "ball-40mm", "hex-nut"][: max(0, count - len(ids))]:
        _, text = call(base, "GET", f"/v1/objects/builtin:{name}/mesh?format=obj")
        scaled = []
        for line in text.decode().splitlines():
            if line.startswith("v "):
                x, y, z = (1.3 * float(c) for c in line.split()[1:4])
                line = f"v {x} {y} {z}"
            scaled.append(line)
        body = ("\n".join(scaled) + "\n").encode()
        _, answer = call(base, "POST", f"/v1/objects?format=obj&units=m&name={name}-1.3x", body,
                         "application/octet-stream")
        ids.append(json.loads(answer)["id"])
    return ids


def manifest(ids, loads):
    return {"objects": ids, "hands": HANDS,
            "loads": [{"mass": round(0.05 + 0.02 * k, 3)} for k in range(loads)],
            "search": {"candidates": 2000, "seed": 1, "top_k": 5}}


def expand(m):
    return [{"object": o, "hand": {"gripper": h}, "load": l, "search": m["search"]}
            for o in m["objects"] for h in m["hands"] for l in m["loads"]]


def wait_done(base, job_id):
    while True:
        view = json.loads(call(base, "GET", f"/v1/jobs/{job_id}")[1])
        if view["status"] not in ("queued", "running"):
            return view
        time.sleep(0.05)


def latencies(base, path, body, n=200):
    out = []
    for _ in range(n):
        t = time.perf_counter()
        call(base, "POST" if body else "GET", path, body)
        out.append((time.perf_counter() - t) * 1e3)
        time.sleep(0.005)
    out.sort()
    return out[len(out) // 2], out[int(0.99 * (len(out) - 1))]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--objects", type=int, default=10)
    p.add_argument("--loads", type=int, default=25)
    a = p.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        # One by one.
        s = Server(os.path.join(tmp, "single"))
        ids = objects(s.base, a.objects)
        m = manifest(ids, a.loads)
        items = expand(m)
        t = time.perf_counter()
        refused = sum(call(s.base, "POST", "/v1/search", item)[0] != 200 for item in items)
        results["one_by_one_s"] = time.perf_counter() - t
        results["refused"] = refused
        s.stop()

        # Through /v1/jobs.
        s = Server(os.path.join(tmp, "jobs"))
        ids = objects(s.base, a.objects)
        m = manifest(ids, a.loads)
        t = time.perf_counter()
        _, body = call(s.base, "POST", "/v1/jobs", m)
        view = wait_done(s.base, json.loads(body)["id"])
        results["jobs_s"] = time.perf_counter() - t
        assert view["done"] == len(items), view
        # Latency idle, then while another job (other seed: nothing stored) runs.
        results["idle"] = {"healthz": latencies(s.base, "/healthz", None),
                           "evaluate": latencies(s.base, "/v1/evaluate", EXAMPLE_A)}
        busy = dict(m, search=dict(m["search"], seed=2))
        _, body = call(s.base, "POST", "/v1/jobs", busy)
        results["busy"] = {"healthz": latencies(s.base, "/healthz", None),
                           "evaluate": latencies(s.base, "/v1/evaluate", EXAMPLE_A)}
        call(s.base, "DELETE", "/v1/jobs/" + json.loads(body)["id"])
        s.stop()

        # graspd batch (the uploads' ids come from the jobs server's data dir).
        path = os.path.join(tmp, "manifest.json")
        with open(path, "w") as f:
            json.dump(m, f)
        t = time.perf_counter()
        subprocess.run([BIN, "batch", path, "--out", os.path.join(tmp, "out.ndjson"),
                        "--data-dir", os.path.join(tmp, "jobs")],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        results["batch_s"] = time.perf_counter() - t

    n = len(items)
    print(f"items: {n} ({a.objects} objects x {len(HANDS)} hands x {a.loads} loads, 2,000 candidates); "
          f"{results['refused']} refused by the single call (they fail alone in a job)")
    for key, name in [("one_by_one_s", "one by one (POST /v1/search)"), ("jobs_s", "POST /v1/jobs"),
                      ("batch_s", "graspd batch")]:
        secs = results[key]
        ratio = secs / results["one_by_one_s"]
        print(f"{name:32} {secs:8.1f} s  {n / secs:7.1f} items/s  {ratio:5.3f}x one by one")
    for probe in ("healthz", "evaluate"):
        (i50, i99), (b50, b99) = results["idle"][probe], results["busy"][probe]
        print(f"{probe:10} idle p50 {i50:6.2f} ms p99 {i99:6.2f} ms; during a job p50 {b50:6.2f} ms "
              f"p99 {b99:6.2f} ms ({b99 / i99:4.2f}x idle p99)")


if __name__ == "__main__":
    main()
