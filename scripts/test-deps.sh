#!/usr/bin/env bash
# The one system library graspd's *tests* need beyond a Rust toolchain and a C compiler:
# libclang, with which qhull-sys (Qhull, the tests' independent 6-D hull, tests/util/qhull.rs)
# generates its bindings. graspd itself does not link Qhull: `cargo build` needs no libclang.
# Installed with apt-get when missing. Sourced by tests/run-all.sh.
if ! dpkg -s libclang-dev >/dev/null 2>&1 && ! ls /usr/lib/llvm-*/lib/libclang.so >/dev/null 2>&1; then
    echo "installing libclang-dev with apt-get (the tests' qhull-sys bindings need it)" >&2
    if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -qq >&2 && $sudo apt-get install -y -qq libclang-dev >&2
fi
