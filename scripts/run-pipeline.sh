#!/usr/bin/env bash
# Runs the LCM pipeline on bundled datasets and prints where the results are:
# 1. the recorded 16-view depth logs datasets/logs/sim_mug.lcmlog (soft
#    two-finger gripper) and sim_spool.lcmlog (rope), replayed with
#    lcm-logplayer through rc-reconstruct -> rc-rings -> rc-grasp
#    (configs/pipeline_multiview*.yaml fuse the 16 views into one mesh);
#    and the recorded real scene datasets/logs/milk_scene.lcmlog (one Kinect frame, several objects:
#    one mesh, ring set and grasp set per object; configs/pipeline_scene.yaml);
# 2. the bundled meshes (or MESH ...), published by rc-source on the mesh channel.
# Results are collected by rc-collect, all traffic logged by lcm-logger.
# With root it runs inside a private network namespace (no packet leaves the
# machine); otherwise on this host's loopback with ttl=0.
#   scripts/run-pipeline.sh [MESH ...]     (default: bundled knot1, eight, pipe, and mushroom, which is open: an error status)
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
[ ${#meshes[@]} -gt 0 ] || meshes=("$M/knot1.off" "$M/eight.off" "$M/pipe.off" "$M/mushroom.off")
mkdir -p "$OUT"
wait_for() { for _ in $(seq 1 300); do [ "$(grep -c -- "$2" "$1" 2>/dev/null || true)" -ge "$3" ] && return 0; sleep 0.1; done; return 1; }

# 1. Recorded depth logs through the whole pipeline: the mug with the soft
#    two-finger gripper (fingers through the handle: topological cages), the
#    spool with the rope (a tightened loop around its neck: a length cage).
replay() {  # replay NAME PIPELINE_CONFIG INPUT_CHANNEL FRAMES: datasets/logs/NAME.lcmlog through the pipeline
  local name="$1" cfg="$2" input="$3" frames="$4"
  "$BIN/rc-launch" "$cfg" > "$OUT/${name}_pipeline.log" 2>&1 & launch=$!
  trap 'kill -INT $launch 2>/dev/null || true; wait $launch 2>/dev/null || true' EXIT
  wait_for "$OUT/${name}_pipeline.log" "listening on" 3
  "$BIN/rc-collect" --config "$cfg" --input "$input" --final grasps --expect "$frames" --timeout 240 \
    --out "$OUT/${name}_results.json" --html "$OUT/${name}_results.html" > "$OUT/${name}_collect.log" & collect=$!
  wait_for "$OUT/${name}_collect.log" "rc-collect: listening" 1
  lcm-logplayer --lcm-url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304" "$ROOT/datasets/logs/$name.lcmlog" >/dev/null
  wait $collect || true
  grep -v "buffered" "$OUT/${name}_collect.log"
  kill -INT $launch; wait $launch || true
}
replay sim_mug "$ROOT/configs/pipeline_multiview.yaml" depth 16
replay sim_spool "$ROOT/configs/pipeline_multiview_rope.yaml" depth 16
# 1b. A recorded real scene (one Kinect frame, several objects on the floor): one mesh, ring set and
#     grasp set per object (configs/pipeline_scene.yaml: up from the support plane).
replay milk_scene "$ROOT/configs/pipeline_scene.yaml" cloud 1

# 2. Meshes through rc-rings -> rc-grasp.
"$BIN/rc-launch" "$CFG" > "$OUT/pipeline.log" 2>&1 & launch=$!
wait_for "$OUT/pipeline.log" "listening on" 3
# -f: a second run replaces the first run's log (without it lcm-logger refuses and exits).
lcm-logger -f -c 'ROPECAGE_.*' "$OUT/pipeline.lcmlog" > "$OUT/pipeline_logger.log" 2>&1 & logger=$!
"$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect ${#meshes[@]} --timeout 120 \
  --out "$OUT/pipeline_results.json" > "$OUT/pipeline_collect.log" & collect=$!
wait_for "$OUT/pipeline_collect.log" "rc-collect: listening" 1
"$BIN/rc-source" --config "$CFG" --mesh "${meshes[@]}" --rate 2 >/dev/null
wait $collect || true
cat "$OUT/pipeline_collect.log"
if kill -INT $logger 2>/dev/null; then
  wait $logger || true
else
  echo "warning: lcm-logger had exited early, $OUT/pipeline.lcmlog may be incomplete ($OUT/pipeline_logger.log says why)"
fi
echo "pipeline results: $OUT/sim_mug_results.json, $OUT/sim_spool_results.json (recorded 16-view depth logs:"
echo "                  reconstruct, rings, grasps; soft gripper on the mug, rope on the spool; pages: *_results.html)"
echo "                  $OUT/milk_scene_results.json (recorded real Kinect scene: one entry per (seq, object_id))"
echo "                  $OUT/pipeline_results.json (bundled meshes: every grasp set / error per frame)"
echo "LCM log of all channels: $OUT/pipeline.lcmlog (replay: lcm-logplayer; watch: scripts/lcm-spy.sh)"
echo "stage logs: $OUT/pipeline.log"
