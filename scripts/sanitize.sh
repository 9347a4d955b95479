#!/usr/bin/env bash
# ASan + UBSan in CI (issue 13, FUZZING.md "Sanitizers"): builds the project's
# input-facing code with -DROPECAGE_SANITIZE=ON in $SAN_BUILD_DIR and runs, under
# the sanitizers, the checked LCM decoding's unit tests (test_wire) and the
# regression corpus of every LCM type, the log framing and the mesh readers
# (ctest fuzz.regress.*). Any sanitizer report fails the run
# (-fno-sanitize-recover, halt_on_error).
#   SAN_TARGETS  extra ctest regex and build targets: "full" builds and runs every unit test
#                and replay (about 30 min on 2 cores; FUZZING.md)
#   JOBS         build jobs (default 2)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SAN_BUILD_DIR:-$ROOT/build-asan}"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DROPECAGE_SANITIZE=ON -DROPECAGE_BUILD_TESTS=ON \
  -DROPECAGE_BUILD_BENCHMARKS=OFF "${LAUNCHER[@]}" >/dev/null
start=$(date +%s)
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
if [ "${SAN_TARGETS:-}" = full ]; then
  cmake --build "$BUILD" -j"${JOBS:-2}"
  regex='.'
else
  targets="test_wire replay_log replay_mesh"
  for t in header_t pose_t depth_frame_t point_cloud_t mesh_t ring_t ring_set_t grasp_t grasp_set_t stage_status_t; do
    targets="$targets replay_lcm_$t"
  done
  cmake --build "$BUILD" -j"${JOBS:-2}" --target $targets
  regex='^(Wire\.|fuzz\.regress\.(lcm_|log$|mesh$))'
fi
echo "sanitize.sh: built in $(( $(date +%s) - start )) s"
ctest --test-dir "$BUILD" --output-on-failure -j"${JOBS:-2}" -R "$regex" --timeout 600
