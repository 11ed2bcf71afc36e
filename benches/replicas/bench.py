"""Job throughput on one and two replicas, and search latency on the object store against
the local directory, cold and warm (BENCHMARKS.md "More than one machine").

Starts PostgreSQL and s3s-fs as tests/replicas/run.sh does (same helpers), on loopback:

    cargo build --release && bash tests/replicas/run.sh    # once: builds s3s-fs
    python3 benches/replicas/bench.py [--items 200] [--candidates 2000] [--runs 2]

Throughput: one job of N searches (2 objects x 2 hands x N/4 loads), timed from submit
until its status is done, on (1) the embedded queue and local directory (the baseline),
(2) one replica on PostgreSQL + S3, (3) two replicas on them. Latency: POST /v1/search on
an uploaded YCB scan, warm (the object cached: the median of 30) and cold (the replica
restarted before each, so the object is read from its store and prepared again), on the
local directory and on S3. Prints a Markdown table; the ratios are against the local /
embedded figures of the same run.
"""

import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests", "replicas"))
import replicas as r  # noqa: E402


def serve(name, tmp, env, extra=()):
    rep = r.Replica(name, argparse.Namespace(bin=ARGS.bin), tmp, env)
    rep.extra = list(extra)
    rep.start()
    return rep


def run_job(submit_to, watch, body):
    t0 = time.monotonic()
    s, _, b = submit_to.post("/v1/jobs", body)
    assert s == 202, (s, b[:300])
    jid = json.loads(b)["id"]

    def done():
        s, _, v = watch.get(f"/v1/jobs/{jid}", timeout=10)
        return s == 200 and json.loads(v)["status"] == "done"
    assert r.wait_for(done, 1800, 0.02)
    return time.monotonic() - t0


def cpu_seconds(pids):
    """User + system CPU seconds of processes so far (from /proc)."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for pid in pids:
        try:
            f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
            total += (int(f[11]) + int(f[12])) / tick
        except (OSError, IndexError, ValueError):
            pass
    return total


def server_pids(s3):
    out = subprocess.run(["pgrep", "-x", "postgres"], capture_output=True, text=True).stdout
    return [s3.proc.pid] + [int(p) for p in out.split()]


def search_ms(rep, body):
    t0 = time.monotonic()
    s, _, b = rep.post("/v1/search", body)
    assert s == 200, (s, b[:300])
    return (time.monotonic() - t0) * 1e3


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "target/release/graspd"))
    ap.add_argument("--items", type=int, default=400)
    ap.add_argument("--candidates", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=2)
    ARGS = ap.parse_args()
    pgbin = sorted(glob.glob("/usr/lib/postgresql/*/bin"))[-1]
    s3bin = os.path.join(ROOT, "target/s3s-fs/bin/s3s-fs")
    run_as = "postgres" if os.getuid() == 0 else ""
    tmp = tempfile.mkdtemp(prefix="graspd-bench-")
    os.chmod(tmp, 0o755)
    pg, s3 = r.Postgres(pgbin, tmp, run_as), r.S3(s3bin, tmp)
    pg.start()
    s3.start()
    base = dict(os.environ, GRASPD_CPU_JOBS="2", GRASPD_JOB_CPU_SHARE="1")
    shared = dict(base, AWS_ACCESS_KEY_ID="graspd", AWS_SECRET_ACCESS_KEY="graspd-secret",
                  AWS_REGION="us-east-1", AWS_ENDPOINT=f"http://127.0.0.1:{s3.port}",
                  AWS_ALLOW_HTTP="true", GRASPD_STORE=f"s3://{r.BUCKET}/bench")
    queued = dict(shared, GRASPD_QUEUE=pg.url)
    rows = []
    try:
        loads = ARGS.items // 4
        for run in range(ARGS.runs):
            mass0 = 10 + run  # a job of its own each run: nothing answered from the store
            body = r.job_body(loads, ARGS.candidates, mass0=mass0)
            one = serve("local", tmp, base)
            t_local = run_job(one, one, body)
            one.stop()
            body = r.job_body(loads, ARGS.candidates, mass0=mass0 + 0.001)
            a = serve("a", tmp, queued)
            pids = server_pids(s3)
            c0 = cpu_seconds(pids)
            t_one = run_job(a, a, body)
            servers_cpu = (cpu_seconds(pids) - c0) / t_one
            body = r.job_body(loads, ARGS.candidates, mass0=mass0 + 0.002)
            b = serve("b", tmp, queued)
            t_two = run_job(a, b, body)
            a.stop()
            b.stop()
            n = loads * 4
            rows.append((run, n / t_local, n / t_one, n / t_two, servers_cpu))
        # --- search latency ----------------------------------------------------------
        scan = open(os.path.join(ROOT, "tests/fixtures/scans/mustard_bottle_006.obj"), "rb").read()
        verts = [list(map(float, l.split()[1:4])) for l in scan.decode().splitlines()
                 if l.startswith("v ")]
        com = [sum(v[k] for v in verts) / len(verts) for k in range(3)]
        lat = {}
        for label, env in (("directory", base), ("s3", shared)):
            rep = serve("lat", tmp, env)
            s, _, b = rep.post("/v1/objects?format=obj&name=mustard", scan,
                               headers={"Content-Type": "application/octet-stream"})
            oid = json.loads(b)["id"]
            body = {"object": oid, "hand": {"gripper": "builtin:robotiq-2f-85"},
                    "load": {"mass": 0.3, "com": com},
                    "search": {"candidates": ARGS.candidates, "seed": 3}}
            search_ms(rep, body)
            warm = statistics.median(search_ms(rep, body) for _ in range(30))
            cold = []
            for _ in range(5):
                rep.stop()
                rep.start()
                cold.append(search_ms(rep, body))
            rep.stop()
            lat[label] = (warm, statistics.median(cold))
    finally:
        s3.stop()
        pg.stop()
        subprocess.run(["rm", "-rf", tmp])
    print(f"\n{ARGS.items} searches of {ARGS.candidates} candidates a job; items/s\n")
    print("| run | embedded, local directory | 1 replica, PostgreSQL + S3 | 2 replicas "
          "| cores the servers took (1 replica) |")
    print("| --- | --- | --- | --- | --- |")
    for run, loc, one, two, cpu in rows:
        print(f"| {run + 1} | {loc:.1f} | {one:.1f} ({one / loc:.2f}x) | {two:.1f} ({two / loc:.2f}x) "
              f"| {cpu:.2f} |")
    print("\nsearch latency, ms (median)\n")
    print("| store | warm | cold |")
    print("| --- | --- | --- |")
    dw, dc = lat["directory"]
    for label, (w, c) in lat.items():
        print(f"| {label} | {w:.1f} ({w / dw:.2f}x) | {c:.1f} ({c / dc:.2f}x) |")


if __name__ == "__main__":
    main()
