#!/usr/bin/env bash
# The README's examples run as printed (tests/readme/examples.py), against the graspd
# binary on a free port with a fresh data directory and no token, as a new user runs it.
#
#   bash tests/readme/run.sh            # uses $GRASPD_BIN or <target>/release/graspd
#   bash tests/readme/run.sh --write    # rewrites the printed outputs from the answers
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}
. "$root/tests/lib/graspd.sh"
graspd_scratch
unset GRASPD_TOKEN
if ! graspd_start "$tmp/log" --data-dir "$tmp/data"; then
    echo "graspd did not start:"; tail -5 "$tmp/log"; echo "0 passed, 1 failed"; exit 1
fi
python3 "$here/examples.py" --base "$base" --readme "$root/README.md" "$@"
