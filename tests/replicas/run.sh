#!/usr/bin/env bash
# The replicas suite: two graspd replicas sharing a real S3-compatible store (s3s-fs,
# file-backed, built with cargo) and a real PostgreSQL (the distribution's server,
# initdb + pg_ctl in a temporary directory), all on loopback. tests/replicas/replicas.py
# starts and stops the servers and says what it checks.
#
#   bash tests/replicas/run.sh        # uses $GRASPD_BIN or <target>/release/graspd
#
# Installs what is missing: Debian's postgresql package, and s3s-fs (pinned) into
# <target>/s3s-fs. Last line: "N passed, N failed"; exits non-zero on any failure.
set -u

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
bin=${GRASPD_BIN:-$target/release/graspd}
S3S_VERSION=0.14.1

fail() { echo "$1"; echo "0 passed, 1 failed"; exit 1; }
[ -x "$bin" ] || fail "no graspd binary at $bin (build it with cargo build --release)"
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi

# --- PostgreSQL: the distribution's server -------------------------------------------
pgbin=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
if [ -z "$pgbin" ] || [ ! -x "$pgbin/initdb" ]; then
    echo "installing postgresql with apt-get" >&2
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq postgresql >&2 \
        || fail "cannot install postgresql"
    pgbin=$(ls -d /usr/lib/postgresql/*/bin | sort -V | tail -1)
fi
# initdb refuses to run as root: the server runs as the package's own user.
run_as=""
if [ "$(id -u)" -eq 0 ]; then
    id postgres >/dev/null 2>&1 || useradd --system --no-create-home postgres
    run_as=postgres
fi

# --- the S3-compatible server: s3s-fs, built once into the target dir -----------------
s3s="$target/s3s-fs/bin/s3s-fs"
if [ ! -x "$s3s" ] || ! "$s3s" --version 2>/dev/null | grep -q "$S3S_VERSION"; then
    echo "building s3s-fs $S3S_VERSION (cargo install, about 3 min on 2 cores)" >&2
    CARGO_TARGET_DIR="$target/s3s-build" cargo install --quiet --locked \
        s3s-fs --version "$S3S_VERSION" --features binary --root "$target/s3s-fs" >&2 \
        || fail "cannot build s3s-fs"
fi

exec python3 "$here/replicas.py" --bin "$bin" --pgbin "$pgbin" --s3 "$s3s" --run-as "$run_as"
