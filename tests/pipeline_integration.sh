#!/usr/bin/env bash
# Integration test of the LCM pipeline, run inside a private network namespace
# so no packet leaves the machine:
#   unshare -n: lo up, multicast on, 224.0.0.0/4 routed to lo, ttl=0 URL.
# 1. records a dataset (meshes published by rc-source) with lcm-logger,
# 2. starts the pipeline with rc-launch, replays the log with lcm-logplayer,
#    collects with rc-collect: every frame gets a result or an error status,
#    and the rings and grasps equal those of rc-plan run offline on the same meshes,
# 3. kills rc-rings mid-run: rc-launch restarts it and later frames still get results.
# Usage: pipeline_integration.sh BIN_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
BIN="$1"; SRC="$2"; WORK="$3"
if [ "${RC_IN_NETNS:-}" != 1 ]; then
  if ! command -v unshare >/dev/null || ! unshare -n true 2>/dev/null; then
    echo "SKIP: cannot create a network namespace (needs root / unshare)"; exit 77
  fi
  exec unshare -n env RC_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up
ip link set lo multicast on
ip route add 224.0.0.0/4 dev lo
export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK"
CFG="$SRC/configs/pipeline.yaml"
M="$SRC/datasets/meshes"
MESHES=("$M/spool.off" "$M/eight.off" "$M/pipe.off" "$M/mushroom.off")  # the last one is open: an error status
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -INT "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- rc-launch log"; cat launch.log 2>/dev/null || true; exit 1; }
# wait_for FILE PATTERN [COUNT]: until FILE has COUNT lines matching PATTERN (30 s at most).
wait_for() {
  local n="${3:-1}"
  for _ in $(seq 1 300); do
    [ "$(grep -c -- "$2" "$1" 2>/dev/null || true)" -ge "$n" ] && return 0
    sleep 0.1
  done
  fail "timed out waiting for '$2' in $1"
}
# The stages of a pipeline file, for waiting until every one of them listens.
stage_count() { grep -c "^  rc-[a-z]*:" "$1"; }

# 1. Record the dataset.
lcm-logger -c ROPECAGE_MESH dataset.lcmlog >/dev/null 2>&1 & logger=$!
sleep 1  # lcm-logger prints nothing when it is ready
"$BIN/rc-source" --config "$CFG" --mesh "${MESHES[@]}" --up z --rate 20 >/dev/null
sleep 0.3; kill -INT $logger; wait $logger || true
[ -s dataset.lcmlog ] || fail "lcm-logger wrote nothing"

# 2. Replay through the pipeline.
"$BIN/rc-launch" "$CFG" > launch.log 2>&1 & launch=$!; pids+=($launch)
wait_for launch.log "listening on" "$(stage_count "$CFG")"
"$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect ${#MESHES[@]} --timeout 60 --out replay.json > collect.log &
collect=$!
wait_for collect.log "rc-collect: listening"
lcm-logplayer "dataset.lcmlog" >/dev/null
wait $collect || fail "rc-collect did not see every frame: $(cat collect.log)"
cat collect.log
python3 - "$WORK/replay.json" "${#MESHES[@]}" <<'PY' || fail "replay results"
import json, sys
frames = json.load(open(sys.argv[1]))["frames"]
n = int(sys.argv[2])
assert len(frames) == n, f"{len(frames)} frames, expected {n}"
for f in frames:
    assert f["done"], f"frame {f['seq']} not answered"
assert frames[-1]["errors"] and "border edges" in frames[-1]["errors"][0]["reason"], frames[-1]
PY
# The same rings and grasps as rc-plan offline.
for i in 0 1 2; do
  "$BIN/rc-plan" "${MESHES[$i]}" --up z --config "$SRC/configs/rings.yaml" \
    --gripper "$SRC/configs/gripper/soft_two_finger.yaml" --out offline_$i.json --log-level warn >/dev/null
done
python3 - "$WORK" <<'PY' || fail "pipeline rings differ from rc-plan"
import json, sys, os
w = sys.argv[1]
frames = json.load(open(os.path.join(w, "replay.json")))["frames"]
for i in range(3):
    off = json.load(open(os.path.join(w, f"offline_{i}.json")))["components"][0]["rings"]
    on = frames[i]["rings"]["rings"]
    a = sorted(round(r["length"], 9) for r in off)
    b = sorted(round(r["length"], 9) for r in on)
    assert a == b, f"frame {i}: offline {a} vs pipeline {b}"
    key = lambda g: (g["ring"], g["sample"], g["accepted"], g.get("reason", ""), round(g["score"], 9),
                     tuple(round(x, 9) for x in g["position"]), tuple(round(x, 9) for x in g["quaternion"]))
    goff = [key(g) for g in json.load(open(os.path.join(w, f"offline_{i}.json")))["components"][0]["grasps"]]
    gon = [key(g) for g in frames[i]["grasps"]["grasps"]]
    assert goff == gon, f"frame {i}: grasps differ ({len(goff)} offline, {len(gon)} pipeline)"
    print(f"frame {i}: {len(a)} rings, {len(gon)} grasp candidates, identical to rc-plan")
PY

kill -INT $launch; wait $launch || fail "rc-launch did not exit cleanly"
pids=()

# 2b. The bundled recorded datasets: each replayed with lcm-logplayer through
# the whole pipeline (rc-reconstruct -> rc-rings -> rc-grasp); every frame must
# end in a grasp set, an error status, or (multi-view) be buffered into the
# frame that closes its group.
replay_log() {  # config log input frames
  local cfg="$SRC/configs/$1.yaml" log="$SRC/datasets/logs/$2.lcmlog"
  "$BIN/rc-launch" "$cfg" > "launch_$2.log" 2>&1 & local l=$!
  wait_for "launch_$2.log" "listening on" "$(stage_count "$cfg")"
  "$BIN/rc-collect" --config "$cfg" --input "$3" --final grasps --expect "$4" --timeout 240 --out "replay_$2.json" \
    > "collect_$2.log" & local c=$!
  wait_for "collect_$2.log" "rc-collect: listening"
  lcm-logplayer --lcm-url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304" "$log" >/dev/null
  wait $c || { cat "launch_$2.log"; fail "$2: not every frame answered: $(cat collect_$2.log)"; }
  tail -2 "collect_$2.log"
  kill -INT $l; wait $l || fail "$2: rc-launch did not exit cleanly"
}
replay_log pipeline kinect_coffee_mug cloud 1
# Issue 10: a real scene frame gives one mesh, ring set and grasp set per object, each attributable.
replay_log pipeline_scene milk_scene cloud 1
python3 - "$WORK/replay_milk_scene.json" <<'PY' || fail "milk_scene: not one result per object"
import json, sys
frames = json.load(open(sys.argv[1]))["frames"]
ids = sorted(f["object_id"] for f in frames if f["seq"] == 0)
n = frames[0]["num_objects"]
assert n >= 3 and ids == list(range(n)), (n, ids)
assert all(f["done"] and f["grasps"] is not None and f["grasps"]["object_id"] == f["object_id"] for f in frames), frames
PY
for log in sim_spool sim_mug sim_eight; do
  replay_log pipeline_multiview $log depth 16
  # The same input offline: rc-plan --log fuses the log's 16 views the same way.
  "$BIN/rc-plan" --log "$SRC/datasets/logs/$log.lcmlog" --up z --config "$SRC/configs/rings.yaml" \
    --reconstruct-config "$SRC/configs/reconstruct.yaml" --gripper "$SRC/configs/gripper/soft_two_finger.yaml" \
    --out "offline_$log.json" --log-level warn >/dev/null || fail "rc-plan --log $log"
  python3 - "$WORK/replay_$log.json" "$WORK/offline_$log.json" "$log" <<'PY' || fail "$log: pipeline and rc-plan differ"
import json, sys
frames = json.load(open(sys.argv[1]))["frames"]
assert len(frames) == 16 and all(f["done"] for f in frames), "a frame was not answered"
last = frames[-1]
assert last["grasps"] is not None and last["rings"] is not None, last
off = json.load(open(sys.argv[2]))["components"][0]
a = sorted(round(r["length"], 9) for r in off["rings"])
b = sorted(round(r["length"], 9) for r in last["rings"]["rings"])
assert a == b, f"rings: offline {len(a)} vs pipeline {len(b)}"
# Scores hold a clearance term from FCL's iterative GJK distance (tolerance ~1e-6 m): compare them to 1e-4.
key = lambda g: (g["ring"], g["sample"], g["accepted"], g.get("reason", ""),
                 tuple(round(x, 9) for x in g["position"]))
A, B = off["grasps"], last["grasps"]["grasps"]
assert [key(g) for g in A] == [key(g) for g in B], "grasps differ"
assert all(abs(a["score"] - b["score"]) < 1e-4 for a, b in zip(A, B)), "grasp scores differ"
print(f"{sys.argv[3]}: 16 views -> {len(b)} rings, {len(off['grasps'])} grasp candidates, identical to rc-plan --log")
PY
done

# 3. Kill rc-rings mid-run.
"$BIN/rc-launch" "$CFG" > launch.log 2>&1 & launch=$!; pids+=($launch)
wait_for launch.log "listening on" "$(stage_count "$CFG")"
"$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect 2 --timeout 60 --out after_kill.json > collect2.log &
collect=$!
wait_for collect2.log "rc-collect: listening"
pkill -KILL -f "$BIN/rc-rings --config" || fail "no rc-rings to kill"
for _ in $(seq 1 50); do grep -q "restarting rc-rings" launch.log && break; sleep 0.1; done
grep -q "rc-rings was killed by signal" launch.log || fail "rc-launch did not report the dead stage"
wait_for launch.log "rc-rings\] .*listening on" 2  # the restarted rc-rings listens again
"$BIN/rc-source" --config "$CFG" --mesh "$M/spool.off" "$M/pipe.off" --first-seq 100 --rate 5 >/dev/null
wait $collect || fail "no results after the restart: $(cat collect2.log)"
cat collect2.log
kill -INT $launch; wait $launch || fail "rc-launch did not exit cleanly"
pids=()
grep -q "\[rc-launch\] stopped" launch.log || fail "no clean shutdown"
echo "pipeline integration: OK"
