#!/usr/bin/env python3
"""Writes the README's example files (run from the repository root; the files are
committed, so this is only needed to change them):

- examples/cube.stl: a 20 mm cube in millimetres, corner at the origin (binary STL);
- examples/part.stl: an L bracket in millimetres, a 60 x 30 mm plate 5 mm thick with a
  30 mm flange standing on one end (binary STL, closed);
- examples/meshes/body.stl: the cube again, the mesh examples/robot.urdf refers to.
"""
import struct


def stl(path, triangles):
    with open(path, "wb") as f:
        f.write(b"graspd example".ljust(80, b" "))
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            f.write(struct.pack("<3f", 0, 0, 0))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")


def prism(outline, depth):
    """A closed prism: the polygon `outline` (x, z pairs, counter-clockwise seen from
    -y) extruded from y = 0 to y = depth, outward-facing triangles."""
    tris = []
    n = len(outline)
    # Caps as a fan from vertex 0 (the outlines here are star-shaped from it).
    for i in range(1, n - 1):
        a, b, c = outline[0], outline[i], outline[i + 1]
        tris.append(((a[0], 0, a[1]), (b[0], 0, b[1]), (c[0], 0, c[1])))
        tris.append(((a[0], depth, a[1]), (c[0], depth, c[1]), (b[0], depth, b[1])))
    for i in range(n):
        a, b = outline[i], outline[(i + 1) % n]
        p0, p1 = (a[0], 0, a[1]), (b[0], 0, b[1])
        q0, q1 = (a[0], depth, a[1]), (b[0], depth, b[1])
        tris.append((p0, q0, q1))
        tris.append((p0, q1, p1))
    return tris


def main():
    square = [(0, 0), (20, 0), (20, 20), (0, 20)]
    cube = prism(square, 20)
    stl("examples/cube.stl", cube)
    stl("examples/meshes/body.stl", cube)
    # The L from the inside corner (5, 5), so every cap triangle of the fan is inside.
    bracket = [(5, 5), (5, 35), (0, 35), (0, 0), (60, 0), (60, 5)]
    stl("examples/part.stl", prism(bracket, 30))


if __name__ == "__main__":
    main()
