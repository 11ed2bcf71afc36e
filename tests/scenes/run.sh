#!/usr/bin/env bash
# The scene checks: starts the graspd binary, asks it for the scenes of a search (a
# parallel jaw, with object_pose; a multi-finger hand), of an evaluation, of a pose
# check and of an object's mesh, writes one more with `graspd search --glb`, then
# validates every .glb with the Khronos glTF validator (npm gltf-validator, pinned in
# package-lock.json), loads it with trimesh (pinned in requirements.txt, in a venv
# this script makes) and imports it with Blender's glTF importer (Debian's blender,
# installed when missing). Last line: "N passed, N failed".
#
#   bash tests/scenes/run.sh        # uses $GRASPD_BIN or <target>/release/graspd
set -u

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}
out=${GRASPD_TEST_LOGS:-$target/test-logs}/scenes
venv=$target/scene-venv

passed=0 failed=0
pass() { passed=$((passed + 1)); echo "ok    $1"; }
fail() { failed=$((failed + 1)); echo "FAIL  $1"; }
finish() { echo "$passed passed, $failed failed"; [ "$failed" -eq 0 ]; exit $?; }

# --- tools -------------------------------------------------------------------
need=()
command -v curl >/dev/null || need+=(curl)
command -v jq >/dev/null || need+=(jq)
command -v npm >/dev/null || need+=(nodejs npm)
command -v blender >/dev/null || need+=(blender)
/usr/bin/python3 -c 'import numpy' 2>/dev/null || need+=(python3-numpy)
if [ ${#need[@]} -gt 0 ]; then
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 &&
        $sudo apt-get install -y -qq --no-install-recommends "${need[@]}" >&2 ||
        { fail "install ${need[*]}"; finish; }
fi
(cd "$here" && npm ci --no-audit --no-fund --silent >&2) || { fail "npm ci"; finish; }
want=$(sha256sum "$here/requirements.txt" | cut -d' ' -f1)
if [ "$(cat "$venv/.requirements" 2>/dev/null)" != "$want" ]; then
    rm -rf "$venv"
    { python3 -m venv "$venv" && "$venv/bin/pip" install -q -r "$here/requirements.txt" >&2 &&
        echo "$want" >"$venv/.requirements"; } || { fail "venv with trimesh"; finish; }
fi
[ -x "$bin" ] || { fail "no graspd binary at $bin"; finish; }

# --- the service -------------------------------------------------------------
. "$here/../lib/graspd.sh"
graspd_scratch
graspd_start "$tmp/log" --data-dir "$tmp/data"
[ -n "$base" ] || { cat "$tmp/log"; fail "graspd did not start"; finish; }

rm -rf "$out" && mkdir -p "$out"
# scene NAME PATH [BODY]: fetches the scene of PATH (POST with BODY) into $out/NAME.glb.
scene() {
    local name=$1 path=$2 body=${3:-}
    local args=(-sS -o "$out/$name.glb" -w '%{http_code} %{content_type}' -H 'accept: model/gltf-binary')
    [ -n "$body" ] && args+=(-H 'content-type: application/json' --data-binary "$body")
    local got
    got=$(curl "${args[@]}" "$base$path")
    if [ "$got" = "200 model/gltf-binary" ]; then pass "scene $name"; else fail "scene $name: $got"; fi
}
jaw='{"object": "builtin:mug", "load": {"mass": 0.3}, "hand": {"gripper": "builtin:robotiq-2f-85"},
      "search": {"candidates": 2000, "seed": 1, "top_k": 5},
      "object_pose": {"frame_id": "table", "position": [0.4, -0.1, 0.75], "quaternion": [0, 0, 0.3826834, 0.9238795]}}'
scene search_jaw /v1/search "$jaw"
scene search_barrett /v1/search '{"object": "builtin:can", "load": {"mass": 0.3},
      "hand": {"gripper": "builtin:barrett-bh8"}, "search": {"candidates": 2000, "seed": 2, "top_k": 3}}'
scene search_points /v1/search '{"object": "builtin:box", "hand": {"fingers": 3, "mu": 0.6},
      "search": {"candidates": 1000, "seed": 1, "top_k": 3}}'
scene evaluate_example_a /v1/evaluate '{"contacts": [
      {"position": [0.021650635094610966, -0.0125, 0.0], "normal": [0.8660254037844386, -0.5, 0.0], "mu": 0.25},
      {"position": [-0.021650635094610966, -0.0125, 0.0], "normal": [-0.8660254037844386, -0.5, 0.0], "mu": 0.25},
      {"position": [0.0, 0.025, 0.0], "normal": [0.0, 1.0, 0.0], "mu": 0.25}],
      "load": {"force": [0, 0, 10], "point": [0, 0, 0], "couple": [0, 0, 1]}}'
scene evaluate_on_mesh /v1/evaluate '{"object": "builtin:can", "contacts": [
      {"position": [0.04, 0, 0.05], "mu": 0.5}, {"position": [-0.04, 0, 0.05], "mu": 0.5}],
      "load": {"force": [0, 0, 3], "point": [0, 0, 0.05], "couple": [0, 0, 0]}}'
pose=$(curl -sS -H 'content-type: application/json' --data-binary "$jaw" "$base/v1/search" |
    jq -c '.grasps[0].pose | {position, quaternion}')
scene evaluate_poses /v1/evaluate "{\"object\": \"builtin:mug\", \"hand\": \"builtin:robotiq-2f-85\",
      \"object_pose\": {\"frame_id\": \"table\", \"position\": [0.4, -0.1, 0.75], \"quaternion\": [0, 0, 0.3826834, 0.9238795]},
      \"load\": {\"mass\": 0.3}, \"poses\": [$pose, {\"position\": [0.4, -0.1, 0.78], \"quaternion\": [0, 0, 0, 1]}]}"
scene mesh_mug /v1/objects/builtin:mug/mesh
if echo "$jaw" | "$bin" search --glb "$out/cli_search.glb" - >/dev/null && [ -s "$out/cli_search.glb" ]; then
    pass "graspd search --glb"
else
    fail "graspd search --glb"
fi

# --- the checks ----------------------------------------------------------------
files=("$out"/*.glb)
if node "$here/validate.mjs" "${files[@]}"; then pass "Khronos glTF validator: 0 errors in ${#files[@]} scenes"
else fail "Khronos glTF validator"; fi
if "$venv/bin/python" "$here/load.py" "${files[@]}"; then pass "trimesh loads ${#files[@]} scenes"
else fail "trimesh"; fi
# Blender runs Debian's Python, not the venv's: keep PYTHONPATH and PYTHONHOME out of it.
if env -u PYTHONPATH -u PYTHONHOME blender -b --factory-startup --python "$here/blender_load.py" \
    -- "${files[@]}" 2>&1 | grep -E '\.glb: '; [ "${PIPESTATUS[0]}" -eq 0 ]; then
    pass "Blender imports ${#files[@]} scenes"
else
    fail "Blender's glTF importer"
fi
echo "scenes kept in $out"
finish
