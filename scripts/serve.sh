#!/usr/bin/env bash
# Starts the service on its built-ins from a fresh clone: the build's system library
# (scripts/build-deps.sh), then `cargo run --release -- serve` with any arguments given.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/build-deps.sh
exec cargo run --release --locked -- serve "$@"
