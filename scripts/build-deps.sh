#!/usr/bin/env bash
# The one system library graspd's build needs beyond a Rust toolchain: libclang, with which
# qhull-sys (the 6-D hulls of the quality measures) generates its bindings. Installed with
# apt-get when missing. Sourced by scripts/serve.sh and tests/run-all.sh.
if ! dpkg -s libclang-dev >/dev/null 2>&1 && ! ls /usr/lib/llvm-*/lib/libclang.so >/dev/null 2>&1; then
    echo "installing libclang-dev with apt-get (qhull-sys's bindings need it)" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq libclang-dev >&2
fi
