#!/usr/bin/env bash
# Starts the service on its built-ins from a fresh clone: `cargo run --release -- serve`
# with any arguments given. The build needs a Rust toolchain and a C compiler, nothing else.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cargo run --release --locked -- serve "$@"
