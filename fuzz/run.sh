#!/usr/bin/env bash
# Fuzzes every parser a user's bytes reach (issue 25) with cargo-fuzz and libFuzzer:
# STL, OBJ, PLY, COLLADA, glTF, GLB, URDF, hand descriptions, job manifests, scenes and
# point clouds (fuzz/fuzz_targets/). The property each target checks is in fuzz/src/lib.rs: any bytes
# get an object or a 4xx refusal, within the request timeout and a memory limit.
#
#   bash fuzz/run.sh               # every target for 20 s: CI's smoke run
#   bash fuzz/run.sh 600 stl ply   # these targets for 10 minutes each
#   bash fuzz/run.sh 1800 cloud    # point clouds, which the smoke run leaves out
#
# Seeds come from tests/fixtures, meshes/ and fuzz/seeds/ (STL and PLY converted from the
# built-in OBJ files); the corpora grow under target/fuzz/corpus/, crashes land in
# target/fuzz/artifacts/. A crash, a timeout or an out-of-memory fails the run. Each
# target's executions, corpus and peak memory are printed at its end, and collected in
# target/fuzz/summary.tsv.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-20}
shift || true
# cloud is not in the smoke run: under the sanitizer one reconstruction takes seconds,
# so 20 s explore nothing (8 inputs in 30 s); run it on its own for minutes.
all=(stl obj ply dae gltf glb urdf hand manifest scene)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

target=${CARGO_TARGET_DIR:-$PWD/target}
work=$target/fuzz
tools=$target/tools
mkdir -p "$work"

if ! [ -x "$tools/bin/cargo-fuzz" ]; then
    echo "== cargo install cargo-fuzz"
    cargo install cargo-fuzz --locked --version 0.13.2 --root "$tools"
fi
export PATH="$tools/bin:$PATH"
# cargo-fuzz passes nightly's -Z flags (the sanitizers); the machine has only the stable
# toolchain, which takes them under RUSTC_BOOTSTRAP.
export RUSTC_BOOTSTRAP=1

echo "== seeds"
python3 - "$work/corpus" <<'EOF'
import os, shutil, struct, sys, glob
root = sys.argv[1]
def put(target, path, data=None):
    d = os.path.join(root, target)
    os.makedirs(d, exist_ok=True)
    name = os.path.basename(path)
    if data is None:
        shutil.copyfile(path, os.path.join(d, name))
    else:
        open(os.path.join(d, name), "wb").write(data)
small = lambda p: os.path.getsize(p) <= 64 * 1024
for p in glob.glob("meshes/*.obj") + glob.glob("tests/fixtures/models/**/*.obj", recursive=True):
    if small(p):
        put("obj", p)
for p in glob.glob("tests/fixtures/**/*.dae", recursive=True):
    put("dae", p)
for p in glob.glob("tests/fixtures/**/*.gltf", recursive=True):
    put("gltf", p)
for p in glob.glob("tests/fixtures/**/*.glb", recursive=True):
    put("glb", p)
for p in glob.glob("tests/fixtures/**/*.urdf", recursive=True):
    put("urdf", p)
for t in ("hand", "manifest", "scene"):
    for p in glob.glob(f"fuzz/seeds/{t}/*"):
        put(t, p)
# STL and PLY, ASCII and binary, of the small built-ins.
def obj(path):
    v, f = [], []
    for line in open(path):
        w = line.split()
        if w and w[0] == "v":
            v.append(tuple(float(x) for x in w[1:4]))
        elif w and w[0] == "f":
            idx = [int(x.split("/")[0]) - 1 for x in w[1:]]
            f += [(idx[0], idx[i], idx[i + 1]) for i in range(1, len(idx) - 1)]
    return v, f
for p in ("meshes/box.obj", "meshes/can.obj", "meshes/hex-nut.obj"):
    v, f = obj(p)
    stem = os.path.basename(p)[:-4]
    text = ["solid s"]
    for a, b, c in f:
        text += ["facet normal 0 0 0", "outer loop"]
        text += ["vertex %g %g %g" % v[i] for i in (a, b, c)]
        text += ["endloop", "endfacet"]
    put("stl", stem + "-ascii.stl", ("\n".join(text + ["endsolid s"]) + "\n").encode())
    binary = bytearray(80) + struct.pack("<I", len(f))
    for a, b, c in f:
        binary += struct.pack("<3f", 0, 0, 0)
        for i in (a, b, c):
            binary += struct.pack("<3f", *v[i])
        binary += b"\0\0"
    put("stl", stem + "-binary.stl", bytes(binary))
    head = "ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\n" \
           "property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
    body = "".join("%g %g %g\n" % x for x in v) + "".join("3 %d %d %d\n" % t for t in f)
    put("ply", stem + "-ascii.ply", (head % ("ascii", len(v), len(f)) + body).encode())
    binary = bytearray((head % ("binary_little_endian", len(v), len(f))).encode())
    for x in v:
        binary += struct.pack("<3f", *x)
    for t in f:
        binary += struct.pack("<B3i", 3, *t)
    put("ply", stem + "-binary.ply", bytes(binary))
# Point clouds: the first byte picks the reader (0 PCD, 1 PLY, 2 XYZ). The sides of the
# built-in box, a few hundred points, as each; the real Kinect PCD is too large a seed.
pts = []
for i in range(12):
    for j in range(12):
        u, v = -1 + 2 * i / 11, -1 + 2 * j / 11
        for (x, y, z) in ((u, v, 1), (u, v, -1), (u, 1, v), (u, -1, v), (1, u, v), (-1, u, v)):
            pts.append((0.05 * x, 0.03 * y, 0.02 * z))
xyz = "".join("%g %g %g\n" % p for p in pts)
put("cloud", "box-xyz", b"\x02" + xyz.encode())
pcd = ("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
       "WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(pts), len(pts)))
put("cloud", "box-ascii-pcd", b"\x00" + (pcd + xyz).encode())
binary = bytearray((pcd.replace("ascii", "binary")).encode())
for p in pts:
    binary += struct.pack("<3f", *p)
put("cloud", "box-binary-pcd", b"\x00" + bytes(binary))
ply = ("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n" % len(pts))
put("cloud", "box-ply", b"\x01" + (ply + xyz).encode())
EOF

echo "== cargo fuzz build"
cargo fuzz build --fuzz-dir fuzz --target-dir "$work/build"

summary=$work/summary.tsv
printf 'target\tseconds\texecutions\texec_per_s\tcorpus\tpeak_rss_mb\tslowest_s\tcaught_panics\tresult\n' > "$summary"
failed=0
for t in "${targets[@]}"; do
    echo "== fuzz $t (${seconds} s)"
    mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
    log=$work/$t.log
    # -timeout: the server's request timeout (30 s); -rss_limit_mb: a bound far below
    # the machine's memory that a runaway allocation crosses at once.
    set +e
    cargo fuzz run --fuzz-dir fuzz --target-dir "$work/build" "$t" "$work/corpus/$t" -- \
        -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -max_len=65536 \
        -artifact_prefix="$work/artifacts/$t/" -print_final_stats=1 > "$log" 2>&1
    status=$?
    set -e
    stat() { grep -m1 "^stat::$1:" "$log" | awk '{print $2}'; }
    runs=$(stat number_of_executed_units)
    rss=$(stat peak_rss_mb)
    slowest=$(stat slowest_unit_time_sec)
    # Panics inside a guarded third-party parser, answered 422 (fuzz/src/lib.rs).
    caught=$(grep -c 'panicked at' "$log" || true)
    corpus=$(find "$work/corpus/$t" -type f | wc -l)
    result=ok
    if [ $status -ne 0 ]; then
        result="failed (exit $status): $(ls "$work/artifacts/$t" | head -3 | tr '\n' ' ')"
        failed=1
        tail -40 "$log"
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "$seconds" "${runs:-?}" \
        "$(( ${runs:-0} / (seconds > 0 ? seconds : 1) ))" "$corpus" "${rss:-?}" \
        "${slowest:-?}" "$caught" "$result" >> "$summary"
    echo "   $t: ${runs:-?} executions, corpus $corpus, peak RSS ${rss:-?} MB, slowest input ${slowest:-?} s, $caught caught panics: $result"
done
column -t -s $'\t' "$summary"
exit $failed
