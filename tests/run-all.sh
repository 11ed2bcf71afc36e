#!/usr/bin/env bash
# Every test of graspd: `cargo test` (unit, integration, contract, CLI), then the
# curl suite, the scene checks, the viewer's browser suite, the Python client's tests,
# the schemathesis suite and the replicas suite (two replicas on PostgreSQL and S3)
# against the binary those tests built, and a fuzz smoke run of every parser.
#
#   bash tests/run-all.sh             # release build (what CI runs)
#   GRASPD_PROFILE=debug bash tests/run-all.sh   # quicker to compile while developing
set -euo pipefail
cd "$(dirname "$0")/.."

profile=${GRASPD_PROFILE:-release}
target=${CARGO_TARGET_DIR:-$PWD/target}
flags=()
[ "$profile" = release ] && flags+=(--release)

# graspd's own build needs no system library: no bindgen (so no libclang) may appear among
# its normal and build dependencies, on any target.
echo "== the build needs no libclang"
if cargo tree --locked -e normal,build --target all --prefix none | grep -q '^bindgen '; then
    echo "bindgen is a build dependency of graspd (cargo tree -e normal,build -i bindgen):" >&2
    cargo tree --locked -e normal,build --target all -i bindgen >&2
    exit 1
fi

# The tests' system library (libclang for the Qhull oracle's bindings), installed when missing.
source scripts/test-deps.sh

echo "== cargo test ${flags[*]:-}"
rm -rf "$target/problems"
cargo test --locked "${flags[@]}"

# The binary the integration tests ran (cargo test builds it for them) is the one the
# curl suite drives. A separate `cargo build --bin graspd` would compile the dependencies
# again without the dev-dependencies' features: three minutes on a 2-core machine.
bin="$target/$profile/graspd"
if [ ! -x "$bin" ]; then
    echo "== cargo build ${flags[*]:-} --bin graspd"
    cargo build --locked "${flags[@]}" --bin graspd
fi

echo "== curl suite"
GRASPD_BIN="$bin" bash tests/curl/run.sh

# Every problem+json the Rust suites and the curl suite received.
echo "== problem details in plain words"
bash tests/plain-words.sh "$target/problems"

echo "== scenes: Khronos glTF validator, trimesh and Blender"
GRASPD_BIN="$bin" bash tests/scenes/run.sh

echo "== viewer suite (headless Chromium)"
GRASPD_BIN="$bin" bash tests/viewer/run.sh

echo "== Python client (pytest in a venv)"
GRASPD_BIN="$bin" bash clients/python/run.sh

echo "== schemathesis suite"
GRASPD_BIN="$bin" bash tests/schemathesis/run.sh

echo "== replicas suite (PostgreSQL and an S3-compatible server on loopback)"
GRASPD_BIN="$bin" bash tests/replicas/run.sh

# Every parser a user's bytes reach, 20 s each under libFuzzer (a crash fails the run);
# the first run builds the instrumented targets (about 15 minutes on 2 cores).
echo "== fuzz smoke run"
bash fuzz/run.sh 20
