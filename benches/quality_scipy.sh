#!/usr/bin/env bash
# The scipy baseline of benches/quality.rs: scipy.spatial.ConvexHull computing the same
# epsilon of the same 3 x 8 wrench set. Creates its own venv (pinned numpy and scipy from
# PyPI) on first use, prints graspd's epsilon and volume for the grasp beside scipy's (and
# fails if they differ), then the time per grasp of both, measured alike in the same run.
#
#     bash benches/quality_scipy.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=benches/.venv-quality
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install -q numpy==2.3.5 scipy==1.16.3
fi
out=$(cargo run -q --release --locked --example quality_fixed)
grep '^graspd .*per grasp' <<<"$out"
ours=$(sed -n 's/^graspd epsilon \([^ ]*\) volume \([^ ]*\)$/\1 \2/p' <<<"$out")
# OPENBLAS_CORETYPE (set on some machines here) slows numpy; unset it for this run only.
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$venv/bin/python" benches/quality_scipy.py $ours
