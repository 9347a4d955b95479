#!/usr/bin/env bash
# The README's test command: installs dependencies, builds in Release and runs every test,
# then fuzzes every harness (each LCM decoder, the log framing, the mesh, PCD, PLY-cloud, depth-PNG and YAML
# readers) for FUZZ_SECONDS (default 20) each with a fixed seed (scripts/fuzz.sh, clang;
# FUZZING.md; RC_SKIP_FUZZ=1 skips it), and runs the unit tests of
# core, topology, rings, grasp, sensing, transport, reconstruct, the stages and the report, the
# checked decoding's tests and the regression corpus (LCM, log, mesh, PCD, PLY cloud, depth PNG, YAML) under
# ASan + UBSan (scripts/sanitize.sh, 15–20 min cold on 2 cores; RC_SKIP_SANITIZE=1 skips it). The Release build has the test hooks
# (-DROPECAGE_TEST_HOOKS=ON) the crash test tests/two_hosts.sh needs.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh" -DROPECAGE_BUILD_TESTS=ON -DROPECAGE_TEST_HOOKS=ON -DROPECAGE_BUILD_BENCHMARKS=OFF
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"${JOBS:-2}" --timeout 900
if [ "${RC_SKIP_FUZZ:-0}" != 1 ]; then
  FUZZ_SECONDS="${FUZZ_SECONDS:-20}" "$ROOT/scripts/fuzz.sh"
fi
if [ "${RC_SKIP_SANITIZE:-0}" != 1 ]; then
  "$ROOT/scripts/sanitize.sh"
fi
