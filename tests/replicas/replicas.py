"""Two graspd replicas on one shared object store and one PostgreSQL queue, on loopback.

Started by tests/replicas/run.sh, which provides PostgreSQL's binaries, an S3-compatible
server and the graspd binary (see --help). This script starts the servers itself in a
temporary directory, then checks:

- an object (a real YCB scan) and a hand stored through replica A are listed and used by B;
- a 200-item job submitted to A is processed by both, each result naming its replica,
  and both replicas answer its status and results the same;
- kill -9 of one replica mid-job: the other finishes it, no item lost or doubled;
- PostgreSQL stopped and started mid-job: both report not-ready, recover, and the job
  completes;
- the store server stopped: uploads answer 503 with Retry-After, /readyz is 503, and
  after its restart everything acknowledged before is still there.

Prints one line per check and "N passed, N failed" last; exits non-zero on a failure.
"""

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUCKET = "graspd-replicas"
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok    {name}", flush=True)
    else:
        failed += 1
        print(f"FAIL  {name}  {detail}"[:2000], flush=True)
    return ok


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(pred, timeout, step=0.1):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            v = pred()
            if v:
                return v
        except Exception:
            pass
        time.sleep(step)
    return None


def http(method, url, body=None, headers=None, timeout=60):
    """(status, headers, body bytes); never raises for an HTTP status."""
    data = body if isinstance(body, (bytes, type(None))) else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, method=method, headers=headers or {})
    if data is not None and not req.has_header("Content-type"):
        req.add_header("Content-Type", "application/json")
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, {k.lower(): v for k, v in r.headers.items()}, r.read()
    except urllib.error.HTTPError as e:
        return e.code, {k.lower(): v for k, v in e.headers.items()}, e.read()


class Postgres:
    def __init__(self, pgbin, tmp, run_as):
        self.pgbin, self.dir, self.port = pgbin, os.path.join(tmp, "pg"), free_port()
        self.run_as = run_as
        os.makedirs(self.dir)
        if run_as:
            subprocess.run(["chown", run_as, self.dir], check=True)
        self.sh("initdb", "-D", self.dir, "-U", "graspd", "--auth=trust", "-E", "UTF8")
        self.url = f"postgres://graspd@127.0.0.1:{self.port}/postgres"

    def sh(self, tool, *args, check=True):
        cmd = [os.path.join(self.pgbin, tool), *args]
        if self.run_as:
            cmd = ["runuser", "-u", self.run_as, "--", *cmd]
        return subprocess.run(cmd, check=check, capture_output=True, text=True)

    def start(self):
        opts = f"-p {self.port} -k {self.dir} -c listen_addresses=127.0.0.1 -c fsync=off"
        self.sh("pg_ctl", "-D", self.dir, "-o", opts, "-l", self.dir + "/log", "-w", "start")

    def stop(self):
        self.sh("pg_ctl", "-D", self.dir, "-m", "fast", "-w", "stop", check=False)

    def sql(self, query):
        out = self.sh("psql", "-h", "127.0.0.1", "-p", str(self.port), "-U", "graspd",
                      "-d", "postgres", "-At", "-c", query)
        return out.stdout.strip()


class S3:
    """The S3-compatible server, file-backed, so a restart keeps what it held."""

    def __init__(self, command, tmp):
        self.command, self.dir, self.port = command, os.path.join(tmp, "s3"), free_port()
        os.makedirs(os.path.join(self.dir, BUCKET))
        self.log = open(os.path.join(tmp, "s3.log"), "ab")
        self.proc = None

    def start(self):
        cmd = [self.command, "--host", "127.0.0.1", "--port", str(self.port),
               "--access-key", "graspd", "--secret-key", "graspd-secret", self.dir]
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=self.log)
        ok = wait_for(lambda: socket.create_connection(("127.0.0.1", self.port), 0.2), 15)
        if not ok:
            raise RuntimeError("the S3 server did not start")

    def stop(self):
        if self.proc:
            self.proc.kill()
            self.proc.wait()
            self.proc = None


class Replica:
    def __init__(self, name, args, tmp, env):
        self.name, self.args, self.tmp, self.env = name, args, tmp, env
        self.port, self.proc = free_port(), None
        self.base = f"http://127.0.0.1:{self.port}"

    def start(self):
        log = open(os.path.join(self.tmp, f"replica-{self.name}.log"), "ab")
        self.proc = subprocess.Popen(
            [self.args.bin, "serve", "--addr", f"127.0.0.1:{self.port}", "--json-logs",
             "--replica", self.name, "--lease-secs", "3",
             "--data-dir", os.path.join(self.tmp, f"data-{self.name}"),
             *getattr(self, "extra", [])],
            env=self.env, stdout=log, stderr=log)
        if not wait_for(lambda: self.get("/healthz")[0] == 200, 30):
            raise RuntimeError(f"replica {self.name} did not start")

    def get(self, path, **kw):
        return http("GET", self.base + path, **kw)

    def post(self, path, body, **kw):
        return http("POST", self.base + path, body, **kw)

    def ready(self):
        return self.get("/readyz", timeout=5)[0]

    def metric(self, name):
        text = self.get("/metrics")[2].decode()
        for line in text.splitlines():
            if line.startswith(name + " ") or line.startswith(name + "{"):
                return float(line.rsplit(" ", 1)[1])
        return None

    def kill(self):
        self.proc.send_signal(signal.SIGKILL)
        self.proc.wait()

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(20)
            except subprocess.TimeoutExpired:
                self.proc.kill()


def job_body(loads, candidates, mass0=0.1):
    return {
        "objects": ["builtin:can", "builtin:box"],
        "hands": ["builtin:robotiq-2f-85", "builtin:franka-hand"],
        "loads": [{"mass": round(mass0 + 0.01 * k, 3)} for k in range(loads)],
        "search": {"candidates": candidates, "seed": 7},
    }


def untimed(body):
    """A search answer without `stats.elapsed_ms`, the one field that differs by run."""
    v = json.loads(body)
    v.get("stats", {}).pop("elapsed_ms", None)
    return json.dumps(v, sort_keys=True)


def results(replica, jid):
    status, _, body = replica.get(f"/v1/jobs/{jid}/results", timeout=300)
    lines = [json.loads(x) for x in body.decode().splitlines() if x.strip()]
    return status, body, lines


def wait_done(replica, jid, timeout):
    def done():
        s, _, b = replica.get(f"/v1/jobs/{jid}", timeout=10)
        return s == 200 and json.loads(b)["status"] == "done"
    return wait_for(done, timeout, 0.25)


def whole(lines, total):
    idx = [x["index"] for x in lines]
    return len(idx) == total and sorted(idx) == list(range(total)) and len(set(idx)) == total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--pgbin", required=True, help="PostgreSQL's bin directory")
    ap.add_argument("--s3", required=True, help="the s3s-fs binary")
    ap.add_argument("--run-as", default="", help="user to run PostgreSQL as (initdb refuses root)")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="graspd-replicas-")
    if args.run_as:
        subprocess.run(["chmod", "755", tmp], check=True)
    pg, s3 = Postgres(args.pgbin, tmp, args.run_as), S3(args.s3, tmp)
    replicas = []
    try:
        pg.start()
        s3.start()
        env = dict(os.environ,
                   AWS_ACCESS_KEY_ID="graspd", AWS_SECRET_ACCESS_KEY="graspd-secret",
                   AWS_REGION="us-east-1", AWS_ENDPOINT=f"http://127.0.0.1:{s3.port}",
                   AWS_ALLOW_HTTP="true", AWS_EC2_METADATA_DISABLED="true",
                   GRASPD_STORE=f"s3://{BUCKET}/run", GRASPD_QUEUE=pg.url,
                   GRASPD_CPU_JOBS="2", GRASPD_JOB_CPU_SHARE="0.5")
        a, b = Replica("a", args, tmp, env), Replica("b", args, tmp, env)
        replicas += [a, b]
        a.start()
        b.start()
        check("both replicas ready on the shared store and queue",
              wait_for(lambda: a.ready() == 200 and b.ready() == 200, 15))
        check("the queue's migrations ran, once each",
              pg.sql("SELECT string_agg(version::text, ',' ORDER BY version) FROM graspd_migrations")
              == "1,2")

        # --- objects and hands across replicas -------------------------------------
        scan = open(os.path.join(ROOT, "tests/fixtures/scans/mustard_bottle_006.obj"), "rb").read()
        s, _, body = a.post("/v1/objects?format=obj&name=mustard", scan,
                            headers={"Content-Type": "application/octet-stream"})
        check("an upload through A is stored (201)", s == 201, f"{s} {body[:300]}")
        oid = json.loads(body)["id"] if s == 201 else ""
        s, _, body = b.post("/v1/objects?format=obj&name=mustard", scan,
                            headers={"Content-Type": "application/octet-stream"})
        check("the same upload through B finds A's record: 200, the same id, one record",
              s == 200 and json.loads(body)["id"] == oid
              and len(os.listdir(os.path.join(s3.dir, BUCKET, "run", "objects"))) == 1,
              f"{s} {body[:200]}")
        s, _, body = a.post("/v1/objects?format=obj&name=mustard", scan,
                            headers={"Content-Type": "application/octet-stream"})
        check("the same upload again is the same object (200)",
              s == 200 and json.loads(body)["id"] == oid, f"{s}")
        s, _, body = b.get("/v1/objects")
        check("B lists the object A stored",
              s == 200 and oid in [o["id"] for o in json.loads(body)["objects"]], body[:300])
        # The scan is an open mesh: its centre of mass is given, at its vertices' mean.
        verts = [list(map(float, l.split()[1:4])) for l in scan.decode().splitlines()
                 if l.startswith("v ")]
        com = [round(sum(v[k] for v in verts) / len(verts), 6) for k in range(3)]
        search = {"object": oid, "hand": {"gripper": "builtin:robotiq-2f-85"},
                  "load": {"mass": 0.3, "com": com}, "search": {"candidates": 2000, "seed": 3}}
        sa = a.post("/v1/search", search)
        sb = b.post("/v1/search", search)
        found = sb[0] == 200 and len(json.loads(sb[2]).get("grasps", [])) > 0
        check("B searches the object A stored, and finds grasps", found, f"{sb[0]} {sb[2][:300]}")
        check("A and B answer the same search, but for its time",
              sa[0] == 200 and untimed(sa[2]) == untimed(sb[2]))
        hand = json.loads(a.get("/v1/hands/builtin:robotiq-2f-85")[2])
        hand.update(name="replica-jaw", max_force=90)
        s, _, body = a.post("/v1/hands", hand)
        hid = json.loads(body).get("id", "") if s in (200, 201) else ""
        check("a hand stored through A", s == 201, f"{s} {body[:300]}")
        s, _, body = b.get(f"/v1/hands/{hid}")
        check("B serves the hand A stored", s == 200, f"{s} {body[:200]}")

        # --- a 200-item job, processed by both ------------------------------------
        s, h, body = a.post("/v1/jobs", job_body(50, 1500))
        jid = json.loads(body).get("id", "")
        check("a 200-item job submitted to A (202)", s == 202 and json.loads(body)["total"] == 200,
              f"{s} {body[:300]}")
        check("B sees the job A took", b.get(f"/v1/jobs/{jid}")[0] == 200)
        done = wait_done(b, jid, 600)
        check("the job is done", done)
        _, raw_a, lines = results(a, jid)
        _, raw_b, _ = results(b, jid)
        check("200 result lines, each index once, in order",
              whole(lines, 200) and [x["index"] for x in lines] == list(range(200)))
        names = {x.get("replica") for x in lines}
        check("both replicas computed items, each result naming its replica",
              names == {"a", "b"}, f"{sorted(map(str, names))}")
        check("A and B stream the same results byte for byte", raw_a == raw_b)
        va, vb = json.loads(a.get(f"/v1/jobs/{jid}")[2]), json.loads(b.get(f"/v1/jobs/{jid}")[2])
        keep = ("id", "status", "total", "done", "failed", "summary", "started", "finished")
        check("A and B answer the job's status the same",
              {k: va[k] for k in keep} == {k: vb[k] for k in keep}, f"{va} {vb}")
        one = lines[5]
        single = b.post("/v1/search", one["request"])
        check("an item's response is the single call's, but for its time",
              untimed(json.dumps(one["response"]).encode()) == untimed(single[2]),
              f"{single[0]} {json.dumps(one)[:400]} {single[2][:400]}")

        # --- kill -9 of one replica mid-job ---------------------------------------
        s, _, body = b.post("/v1/jobs", job_body(50, 1500, mass0=1.0))
        jid2 = json.loads(body).get("id", "")
        q = f"SELECT count(*) FROM graspd_items WHERE job_id = '{jid2}'"
        held = wait_for(lambda: int(pg.sql(q + " AND state = 'done'")) >= 30 and
                        int(pg.sql(q + " AND state = 'claimed' AND replica = 'a'")) >= 1,
                        300, 0.02)
        a.kill()
        check("A killed (-9) holding an item, mid-job", held,
              pg.sql(q + " AND state = 'done'"))
        done = wait_done(b, jid2, 600)
        check("B finishes the job alone", done)
        _, _, lines = results(b, jid2)
        check("no item lost, none doubled: 200 lines, each index once", whole(lines, 200))
        check("the item A held was taken over when its lease ran out",
              int(pg.sql(q + " AND attempts > 1")) >= 1 and (b.metric("graspd_job_items_expired_total") or 0) >= 1,
              pg.sql(q + " AND attempts > 1"))
        a.start()
        check("A restarted and ready", wait_for(lambda: a.ready() == 200, 15))

        # --- PostgreSQL stopped and started mid-job ---------------------------------
        s, _, body = a.post("/v1/jobs", job_body(50, 1500, mass0=2.0))
        jid3 = json.loads(body).get("id", "")
        q3 = f"SELECT count(*) FROM graspd_items WHERE job_id = '{jid3}' AND state = 'done'"
        wait_for(lambda: int(pg.sql(q3)) >= 20, 300, 0.05)
        pg.stop()
        down = wait_for(lambda: a.ready() == 503 and b.ready() == 503, 15)
        check("PostgreSQL down: both replicas answer /readyz 503", down)
        s, h, body = a.get(f"/v1/jobs/{jid3}")
        check("a job status without PostgreSQL is 503 with Retry-After",
              s == 503 and "retry-after" in h and b"unavailable" in body, f"{s} {body[:300]}")
        time.sleep(2)
        pg.start()
        check("PostgreSQL back: both ready again",
              wait_for(lambda: a.ready() == 200 and b.ready() == 200, 30))
        check("the job completes", wait_done(a, jid3, 600))
        _, _, lines = results(a, jid3)
        check("its 200 lines are whole", whole(lines, 200))

        # --- the store server stopped ---------------------------------------------
        objects_before = json.loads(a.get("/v1/objects")[2])["objects"]
        s3.stop()
        check("store down: /readyz 503", wait_for(lambda: a.ready() == 503, 15))
        other = scan.replace(b"v ", b"v  ", 1)
        t0 = time.monotonic()
        s, h, body = a.post("/v1/objects?format=obj&name=mustard-2&crease_angle_deg=20", other,
                            headers={"Content-Type": "application/octet-stream"})
        took = time.monotonic() - t0
        check("store down: an upload is 503 with Retry-After, not 500",
              s == 503 and "retry-after" in h, f"{s} {h} {body[:300]}")
        check("the 503 names no server path or address",
              b"127.0.0.1" not in body and tmp.encode() not in body, body[:300])
        check(f"the 503 comes within the store's timeout ({took:.1f} s)", took < 15)
        s3.start()
        check("store back: ready again", wait_for(lambda: a.ready() == 200, 15))
        s, _, body = b.get("/v1/objects")
        after = json.loads(body)["objects"] if s == 200 else []
        check("everything acknowledged before is still listed",
              [o["id"] for o in objects_before] == [o["id"] for o in after])
        check("the upload that failed left nothing behind",
              all(o.get("name") != "mustard-2" for o in after))
        s, _, body = b.post("/v1/search", search)
        check("the object stored before the outage is still searchable", s == 200,
              f"{s} {body[:300]}")
        _, raw, lines = results(b, jid)
        check("the first job's results are still all there", whole(lines, 200) and raw == raw_a)
        s, _, body = a.post("/v1/objects?format=obj&name=mustard-2&crease_angle_deg=20", other,
                            headers={"Content-Type": "application/octet-stream"})
        check("the upload retried after the outage is stored", s == 201, f"{s} {body[:200]}")

        m = b.get("/metrics")[2].decode()
        check("metrics: store latency and errors, queue depth, claimed/expired/retried",
              all(k in m for k in ("graspd_store_call_duration_seconds_bucket{backend=\"s3\"",
                                   "graspd_store_errors_total", "graspd_job_queue_depth",
                                   "graspd_job_items_claimed_total", "graspd_job_items_expired_total",
                                   "graspd_job_items_retried_total")))
        # --- shutdown hands back leases ---------------------------------------------
        s, _, body = a.post("/v1/jobs", job_body(50, 1500, mass0=3.0))
        jid4 = json.loads(body).get("id", "")
        q4 = f"SELECT count(*) FROM graspd_items WHERE job_id = '{jid4}'"
        wait_for(lambda: int(pg.sql(q4 + " AND state = 'claimed' AND replica = 'a'")) >= 1,
                 120, 0.02)
        b.stop()
        a.stop()
        check("shutdown hands back every lease it held",
              pg.sql(q4 + " AND state = 'claimed'") == "0", pg.sql(q4 + " AND state = 'claimed'"))
    except Exception as e:  # a broken step is a failure, with what broke
        check("the run completes", False, repr(e))
    finally:
        for r in replicas:
            r.stop()
        s3.stop()
        pg.stop()
        if failed:
            for name in sorted(os.listdir(tmp)):
                if name.endswith(".log"):
                    print(f"--- tail of {name}")
                    with open(os.path.join(tmp, name), "rb") as f:
                        print(f.read()[-3000:].decode(errors="replace"))
        subprocess.run(["rm", "-rf", tmp])
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
