#!/usr/bin/env python3
"""A batch job over a directory of meshes with the Python client (clients/python): upload
each mesh, submit one job that searches every part with every hand (one item each, with
the part's own load), follow it with a progress bar, and print the best score a part and
hand.

    pip install ./clients/python
    python3 examples/batch_dir.py --url http://127.0.0.1:8080 tests/fixtures/scans --mass 0.3
"""
import argparse
import sys
import time
from pathlib import Path

import graspd

MESHES = {".stl", ".obj", ".ply", ".dae", ".glb"}


def bar(done, total, width=30):
    filled = int(width * done / total) if total else width
    return f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("directory")
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--token", default=None)
    ap.add_argument("--mass", type=float, default=0.3)
    ap.add_argument("--hands", nargs="+", default=["builtin:robotiq-2f-85", "builtin:franka-hand"])
    ap.add_argument("--candidates", type=int, default=2000)
    ap.add_argument("--units", default="m", help="the meshes' length unit (m, mm, ...)")
    args = ap.parse_args(argv)
    paths = sorted(p for p in Path(args.directory).iterdir() if p.suffix.lower() in MESHES)
    if not paths:
        print(f"no meshes in {args.directory}", file=sys.stderr)
        return 2
    with graspd.Client(args.url, token=args.token) as client:
        ids, items = {}, []
        for p in paths:
            part = client.upload_mesh(p, units=args.units)
            ids[part["id"]] = p.name
            load = {"mass": args.mass}
            if part["com"] is None:
                # An open scan has no volume for a centre of mass: its bounding box's middle.
                lo, hi = part["report"]["bbox_min"], part["report"]["bbox_max"]
                load["com"] = [(a + b) / 2 for a, b in zip(lo, hi)]
            for hand in args.hands:
                items.append({"search": {"object": part["id"], "hand": {"gripper": hand}, "load": load,
                                         "search": {"candidates": args.candidates, "seed": 1, "top_k": 3}}})
        job = client.submit_job({"items": items})
        while job.refresh().finished_ok is None:
            print("\r" + bar(job.done, job.total), end="", file=sys.stderr, flush=True)
            time.sleep(0.2)
        print("\r" + bar(job.done, job.total), file=sys.stderr)
        best = {}
        for line in job.results():
            req = line["request"]
            key = (ids.get(req["object"], req["object"]), req["hand"]["gripper"])
            grasps = line.get("response", {}).get("grasps", [])
            best[key] = grasps[0]["score"] if grasps else None
        for (part, hand), score in sorted(best.items()):
            print(f"{part:32} {hand:24} {'no grasp' if score is None else f'{score:.3f}'}")
        return 0 if job.status == "done" and job.failed == 0 else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except graspd.ProblemError as e:
        print(f"graspd refused: {e}", file=sys.stderr)
        sys.exit(2)
