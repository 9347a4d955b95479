#!/usr/bin/env bash
# ASan + UBSan in CI (issue 13, FUZZING.md "Sanitizers"): a Debug build with
# -DROPECAGE_SANITIZE=ON in $SAN_BUILD_DIR of the unit tests of the modules that
# parse or decode input and of the algorithm modules, and the replays of the
# regression corpus, run under the sanitizers. Any sanitizer report fails the run
# (-fno-sanitize-recover, halt_on_error).
#   default ("ci")  test_core test_topology test_rings test_grasp test_sensing test_transport
#                   test_wire test_reconstruct test_pipeline test_report and the replays of
#                   every LCM type, the log framing, the mesh, PCD, PLY cloud, depth PNG and YAML readers
#                   (15–20 min cold on 2 cores; FUZZING.md). Left out: the tools and their
#                   shell tests (FUZZING.md says why).
#   SAN_TARGETS=full  builds and runs everything (~25 min cold on 2 cores)
#   JOBS            build and test jobs (default 2)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SAN_BUILD_DIR:-$ROOT/build-asan}"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
full=0
[ "${SAN_TARGETS:-ci}" = full ] && full=1
# The CI set names the plugins its tests load (ROPECAGE_PLUGIN_DEPS=OFF), so it
# builds no executable or plugin its tests do not run.
plugin_deps=ON
[ $full = 1 ] || plugin_deps=OFF
cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DROPECAGE_SANITIZE=ON -DROPECAGE_BUILD_TESTS=ON \
  -DROPECAGE_TEST_HOOKS=ON -DROPECAGE_BUILD_BENCHMARKS=OFF -DROPECAGE_PLUGIN_DEPS=$plugin_deps "${LAUNCHER[@]}" >/dev/null
start=$(date +%s)
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside prebuilt libraries only (PCL's Poisson); each entry says why.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}"
if [ $full = 1 ]; then
  cmake --build "$BUILD" -j"${JOBS:-2}"
  select=()
else
  # Every test is labelled with its binary (ctest -L), so the list below is both
  # what is built and what is run.
  binaries="test_core test_topology test_rings test_grasp test_sensing test_transport test_wire"
  binaries="$binaries test_reconstruct test_pipeline test_report"
  binaries="$binaries replay_log replay_mesh replay_pcd replay_ply_cloud replay_depth_png replay_yaml"
  for t in header_t pose_t depth_frame_t point_cloud_t mesh_t ring_t ring_set_t grasp_t grasp_set_t stage_status_t; do
    binaries="$binaries replay_lcm_$t"
  done
  plugins="ropecage_field_solvers ropecage_grippers ropecage_fcl_checker"
  plugins="$plugins ropecage_pcl_poisson ropecage_open3d_poisson ropecage_views_frontend"
  cmake --build "$BUILD" -j"${JOBS:-2}" --target $binaries $plugins
  select=(-L "^($(echo $binaries | tr ' ' '|'))\$")
fi
built=$(date +%s)
echo "sanitize.sh: built in $(( built - start )) s"
ctest --test-dir "$BUILD" --output-on-failure -j"${JOBS:-2}" "${select[@]}" --timeout 600
echo "sanitize.sh: tests ran in $(( $(date +%s) - built )) s"
