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

# The bundled recorded logs: end-to-end latency of the frame that closes the
# fusion group against rc-plan --log on the same views.
printf "\n%-20s %7s %12s %12s %10s\n" log views pipeline_ms offline_ms overhead
for spec in pipeline:kinect_coffee_mug:cloud:1 pipeline_multiview:sim_spool:depth:16 pipeline_multiview:sim_mug:depth:16 pipeline_multiview:sim_eight:depth:16; do
  IFS=: read -r cfgname log input n <<< "$spec"
  cfg="$ROOT/configs/$cfgname.yaml"
  kill -INT $L; wait $L || true
  "$BIN/rc-launch" "$cfg" > "$W/launch_$log.log" 2>&1 & L=$!
  sleep 2
  "$BIN/rc-collect" --config "$cfg" --input "$input" --final grasps --expect "$n" --timeout 240 --out "$W/$log.collect.json" > "$W/$log.collect.log" &
  C=$!; sleep 0.5
  lcm-logplayer --lcm-url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304" "$ROOT/datasets/logs/$log.lcmlog" >/dev/null
  wait $C
  "$BIN/rc-plan" --log "$ROOT/datasets/logs/$log.lcmlog" --up z --config "$ROOT/configs/rings.yaml" \
    --reconstruct-config "$ROOT/configs/reconstruct.yaml" --gripper "$ROOT/configs/gripper/soft_two_finger.yaml" \
    --out "$W/$log.offline.json" --log-level warn >/dev/null
  python3 - "$W/$log.offline.json" "$W/$log.collect.json" "$log" "$n" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); off = j["components"][0]
on = json.load(open(sys.argv[2]))["frames"]
last = [f for f in on if f["done"] and not f.get("buffered")][-1]
t = off["timings_ms"]
offline = j["timings_ms"]["reconstruct"] + t["total"] + t.get("grasps", 0)
# The closing frame's latency counts from its own arrival; the group's earlier views arrived before it.
print(f"{sys.argv[3]:<20} {sys.argv[4]:>7} {last['latency_ms']:>12.1f} {offline:>12.1f} {last['latency_ms'] - offline:>+9.1f} ms")
PY
done
