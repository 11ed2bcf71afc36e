#!/usr/bin/env bash
# The schemathesis suite: property-based tests of every operation of openapi.yaml
# against the running service, with every check (`--checks all`): no 5xx, status
# codes, media types, headers and bodies as documented, schema-valid requests accepted
# (positive data) and schema-invalid ones refused (negative data), plus the method,
# auth and resource checks.
#
#   bash tests/schemathesis/run.sh    # uses $GRASPD_BIN or <target>/release/graspd
#
# schemathesis is installed, at the versions pinned in requirements.txt beside this
# script, into a virtual environment of its own under the cargo target directory
# (<target>/schemathesis-venv), made on the first run and reused while its pins match.
# It starts graspd on a free port with a temporary data dir and a token like the curl
# suite, runs schemathesis against the served /openapi.yaml in deterministic mode (the
# same requests every run) and stops graspd.
#
# Settings are in schemathesis.toml beside this script (which statuses count as a
# refusal or an acceptance, and why), hooks.py points half of the schema-valid evaluate
# and search requests at built-in objects and hands so they reach the computation.
# No operation is excluded; one check is, on one operation (see `st` below).
#
# Environment: GRASPD_BIN (the binary), SCHEMATHESIS_EXAMPLES (examples per operation
# and phase, default 100: about a minute on 2 cores), SCHEMATHESIS_SCHEMA (the schema's
# location, default the document $base/openapi.yaml serves; a path to test an edited
# openapi.yaml without rebuilding).
#
# Last line: "N passed, N failed", counting the operations (and the stateful scenarios,
# one more JUnit test case); exits non-zero on any failure.
set -u

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}
examples=${SCHEMATHESIS_EXAMPLES:-100}
venv=$target/schemathesis-venv

die() { echo "$1"; echo "0 passed, 1 failed"; exit 1; }

# --- tools -------------------------------------------------------------------
need=()
command -v curl >/dev/null || need+=(curl)
command -v jq >/dev/null || need+=(jq)
command -v python3 >/dev/null || need+=(python3)
python3 -c 'import venv, ensurepip' 2>/dev/null || need+=(python3-venv)
if [ ${#need[@]} -gt 0 ]; then
    echo "installing ${need[*]} with apt-get" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq "${need[@]}" >&2 \
        || die "cannot install ${need[*]}"
fi
[ -x "$bin" ] || die "no graspd binary at $bin (build it with cargo build --release)"

# --- the pinned schemathesis, in its own venv --------------------------------------
# The venv is reused when it was made from this very requirements.txt.
pins=$(sha256sum "$here/requirements.txt" | cut -d' ' -f1)
if [ ! -x "$venv/bin/schemathesis" ] || [ "$(cat "$venv/.pins" 2>/dev/null)" != "$pins" ]; then
    echo "== installing schemathesis into $venv" >&2
    rm -rf "$venv"
    mkdir -p "$(dirname "$venv")"
    python3 -m venv "$venv" || die "cannot create a venv at $venv"
    "$venv/bin/pip" install -q --disable-pip-version-check --no-deps \
        -r "$here/requirements.txt" >&2 || die "cannot install $here/requirements.txt"
    "$venv/bin/pip" check >&2 || die "the pins of $here/requirements.txt are not complete"
    echo "$pins" >"$venv/.pins"
fi
"$venv/bin/schemathesis" --version

# --- start the service ----------------------------------------------------------
. "$here/../lib/graspd.sh"
graspd_scratch

TOKEN="schemathesis-token"
# The default limits: openapi.yaml states them (search.candidates' maximum is the
# default --max-candidates), and a request over the 30 s request timeout is a 503,
# which fails the run like any other 5xx.
GRASPD_TOKEN=$TOKEN graspd_start "$tmp/log" --data-dir "$tmp/data"
[ -n "$base" ] || { cat "$tmp/log"; die "graspd did not start"; }
echo "graspd at $base (pid $pid)"

# --- schemathesis ------------------------------------------------------------------
# Deterministic: --generation-deterministic derives every example from the schema
# alone (no random seed, no example database), so every run sends the same requests.
# One worker: one request at a time, so no answer is a 429 or 503 from the test's own
# concurrency.
# The served document, saved to a file: loaded from its URL, schemathesis would leave
# out the operation that serves it (GET /openapi.yaml).
location=${SCHEMATHESIS_SCHEMA:-$tmp/openapi.yaml}
if [ -z "${SCHEMATHESIS_SCHEMA:-}" ]; then
    curl -sSf -H "Authorization: Bearer $TOKEN" "$base/openapi.yaml" -o "$location" \
        || die "cannot fetch $base/openapi.yaml"
fi
start=$(date +%s)
# SCHEMATHESIS_SEED=N (by hand, not in CI): random examples from that seed instead of the
# deterministic ones, to look further than the fixed set reaches.
if [ -n "${SCHEMATHESIS_SEED:-}" ]; then
    generation=(--seed "$SCHEMATHESIS_SEED")
else
    generation=(--generation-deterministic)
fi
# st NAME ARGS...: one schemathesis run, its JUnit report in $tmp/junit-NAME.xml.
st() {
    local name=$1; shift
    (
        cd "$tmp" && PYTHONPATH="$here" PYTHONDONTWRITEBYTECODE=1 SCHEMATHESIS_HOOKS=hooks \
            "$venv/bin/schemathesis" --config-file "$here/schemathesis.toml" run "$location" \
            --url "$base" \
            --checks all \
            --continue-on-failure \
            --max-examples "$examples" \
            "${generation[@]}" \
            --workers 1 \
            --request-timeout 60 \
            --header "Authorization: Bearer $TOKEN" \
            --no-color \
            --report junit --report-junit-path "$tmp/junit-$name.xml" "$@"
    )
}
# Every operation but DELETE /v1/jobs/{id} with every check; then that one with every
# check but use_after_free ("deleted resource still available"): it cancels a job,
# which stays, shown with status "cancelled", by design. (schemathesis runs that check
# in its stateful phase whatever the config says of an operation, hence two runs.)
st all --exclude-operation-id jobs_delete
code=$?
st jobs_delete --include-operation-id jobs_delete --exclude-checks use_after_free
code=$(( code | $? ))
echo "schemathesis exited $code after $(( $(date +%s) - start )) s"
# What the requests reached (a fuzzer that only ever hits 404s tests little).
curl -s -H "Authorization: Bearer $TOKEN" "$base/metrics" 2>/dev/null \
    | grep -E '^graspd_(http_requests_total\{route="/v1/(evaluate|search)"|candidates_evaluated_total)' || true

# --- tally ---------------------------------------------------------------------------
# One JUnit test case per operation, and one for the stateful scenarios: passed when it
# has no failure or error.
counts=$(python3 - "$tmp/junit-all.xml" "$tmp/junit-jobs_delete.xml" <<'EOF'
import sys, xml.etree.ElementTree as ET
cases = []
for path in sys.argv[1:]:
    try:
        cases += list(ET.parse(path).getroot().iter("testcase"))
    except Exception as e:
        print(f"no JUnit report {path} ({e})", file=sys.stderr); print("0 1"); sys.exit()
passed = failed = 0
for c in cases:
    bad = [x for x in c if x.tag in ("failure", "error")]
    if bad: failed += 1
    else: passed += 1
print(passed, failed)
EOF
)
read -r passed failed <<<"$counts"

# The service must still be up and must not have logged a panic.
if ! kill -0 "$pid" 2>/dev/null; then echo "graspd died during the run"; failed=$((failed + 1)); fi
if grep -q '"panic"\|panicked' "$tmp/log"; then echo "graspd logged a panic:"; grep 'panic' "$tmp/log" | head -5; failed=$((failed + 1)); fi
if [ "$code" -ne 0 ] && [ "$failed" -eq 0 ]; then failed=1; fi

echo
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
