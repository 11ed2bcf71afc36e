"""Usage: python3 benches/service/robustness_cost.py URL (a running `graspd serve`, run
from the repository root).

The robustness's cost (issue 24): per object, the median `stats.elapsed_ms` of 7
searches (the Robotiq, mu 0.8, 0.2 kg, 10,000 candidates, seed 1, top 5) with
`search.robustness` on (the default) and off, and the top grasp's robustness."""
import json, sys, urllib.request

BASE = sys.argv[1]
ROOT = "tests/fixtures/scans"
SCANS = ["banana_011", "mustard_bottle_006", "power_drill_035", "scissors_037"]

def call(path, body, ctype="application/json"):
    req = urllib.request.Request(BASE + path, data=body, headers={"content-type": ctype})
    with urllib.request.urlopen(req) as r:
        return json.loads(r.read())

def com_of(name):
    vs = [list(map(float, l.split()[1:4])) for l in open(f"{ROOT}/{name}.obj") if l.startswith("v ")]
    return [sum(v[k] for v in vs) / len(vs) for k in range(3)]

objects = [("builtin:box", "builtin:box", {"mass": 0.2})]
for n in SCANS:
    data = open(f"{ROOT}/{n}.obj", "rb").read()
    oid = call(f"/v1/objects?format=obj&name={n}", data, "application/octet-stream")["id"]
    objects.append((n, oid, {"mass": 0.2, "com": com_of(n)}))
print("| object | robustness on | off | on / off | top grasp's robustness |")
print("| --- | --- | --- | --- | --- |")
for name, oid, load in objects:
    medians, top = [], None
    for robust in (True, False):
        req = {"object": oid, "hand": {"gripper": "builtin:robotiq-2f-85", "mu": 0.8}, "load": load,
               "search": {"candidates": 10000, "seed": 1, "top_k": 5, "robustness": robust}}
        times = []
        for _ in range(7):
            a = call("/v1/search", json.dumps(req).encode())
            times.append(a["stats"]["elapsed_ms"])
        if robust and a["grasps"]:
            top = a["grasps"][0].get("robustness")
        medians.append(sorted(times)[3])
    print(f"| {name} | {medians[0]:.1f} ms | {medians[1]:.1f} ms | {medians[0] / medians[1]:.2f}x | {top} |")
