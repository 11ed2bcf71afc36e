#!/usr/bin/env python3
"""A planner's loop with the Python client (clients/python): upload a YCB part, search it
with the Robotiq 2F-85, take the best grasp's pose matrix, check that pose, and print its
MoveIt message.

    pip install ./clients/python
    python3 examples/planner_loop.py --url http://127.0.0.1:8080 \\
        --mesh tests/fixtures/scans/mustard_bottle_006.obj --mass 0.6
"""
import argparse
import json
import sys

import numpy as np

import graspd


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", default="http://127.0.0.1:8080")
    ap.add_argument("--token", default=None)
    ap.add_argument("--mesh", default="tests/fixtures/scans/mustard_bottle_006.obj")
    ap.add_argument("--mass", type=float, default=0.6, help="kg: a mesh has no mass of its own")
    ap.add_argument("--hand", default="builtin:robotiq-2f-85")
    args = ap.parse_args(argv)
    with graspd.Client(args.url, token=args.token) as client:
        part = client.upload_mesh(args.mesh)
        print(f"uploaded {args.mesh}: {part['id']} ({part['report']['triangle_count']} triangles)")
        load = {"mass": args.mass}
        if part["com"] is None:
            # A scan is an open surface with no volume to take a centre of mass from: the
            # middle of its bounding box stands in (a planner would know better).
            lo, hi = np.array(part["report"]["bbox_min"]), np.array(part["report"]["bbox_max"])
            load["com"] = ((lo + hi) / 2).tolist()
        result = client.search(part["id"], args.hand, load=load, search={"candidates": 4000, "seed": 1, "top_k": 5})
        if not result.grasps:
            print(f"no grasp: {result.hint}")
            return 1
        best = result.grasps[0]
        tcp = best.pose.matrix()
        print(f"best of {len(result.grasps)}: score {best.score:.3f}, width {best.width * 1000:.1f} mm, "
              f"epsilon {best.quality['epsilon']:.4f}, robustness {best.robustness}")
        print("T_frame_tcp =\n" + np.array2string(tcp, precision=4, suppress_small=True))
        # The planner would move there; first it asks whether the pose holds as it will be sent.
        verdict = client.check_poses(part["id"], args.hand, [best.raw["pose"]], load=load).results[0]
        print(f"pose check: {verdict['status']}" + (f" ({verdict['reason']})" if verdict.get("reason") else ""))
        print(json.dumps(best.moveit, indent=2))
        return 0 if verdict["status"] == "ok" else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except graspd.ProblemError as e:
        print(f"graspd refused: {e}", file=sys.stderr)
        sys.exit(2)
