"""Usage: python3 benches/service/pads_before_after.py OLD_URL NEW_URL (two running
`graspd serve`s, e.g. of commit d27d5d8 and of HEAD, with empty data directories).

Before/after table for issue 24: per object, the top-5 mean robustness (200 perturbed
poses through the NEW pose check), the share of top-5 pads with overlap >= 0.5 (the new
pose check at the returned pose), and the search time (elapsed_ms)."""
import json, math, random, sys, urllib.request

OLD, NEW = sys.argv[1], sys.argv[2]
ROOT = "tests/fixtures/scans"  # run from the repository root
SCANS = ["banana_011", "mustard_bottle_006", "power_drill_035", "scissors_037"]

def call(base, path, body=None, ctype="application/json"):
    req = urllib.request.Request(base + path, data=body, headers={"content-type": ctype} if body is not None else {})
    with urllib.request.urlopen(req) as r:
        return json.loads(r.read())

def upload(base, name):
    data = open(f"{ROOT}/{name}.obj", "rb").read()
    return call(base, f"/v1/objects?format=obj&name={name}", data, "application/octet-stream")["id"]

def com_of(name):
    vs = [list(map(float, l.split()[1:4])) for l in open(f"{ROOT}/{name}.obj") if l.startswith("v ")]
    return [sum(v[k] for v in vs) / len(vs) for k in range(3)]

def qmul(a, b):
    ax, ay, az, aw = a; bx, by, bz, bw = b
    return [aw*bx + ax*bw + ay*bz - az*by, aw*by - ax*bz + ay*bw + az*bx, aw*bz + ax*by - ay*bx + az*bw, aw*bw - ax*bx - ay*by - az*bz]

def rotate(q, v):
    p = qmul(qmul(q, [v[0], v[1], v[2], 0.0]), [-q[0], -q[1], -q[2], q[3]])
    return p[:3]

def perturbed(pose, rng):
    d = [rng.gauss(0, 0.002) for _ in range(3)]
    w = [rng.gauss(0, math.radians(2)) for _ in range(3)]
    a = math.sqrt(sum(x*x for x in w))
    s = math.sin(a / 2) / a if a > 0 else 0.5
    e = [w[0]*s, w[1]*s, w[2]*s, math.cos(a / 2)]
    q = pose["quaternion"]
    off = rotate(q, d)
    return {"position": [pose["position"][k] + off[k] for k in range(3)], "quaternion": qmul(q, e)}

rows = []
objects = [("box", "builtin:box", "builtin:box", None)]
for n in SCANS:
    objects.append((n, upload(OLD, n), upload(NEW, n), com_of(n)))
for name, old_id, new_id, com in objects:
    load = {"mass": 0.2} if com is None else {"mass": 0.2, "com": com}
    row = [name]
    for base, oid in [(OLD, old_id), (NEW, new_id)]:
        req = {"object": oid, "hand": {"gripper": "builtin:robotiq-2f-85", "mu": 0.8}, "load": load,
               "search": {"candidates": 10000, "seed": 1, "top_k": 5}}
        times = []
        for _ in range(5):
            a = call(base, "/v1/search", json.dumps(req).encode())
            times.append(a["stats"]["elapsed_ms"])
        grasps = a["grasps"]
        rob, over, pads = [], 0, 0
        for k, g in enumerate(grasps):
            pose = {"position": g["pose"]["position"], "quaternion": g["pose"]["quaternion"]}
            rng = random.Random(1000 + k)
            poses = [perturbed(pose, rng) for _ in range(200)]
            check = {"object": new_id, "hand": "builtin:robotiq-2f-85", "mu": 0.8, "load": load, "poses": poses}
            r = call(NEW, "/v1/evaluate", json.dumps(check).encode())
            rob.append(sum(1 for x in r["results"] if x["status"] == "ok") / 200)
            at = call(NEW, "/v1/evaluate", json.dumps({**check, "poses": [pose], "min_pad_overlap": 0}).encode())
            for c in at["results"][0]["contacts"]:
                pads += 1
                if c.get("patch") and c["patch"]["overlap"] >= 0.5:
                    over += 1
        times.sort()
        row += [sum(rob) / max(len(rob), 1), over / max(pads, 1), times[2], len(grasps)]
    rows.append(row)
print("| object | top-5 robustness before | after | pads with overlap >= 0.5 before | after | search before (ms) | after (ms) |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for r in rows:
    print(f"| {r[0]} | {r[1]:.3f} | {r[5]:.3f} | {r[2]:.2f} | {r[6]:.2f} | {r[3]:.1f} | {r[7]:.1f} |")
