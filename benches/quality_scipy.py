#!/usr/bin/env python3
"""scipy baseline for benches/quality.rs: the Ferrari-Canny L1 epsilon of the same fixed grasp
(three point contacts on a 5 cm sphere, mu 0.5, 8 edges, torque scale 5 cm, moments about an
off-centre centre of mass), with the wrenches built in numpy after graspd's tangent convention
(docs/quality.md) and the hull from scipy.spatial.ConvexHull (Qhull, with Qt as scipy always
adds). Prints the time per grasp, and checks that scipy's epsilon and volume equal graspd's.

    python3 benches/quality_scipy.py [GRASPD_EPSILON GRASPD_VOLUME]
(run through benches/quality_scipy.sh, which passes graspd's numbers)
"""
import sys
import time

import numpy as np
import scipy
from scipy.spatial import ConvexHull

RADIUS = 0.05
MU = 0.5
EDGES = 8
TORQUE_SCALE = RADIUS
REFERENCE = np.array([0.002, -0.001, 0.003])
DIRS = np.array([[1.0, 0.1, 0.2], [-0.5, 0.85, -0.1], [-0.45, -0.8, 0.15]])


def tangents(n, p, ref):
    """t1, t2 of graspd's TANGENT_CONVENTION."""
    r = ref - p
    rt = r - n * n.dot(r)
    if np.linalg.norm(rt) > 1e-6 * np.linalg.norm(r) and np.linalg.norm(rt) > 0:
        t1 = rt / np.linalg.norm(rt)
    else:
        x = np.array([1.0, 0.0, 0.0])
        xt = x - n * n.dot(x)
        if np.linalg.norm(xt) > 1e-6:
            t1 = xt / np.linalg.norm(xt)
        else:
            y = np.array([0.0, 1.0, 0.0])
            yt = y - n * n.dot(y)
            t1 = yt / np.linalg.norm(yt)
    return t1, np.cross(n, t1)


def wrenches():
    angles = 2 * np.pi * np.arange(EDGES) / EDGES
    out = []
    for d in DIRS:
        u = d / np.linalg.norm(d)
        p = u * RADIUS
        n = -u  # inward normal
        t1, t2 = tangents(n, p, REFERENCE)
        f = n + MU * (np.cos(angles)[:, None] * t1 + np.sin(angles)[:, None] * t2)
        t = np.cross(p - REFERENCE, f) / TORQUE_SCALE
        out.append(np.hstack([f, t]))
    return np.vstack(out)


def epsilon(hull):
    offsets = hull.equations[:, -1]
    return float(-offsets.max()) if offsets.max() < 0 else 0.0


def main():
    w = wrenches()
    hull = ConvexHull(w)
    eps, vol = epsilon(hull), float(hull.volume)
    print(f"scipy {scipy.__version__}, numpy {np.__version__}, {len(w)} wrenches, "
          f"{len(hull.equations)} facets")
    print(f"scipy  epsilon {eps:.15e} volume {vol:.15e}")
    ok = True
    if len(sys.argv) == 3:
        ours_eps, ours_vol = float(sys.argv[1]), float(sys.argv[2])
        print(f"graspd epsilon {ours_eps:.15e} volume {ours_vol:.15e}")
        for name, a, b in [("epsilon", eps, ours_eps), ("volume", vol, ours_vol)]:
            rel = abs(a - b) / max(abs(a), abs(b))
            print(f"{name} relative difference {rel:.1e}")
            ok &= rel < 1e-9
    # Per grasp: build the wrenches, the hull (scipy also computes its volume) and epsilon.
    for label, fn in [("wrenches + hull + epsilon", lambda: epsilon(ConvexHull(wrenches()))),
                      ("hull + epsilon (wrenches given)", lambda: epsilon(ConvexHull(w)))]:
        fn()
        n, best = 200, float("inf")
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(n):
                fn()
            best = min(best, (time.perf_counter() - t0) / n)
        print(f"scipy {label}: {best * 1e3:.3f} ms per grasp (best of 5 runs of {n})")
    if not ok:
        print("scipy and graspd disagree")
        sys.exit(1)


if __name__ == "__main__":
    main()
