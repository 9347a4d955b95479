#!/usr/bin/env bash
# Per-frame end-to-end latency of the LCM pipeline (input message published →
# grasp set received, measured by rc-collect) against the same work done
# offline by rc-plan, for each mesh; run inside a private network namespace.
#   bench/pipeline_latency.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"; REPEATS="${2:-5}"
if [ "${RC_IN_NETNS:-}" != 1 ]; then exec unshare -n env RC_IN_NETNS=1 bash "$0" "$@"; fi
ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
BIN="$BUILD/pipeline"; CFG="$ROOT/configs/pipeline.yaml"; W="$(mktemp -d)"
"$BIN/rc-launch" "$CFG" > "$W/launch.log" 2>&1 & L=$!
trap 'kill -INT $L; wait $L' EXIT
sleep 1
printf "%-14s %7s %12s %12s %10s\n" mesh faces pipeline_ms offline_ms overhead
for mesh in "$@"; do :; done
for mesh in spool eight pipe elephant femur; do
  f="$ROOT/datasets/meshes/$mesh.off"
  "$BIN/rc-plan" "$f" --up z --config "$ROOT/configs/rings.yaml" --gripper "$ROOT/configs/gripper/soft_two_finger.yaml" \
    --out "$W/$mesh.json" --log-level warn >/dev/null
  "$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect "$REPEATS" --timeout 120 --out "$W/$mesh.collect.json" >/dev/null &
  C=$!; sleep 0.3
  "$BIN/rc-source" --config "$CFG" --mesh "$f" --repeat "$REPEATS" --rate 2 >/dev/null
  wait $C
  python3 - "$W/$mesh.json" "$W/$mesh.collect.json" "$mesh" <<'PY'
import json, sys, statistics
off = json.load(open(sys.argv[1]))["components"][0]
on = json.load(open(sys.argv[2]))["frames"]
lat = [f["latency_ms"] for f in on if f["done"]]
t = off["timings_ms"]
offline = t["total"] + t.get("grasps", 0)
med = statistics.median(lat)
print(f"{sys.argv[3]:<14} {off['mesh']['faces']:>7} {med:>12.1f} {offline:>12.1f} {med - offline:>+9.1f} ms")
PY
done
