#!/usr/bin/env python3
"""A small graspd client with `requests`: health, the paper's Example (a) through
/v1/evaluate, a grasp search on a built-in, and an object upload.

    pip install requests
    python3 examples/client.py --url http://127.0.0.1:8080          # token from GRASPD_TOKEN
    python3 examples/client.py --upload part.stl --units mm
"""
import argparse
import math
import os
import sys

import requests


class GraspdError(Exception):
    """An RFC 9457 problem answered by graspd."""

    def __init__(self, problem):
        self.problem = problem
        where = problem.get("pointer") or problem.get("parameter") or ""
        super().__init__(f"{problem.get('status')} {problem.get('title')}: {where} {problem.get('detail')}".strip())


class Graspd:
    def __init__(self, url="http://127.0.0.1:8080", token=None, timeout=30):
        self.url = url.rstrip("/")
        self.session = requests.Session()
        self.timeout = timeout
        if token:
            self.session.headers["Authorization"] = f"Bearer {token}"

    def _call(self, method, path, **kw):
        r = self.session.request(method, self.url + path, timeout=self.timeout, **kw)
        if r.headers.get("content-type", "").startswith("application/problem+json"):
            raise GraspdError(r.json())
        r.raise_for_status()
        return r.json()

    def health(self):
        return self._call("GET", "/healthz")

    def evaluate(self, request):
        return self._call("POST", "/v1/evaluate", json=request)

    def search(self, request):
        return self._call("POST", "/v1/search", json=request)

    def objects(self):
        return self._call("GET", "/v1/objects")["objects"]

    def upload(self, path, units="m", name=None):
        fmt = os.path.splitext(path)[1].lstrip(".").lower()
        params = {"format": fmt, "units": units, "name": name or os.path.basename(path)}
        with open(path, "rb") as f:
            return self._call("POST", "/v1/objects", params=params, data=f,
                              headers={"Content-Type": "application/octet-stream"})


def example_a():
    """The paper's Example (a): hex nut, exact hexagon of radius 25 mm, fingers at
    alternate corners, +10 N along z and +1 N m about z, mu = 0.25."""
    r = 0.025
    contacts = []
    for deg in (330, 210, 90):
        a = math.radians(deg)
        n = [math.cos(a), math.sin(a), 0.0]
        contacts.append({"position": [r * n[0], r * n[1], 0.0], "normal": n, "mu": 0.25})
    return {"contacts": contacts, "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--url", default=os.environ.get("GRASPD_URL", "http://127.0.0.1:8080"))
    p.add_argument("--token", default=os.environ.get("GRASPD_TOKEN"))
    p.add_argument("--upload", help="mesh file to upload (.stl, .obj, .ply)")
    p.add_argument("--units", default="m")
    args = p.parse_args()
    g = Graspd(args.url, args.token)

    print("health:", g.health())
    try:
        res = g.evaluate(example_a())
        print("Example (a):", res["status"])
        for i, f in enumerate(res["fingers"], 1):
            F = ", ".join(f"{x:8.4f}" for x in f["force"])
            print(f"  finger {i}: F = ({F}) N  tan phi predicted {f['tan_phi_predicted']:.3f}"
                  f"  actual {f['tan_phi_actual']:.3f}")
        res = g.search({"object": "builtin:unit-sphere", "load": {"force": [0, 0, 1]},
                        "hand": {"fingers": 3, "mu": 0.5},
                        "search": {"candidates": 2000, "seed": 1, "top_k": 3}})
        for grasp in res["grasps"]:
            print(f"  grasp {grasp['rank']}: score {grasp['score']:.3f}, "
                  f"{len(grasp['contacts'])} contacts")
        if args.upload:
            up = g.upload(args.upload, units=args.units)
            print("uploaded:", up["id"], up["triangles"], "triangles")
    except GraspdError as e:
        print("graspd:", e, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
