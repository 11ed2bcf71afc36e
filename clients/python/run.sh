#!/usr/bin/env bash
# The Python client's tests (clients/python/tests) against the real graspd binary: makes a
# venv under the target directory (once per requirements.txt), installs the client into
# it with `pip install ./clients/python` as a user would, and runs pytest. The tests start
# the binary themselves ($GRASPD_BIN or <target>/release/graspd) on a free port.
#
#   bash clients/python/run.sh
#
# Last line: "N passed, N failed"; exits non-zero on any failure.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
export GRASPD_BIN=${GRASPD_BIN:-$target/release/graspd}
venv=$target/python-client-venv

die() { echo "$1"; echo "0 passed, 1 failed"; exit 1; }
[ -x "$GRASPD_BIN" ] || die "no graspd binary at $GRASPD_BIN (build it with cargo build --release)"
want=$(sha256sum "$here/tests/requirements.txt" | cut -d' ' -f1)
if [ "$(cat "$venv/.requirements" 2>/dev/null)" != "$want" ]; then
    rm -rf "$venv"
    { python3 -m venv "$venv" && "$venv/bin/pip" install -q -r "$here/tests/requirements.txt" >&2 &&
        echo "$want" >"$venv/.requirements"; } || die "cannot make the venv"
fi
"$venv/bin/pip" install -q --force-reinstall --no-deps "$here" >&2 || die "pip install ./clients/python failed"
# Run from elsewhere, so the tests import the installed package, not the source folder.
cd "$target"
out=$("$venv/bin/python" -m pytest -q -p no:cacheprovider "$here/tests" 2>&1)
rc=$?
echo "$out"
passed=$(echo "$out" | grep -oE '[0-9]+ passed' | tail -1 | cut -d' ' -f1)
failed=$(echo "$out" | grep -oE '[0-9]+ (failed|error)' | awk '{s+=$1} END {print s+0}')
echo "${passed:-0} passed, ${failed:-0} failed"
[ "$rc" -eq 0 ] && [ "${failed:-0}" -eq 0 ]
