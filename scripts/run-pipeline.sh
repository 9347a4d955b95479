#!/usr/bin/env bash
# Runs the LCM pipeline (rc-launch with configs/pipeline.yaml) on a bundled
# dataset, collects every result with rc-collect and prints where it is.
# With root it runs inside a private network namespace (no packet leaves the
# machine); otherwise on this host's loopback with ttl=0.
#   scripts/run-pipeline.sh [MESH ...]     (default: bundled spool, eight, pipe, mushroom)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
OUT="${OUT:-$ROOT/out}"
BIN="$BUILD_DIR/pipeline"
if [ "${RC_IN_NETNS:-}" != 1 ] && [ "$(id -u)" -eq 0 ] && unshare -n true 2>/dev/null; then
  exec unshare -n env RC_IN_NETNS=1 bash "$0" "$@"
fi
if [ "${RC_IN_NETNS:-}" = 1 ]; then
  ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
fi
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
CFG="$ROOT/configs/pipeline.yaml"
M="$ROOT/datasets/meshes"
meshes=("$@")
[ ${#meshes[@]} -gt 0 ] || meshes=("$M/spool.off" "$M/eight.off" "$M/pipe.off" "$M/mushroom.off")
mkdir -p "$OUT"
"$BIN/rc-launch" "$CFG" > "$OUT/pipeline.log" 2>&1 & launch=$!
trap 'kill -INT $launch 2>/dev/null || true; wait $launch 2>/dev/null || true' EXIT
sleep 1
lcm-logger -c 'ROPECAGE_.*' "$OUT/pipeline.lcmlog" >/dev/null 2>&1 & logger=$!
"$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect ${#meshes[@]} --timeout 120 \
  --out "$OUT/pipeline_results.json" & collect=$!
sleep 0.5
"$BIN/rc-source" --config "$CFG" --mesh "${meshes[@]}" --rate 2 >/dev/null
wait $collect || true
kill -INT $logger; wait $logger || true
echo "pipeline results: $OUT/pipeline_results.json (every grasp set / error per frame)"
echo "LCM log of all channels: $OUT/pipeline.lcmlog (replay: lcm-logplayer; watch: scripts/lcm-spy.sh)"
echo "stage logs: $OUT/pipeline.log"
