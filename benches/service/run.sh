#!/usr/bin/env bash
# Service figures for BENCHMARKS.md `## Service`, against the release binary:
# start to /readyz, idle RSS, /v1/evaluate (3 fingers) at 32 connections,
# /v1/search (1,000 candidates) at 8 connections, and /healthz latency during load.
#
#   cargo build --release && bash benches/service/run.sh [SECONDS]
#
# Needs wrk (apt-get install wrk). Traffic goes to 127.0.0.1 only; every run is
# bounded by SECONDS (default 30).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${GRASPD_BIN:-${CARGO_TARGET_DIR:-$root/target}/release/graspd}
secs=${1:-30}
command -v wrk >/dev/null || { echo "needs wrk: apt-get install wrk"; exit 1; }
tmp=$(mktemp -d)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
base="http://127.0.0.1:$port"

t0=$(date +%s%N)
"$bin" serve --addr "127.0.0.1:$port" --data-dir "$tmp/data" 2>"$tmp/log" &
pid=$!
trap 'kill -TERM $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$tmp"' EXIT
until curl -fs -o /dev/null "$base/readyz"; do sleep 0.002; done
t1=$(date +%s%N)
echo "start to /readyz: $(( (t1 - t0) / 1000000 )) ms"
sleep 1
echo "idle RSS: $(awk '/VmRSS/ {print $2, $3}' /proc/$pid/status)"

probe() { # /healthz every 100 ms while wrk runs; prints the slowest answer
    local end=$(( $(date +%s) + secs )) out=$tmp/probe.$1
    : > "$out"
    while [ "$(date +%s)" -lt "$end" ]; do
        curl -s -o /dev/null -w '%{http_code} %{time_total}\n' "$base/healthz" >> "$out"
        sleep 0.1
    done
    sort -k2 -g "$out" | tail -1 | awk -v n="$(wc -l < "$out")" \
        '{ printf "slowest of %d /healthz probes during the run: %.1f ms (status %s)\n", n, $2 * 1000, $1 }'
}

echo "== /v1/evaluate, 3 fingers, 32 connections, ${secs} s"
probe evaluate & ppid=$!
wrk -t2 -c32 -d"${secs}s" --latency -s "$here/evaluate.lua" "$base/v1/evaluate"
wait $ppid
echo "== /v1/search, 1000 candidates, 8 connections, ${secs} s"
probe search & ppid=$!
wrk -t2 -c8 -d"${secs}s" --latency --timeout 10s -s "$here/search.lua" "$base/v1/search"
wait $ppid
echo "RSS after load: $(awk '/VmRSS/ {print $2, $3}' /proc/$pid/status)"
grep -c '"level":"ERROR"\|ERROR' "$tmp/log" | sed 's/^/error log lines: /' || true
