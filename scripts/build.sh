#!/usr/bin/env bash
# Configures and builds ropecage in Release (build dir: $BUILD_DIR, default build/).
# Extra arguments go to cmake's configure step, e.g. -DROPECAGE_BUILD_BENCHMARKS=ON.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
JOBS="${JOBS:-2}"
LAUNCHER=()
# ccache, when installed, makes rebuilds (and builds of other checkouts) cheap; CI does not need it.
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}" "$@"
cmake --build "$BUILD_DIR" -j"$JOBS"
