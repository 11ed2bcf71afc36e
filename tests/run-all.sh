#!/usr/bin/env bash
# Every test of graspd: `cargo test` (unit, integration, contract, CLI), then the
# curl suite against the binary those tests built.
#
#   bash tests/run-all.sh             # release build (what CI runs)
#   GRASPD_PROFILE=debug bash tests/run-all.sh   # quicker to compile while developing
set -euo pipefail
cd "$(dirname "$0")/.."

profile=${GRASPD_PROFILE:-release}
target=${CARGO_TARGET_DIR:-$PWD/target}
flags=()
[ "$profile" = release ] && flags+=(--release)

# qhull-sys (the quality measures' 6-D hulls) generates its bindings with bindgen at build
# time, which needs libclang: Debian's libclang-dev.
if ! dpkg -s libclang-dev >/dev/null 2>&1 && ! ls /usr/lib/llvm-*/lib/libclang.so >/dev/null 2>&1; then
    echo "installing libclang-dev with apt-get" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq libclang-dev >&2
fi

echo "== cargo test ${flags[*]:-}"
cargo test --locked "${flags[@]}"

# The binary the integration tests ran is the one the curl suite drives.
echo "== cargo build ${flags[*]:-} --bin graspd"
cargo build --locked "${flags[@]}" --bin graspd

echo "== curl suite"
GRASPD_BIN="$target/$profile/graspd" bash tests/curl/run.sh
