"""Imports each .glb given with Blender's own glTF importer (run by tests/scenes/run.sh:
`blender -b --factory-startup --python blender_load.py -- FILES`) and checks that the
object's mesh and, for a search scene, the grasp nodes arrive."""
import sys

import bpy

failed = 0
for path in sys.argv[sys.argv.index("--") + 1:]:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        # "SMOOTH": Debian's Blender 3.4 importer fails in its default "NORMALS" shading
        # guess on numpy >= 1.24 (np.bool); the file is the same either way.
        bpy.ops.import_scene.gltf(filepath=path, import_shading="SMOOTH")
    except Exception as e:  # the importer raises RuntimeError with its traceback
        print(f"{path}: import failed: {str(e).splitlines()[-1]}")
        failed += 1
        continue
    names = {o.name for o in bpy.data.objects}
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    problems = []
    if not meshes:
        problems.append("no mesh")
    if "search" in path and "grasp_1" not in names:
        problems.append("no grasp_1")
    print(f"{path}: {len(bpy.data.objects)} objects, {len(meshes)} meshes"
          + (f": {'; '.join(problems)}" if problems else ""))
    failed += bool(problems)
sys.exit(1 if failed else 0)
