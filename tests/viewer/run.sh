#!/usr/bin/env bash
# The viewer suite: starts the graspd release binary on a free port with a temporary data
# dir and a token, then drives GET /viewer in headless Chromium (puppeteer-core, SwiftShader
# WebGL) with viewer.test.mjs: a search on builtin:mug, the grasp list, the picture, the
# selection, the numbers, no console errors. The screenshot goes to
# ${GRASPD_TEST_LOGS:-<target>/test-logs}/viewer.png.
#
#   bash tests/viewer/run.sh                 # uses $GRASPD_BIN or <target>/release/graspd
#   bash tests/viewer/run.sh --update-docs   # also writes docs/viewer.png
#
# Installs Debian's chromium with apt-get when missing, and puppeteer-core with `npm ci`
# (node_modules under tests/viewer; no browser download). Last line: "N passed, N failed";
# exits non-zero on any failure.
set -u

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}
logs=${GRASPD_TEST_LOGS:-$target/test-logs}
chromium=${CHROMIUM:-/usr/bin/chromium}
doc_png=""
[ "${1:-}" = "--update-docs" ] && doc_png="$root/docs/viewer.png"

die() { echo "$1"; echo "0 passed, 1 failed"; exit 1; }

# --- tools -------------------------------------------------------------------
if [ ! -x "$chromium" ]; then
    echo "installing chromium with apt-get" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    { $sudo apt-get update -qq && DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium; } >&2 \
        || die "cannot install chromium"
fi
command -v node >/dev/null && command -v npm >/dev/null || die "node and npm are needed (node 18 or later)"
if ! command -v jq >/dev/null; then
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    { $sudo apt-get update -qq && $sudo apt-get install -y -qq jq; } >&2 || die "cannot install jq"
fi
[ -x "$bin" ] || die "no graspd binary at $bin (build it with cargo build --release)"
if [ ! -d "$here/node_modules/puppeteer-core" ] || [ "$here/package-lock.json" -nt "$here/node_modules/.package-lock.json" ]; then
    (cd "$here" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >&2) || die "npm ci failed"
fi
mkdir -p "$logs"

# --- start the service ------------------------------------------------------------
. "$root/tests/lib/graspd.sh"
graspd_scratch

TOKEN="viewer-suite-token"
GRASPD_TOKEN=$TOKEN graspd_start "$tmp/log" --data-dir "$tmp/data"
[ -n "$base" ] || { cat "$tmp/log"; die "graspd did not start"; }
echo "graspd at $base (pid $pid)"

# --- the browser ---------------------------------------------------------------------
GRASPD_URL=$base GRASPD_TOKEN=$TOKEN VIEWER_LOGS=$logs VIEWER_DOC_PNG=$doc_png CHROMIUM=$chromium \
    node "$here/viewer.test.mjs" | tee "$tmp/out"
rc=${PIPESTATUS[0]}
if ! tail -1 "$tmp/out" | grep -Eq '^[0-9]+ passed, [0-9]+ failed$'; then
    echo "0 passed, 1 failed"
    exit 1
fi
exit "$rc"
