# Sourced by the suites that drive the graspd binary (tests/curl, tests/scenes,
# tests/viewer, tests/schemathesis).
#
# graspd_start LOG [SERVE ARGS...]: starts `$bin serve --addr 127.0.0.1:0 --json-logs`
# with the arguments given (and the caller's environment, GRASPD_TOKEN included), its
# log in LOG; sets $pid, and $base to the address it listens on. Fails (and leaves
# $base empty) when it does not start within 10 s.
graspd_start() {
    local log=$1 addr
    shift
    "$bin" serve --addr 127.0.0.1:0 --json-logs "$@" 2>"$log" &
    pid=$!
    base=""
    for _ in $(seq 1 200); do
        addr=$(jq -r 'select(.fields.message == "graspd listening") | .fields.addr' "$log" 2>/dev/null | head -1)
        if [ -n "$addr" ]; then base="http://$addr"; return 0; fi
        kill -0 "$pid" 2>/dev/null || return 1
        sleep 0.05
    done
    return 1
}

# graspd_scratch: makes $tmp, a directory removed when the script exits, and stops the
# graspd that graspd_start started ($pid) first if it still runs.
graspd_scratch() {
    tmp=$(mktemp -d)
    pid=""
    trap graspd_cleanup EXIT
}

graspd_cleanup() {
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        wait "$pid" 2>/dev/null
    fi
    rm -rf "$tmp"
}
