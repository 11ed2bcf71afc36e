#!/usr/bin/env bash
# Where a search's time goes, by stage (issue 29): perf samples one criterion benchmark
# of benches/search.rs for a few seconds, and stages.py attributes each sample to the
# stage of the graspd function nearest the sampled instruction on its call stack (the
# library code a stage calls, nalgebra, parry, rayon's work, counts as that stage's).
#
#   bash benches/profile/stages.sh "search/10k_candidates_3_fingers_40k_tris_top10$"
#   bash benches/profile/stages.sh "hand_search/same_with_quality_on_the_returned_grasps"
#
# Needs perf (linux-perf) with permission to sample (perf_event_paranoid <= 1, or root).
set -euo pipefail
filter=${1:?usage: stages.sh BENCH_FILTER [SECONDS]}
seconds=${2:-6}
cd "$(dirname "$0")/../.."
bin=$(cargo bench --bench search --no-run --message-format=json 2>/dev/null |
    python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "search":
        print(m["executable"])')
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
perf record -q -F 1999 -g --call-graph dwarf,16384 -o "$out/perf.data" -- \
    "$bin" --bench --profile-time "$seconds" "$filter" >/dev/null 2>&1
perf script -i "$out/perf.data" -F comm,tid,ip,sym 2>/dev/null | python3 benches/profile/stages.py
