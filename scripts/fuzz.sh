#!/usr/bin/env bash
# Fuzzing in CI mode: builds the libFuzzer harnesses of fuzz/ with Debian's
# clang (-DROPECAGE_FUZZ=ON: -fsanitize=fuzzer,address,undefined) in
# $FUZZ_BUILD_DIR, then runs each for $FUZZ_SECONDS seconds on a corpus
# seeded from fuzz/regress/<name>/ (and datasets/ where the format fits).
# Prints one line per harness (executions, new coverage, findings) and exits
# 1 when any harness found a crash, a leak, a sanitizer report or an
# uncaught exception (the input is kept in $FUZZ_BUILD_DIR/artifacts/<name>/).
#   FUZZ_SECONDS   seconds per harness (default 25)
#   FUZZ_TARGETS   harness names (default and "all": every LCM type, the log, mesh, depth_png, pcd, ply_cloud, yaml —
#                  mesh/depth_png/pcd/ply_cloud need core and sensing built with clang, yaml every library the
#                  tools' YAML readers live in; a pcd or ply_cloud finding is a crash a user's file can cause through
#                  PCL's parser, so it fails CI like any other)
#   FUZZ_SEED      libFuzzer's -seed (default 1: a fixed seed, though it does not make two runs explore the
#                  same inputs — coverage depends on addresses, see FUZZING.md; 0 = a random seed, for
#                  exploration by hand, whose findings join fuzz/regress/ and FUZZING.md)
#   JOBS           build jobs (default 2)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH="${FUZZ_SECONDS:-25}"
LCM_TYPES="header_t pose_t depth_frame_t point_cloud_t mesh_t ring_t ring_set_t grasp_t grasp_set_t stage_status_t"
LIGHT=""
for t in $LCM_TYPES; do LIGHT="$LIGHT lcm_$t"; done
LIGHT="$LIGHT log mesh depth_png pcd ply_cloud yaml"
TARGETS="${FUZZ_TARGETS:-$LIGHT}"
[ "$TARGETS" = "all" ] && TARGETS="$LIGHT"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (scripts/install-deps.sh installs clang)" >&2; exit 2; }
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROPECAGE_FUZZ=ON \
  -DROPECAGE_BUILD_TESTS=OFF -DROPECAGE_BUILD_BENCHMARKS=OFF "${LAUNCHER[@]}" >/dev/null
build_start=$(date +%s)
cmake --build "$BUILD" -j"${JOBS:-2}" --target $(for t in $TARGETS; do printf 'fuzz_%s ' "$t"; done)
echo "fuzz.sh: built $(echo $TARGETS | wc -w) harness(es) in $(( $(date +%s) - build_start )) s"

seeds() {  # seed files of a harness besides its regression corpus
  case "$1" in
    log) ls "$ROOT"/datasets/logs/*.lcmlog 2>/dev/null | head -2 ;;
    pcd) echo "$ROOT/datasets/clouds/cup.pcd" ;;
  esac
}
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
total_runs=0
printf '%-22s %12s %8s %s\n' harness executions cov result
for t in $TARGETS; do
  corpus="$BUILD/corpus/$t"
  art="$BUILD/artifacts/$t"
  # A seeded run starts from the seeds alone, as CI's fresh clone does; an
  # exploration run (FUZZ_SEED=0) keeps growing the corpus of earlier ones.
  [ "${FUZZ_SEED:-1}" != 0 ] && rm -rf "$corpus"
  mkdir -p "$corpus" "$art"
  cp -n "$ROOT/fuzz/regress/$t/"* "$corpus/" 2>/dev/null || true
  for s in $(seeds "$t"); do cp -n "$s" "$corpus/" ; done
  log="$BUILD/fuzz_$t.log"
  set +e
  "$BUILD/fuzz/fuzz_$t" -seed="${FUZZ_SEED:-1}" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$art/" "$corpus" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*')
  total_runs=$(( total_runs + ${runs:-0} ))
  if [ $rc -eq 0 ]; then result=ok; else result="FINDING (exit $rc; $(ls "$art" | head -1); see $log)"; failed=1; fi
  printf '%-22s %12s %8s %s\n' "$t" "${runs:-?}" "${cov:-?}" "$result"
done
echo "fuzz.sh: $total_runs executions in total, $SECONDS_EACH s per harness"
exit $failed
