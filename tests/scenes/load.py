"""Loads each .glb given with trimesh, as a Python planner would, and checks what it
finds: the object's mesh, and for a search scene one node per grasp."""
import json
import sys

import trimesh

failed = 0
for path in sys.argv[1:]:
    scene = trimesh.load(path, force="scene")
    names = set(scene.graph.nodes)
    meshes = [g for g in scene.geometry.values() if isinstance(g, trimesh.Trimesh)]
    problems = []
    if not meshes:
        problems.append("no triangle mesh")
    if "object" not in names and "contact_set" not in names:
        problems.append("neither an object nor a contact set")
    if "search" in path:
        grasps = sorted(n for n in names if n.startswith("grasp_") and n[6:].isdigit())
        if not grasps:
            problems.append("no grasp_<rank> node")
    print(f"{path}: {len(meshes)} meshes, {len(names)} nodes"
          + (f": {'; '.join(problems)}" if problems else ""))
    failed += bool(problems)
sys.exit(1 if failed else 0)
