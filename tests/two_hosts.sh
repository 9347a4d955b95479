#!/usr/bin/env bash
# Two hosts on one machine: two network namespaces joined by a veth pair
# (10.213.0.1 <-> 10.213.0.2, the multicast route on the veth, LCM ttl=1),
#   host A: rc-reconstruct and rc-rings (rc-launch --only), and rc-source;
#   host B: rc-grasp (rc-launch --only) and rc-collect.
# 1. Meshes published on A get their grasps on B, equal to rc-plan's offline
#    (the single-host pipeline test shows the pipeline equals rc-plan).
# 2. kill -9 of rc-grasp on B while it works on a frame (its journal file
#    exists): rc-launch restarts it, the restarted rc-grasp publishes the
#    error status "stage restarted after a crash while working on seq N",
#    a frame queued in the dying process (seq 250) is reported lost by
#    rc-collect --deadline (exit 4); the restart time is printed.
#    Part 2 needs the fault-injection hook ROPECAGE_FAULT_HOLD_SEQ, compiled only
#    with -DROPECAGE_TEST_HOOKS=ON (scripts/test.sh sets it); without it the test
#    runs part 1 and then reports a skip (exit 77) saying so.
# Usage: two_hosts.sh BIN_DIR SOURCE_DIR WORK_DIR [hooks|no-hooks]  (default: look for the hook in rc-grasp)
set -euo pipefail
BIN="$1"; SRC="$2"; WORK="$3"; HOOKS="${4:-}"
if [ -z "$HOOKS" ]; then
  if grep -q ROPECAGE_FAULT_HOLD_SEQ "$BIN/rc-grasp"; then HOOKS=hooks; else HOOKS=no-hooks; fi
fi
if [ "${RC_IN_NETNS:-}" != 1 ]; then
  if ! command -v unshare >/dev/null || ! unshare -n true 2>/dev/null || ! command -v ip >/dev/null; then
    echo "SKIP: cannot create network namespaces (needs root, unshare and iproute2)"; exit 77
  fi
  exec unshare -n -m --propagation private env RC_IN_NETNS=1 bash "$0" "$@"
fi
# A private mount namespace: `ip netns` names live in our own /run/netns.
mkdir -p /run/netns && mount -t tmpfs tmpfs /run/netns
A=rcA$$; B=rcB$$
ip netns add $A; ip netns add $B
ip link add va$$ type veth peer name vb$$
ip link set va$$ netns $A; ip link set vb$$ netns $B
host() {  # host NAME DEV ADDR
  ip netns exec "$1" ip link set lo up
  ip netns exec "$1" ip addr add "$3/24" dev "$2"
  ip netns exec "$1" ip link set "$2" up multicast on
  ip netns exec "$1" ip route add 224.0.0.0/4 dev "$2"
}
host $A va$$ 10.213.0.1
host $B vb$$ 10.213.0.2
onA() { ip netns exec $A "$@"; }  # foreground only: a background job needs the real pid in $!
URL="udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304"
rm -rf "$WORK"; mkdir -p "$WORK"; cd "$WORK"
CFG="$WORK/pipeline_two_hosts.yaml"
sed -e "s|^lcm_url:.*|lcm_url: \"${URL//&/\\&}\"|" -e "s|config: reconstruct.yaml|config: $SRC/configs/reconstruct.yaml|" \
    -e "s|config: rings.yaml|config: $SRC/configs/rings.yaml|" -e "s|gripper: gripper/|gripper: $SRC/configs/gripper/|" \
    "$SRC/configs/pipeline.yaml" > "$CFG"
M="$SRC/datasets/meshes"
pids=()
cleanup() { for p in "${pids[@]:-}"; do kill -INT "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in launchA.log launchB.log; do echo "--- $f"; cat $f 2>/dev/null || true; done; exit 1; }
wait_for() {  # FILE PATTERN [COUNT]
  local n="${3:-1}"
  for _ in $(seq 1 600); do
    [ "$(grep -c -- "$2" "$1" 2>/dev/null || true)" -ge "$n" ] && return 0
    sleep 0.05
  done
  fail "timed out waiting for '$2' in $1"
}

ip netns exec $A "$BIN/rc-launch" "$CFG" --only rc-reconstruct rc-rings > launchA.log 2>&1 & pids+=($!); launchA=$!
# ROPECAGE_FAULT_HOLD_SEQ: rc-grasp stalls on seq 200, so the kill -9 below lands mid-frame.
ip netns exec $B env ROPECAGE_FAULT_HOLD_SEQ=200 "$BIN/rc-launch" "$CFG" --only rc-grasp --journal-dir "$WORK/journalB" \
  > launchB.log 2>&1 & pids+=($!); launchB=$!
wait_for launchA.log "listening on" 2
wait_for launchB.log "listening on" 1

# 1. Meshes from A, grasps on B.
ip netns exec $B "$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect 2 --timeout 120 --deadline 60 \
  --out two_hosts.json > collect.log & collect=$!
wait_for collect.log "rc-collect: listening"
onA "$BIN/rc-source" --config "$CFG" --mesh "$M/eight.off" "$M/pipe.off" --up z --rate 5 >/dev/null
wait $collect || fail "rc-collect on B: $(cat collect.log)"
cat collect.log
for i in 0 1; do
  mesh=$([ $i = 0 ] && echo eight || echo pipe)
  "$BIN/rc-plan" "$M/$mesh.off" --up z --config "$SRC/configs/rings.yaml" \
    --gripper "$SRC/configs/gripper/soft_two_finger.yaml" --out offline_$i.json --log-level warn >/dev/null
done
python3 - "$WORK" <<'PY' || fail "grasps on B differ from rc-plan"
import json, os, sys
w = sys.argv[1]
frames = json.load(open(os.path.join(w, "two_hosts.json")))["frames"]
assert len(frames) == 2 and all(f["done"] for f in frames), frames
for i in range(2):
    off = json.load(open(os.path.join(w, f"offline_{i}.json")))["components"][0]
    key = lambda g: (g["ring"], g["sample"], g["accepted"], g.get("reason", ""), round(g["score"], 9),
                     tuple(round(x, 9) for x in g["position"]), tuple(round(x, 9) for x in g["quaternion"]))
    a = [key(g) for g in off["grasps"]]
    b = [key(g) for g in frames[i]["grasps"]["grasps"]]
    assert a == b, f"frame {i}: {len(a)} grasps offline, {len(b)} on host B"
    print(f"frame {i}: {len(b)} grasp candidates on host B, identical to rc-plan")
PY

if [ "$HOOKS" != hooks ]; then
  kill -INT $launchA $launchB; wait $launchA || fail "rc-launch A"; wait $launchB || fail "rc-launch B"
  pids=()
  echo "two hosts: part 1 OK; SKIP part 2 (kill -9 mid-frame): rc-grasp was built without the test hook" \
       "ROPECAGE_FAULT_HOLD_SEQ (configure with -DROPECAGE_TEST_HOOKS=ON)"
  exit 77
fi

# 2. kill -9 rc-grasp on B mid-frame.
ip netns exec $B "$BIN/rc-collect" --config "$CFG" --input mesh --final grasps --expect 4 --timeout 120 --deadline 5 \
  --out after_kill.json > collect2.log & collect=$!
wait_for collect2.log "rc-collect: listening"
J="$WORK/journalB/ropecage-rc-grasp.journal"
onA "$BIN/rc-source" --config "$CFG" --mesh "$M/eight.off" --up z --first-seq 200 >/dev/null
for _ in $(seq 1 2000); do [ -s "$J" ] && break; sleep 0.005; done
[ -s "$J" ] || fail "rc-grasp never journalled seq 200"
victim=$(pgrep -f "^$BIN/rc-grasp --config $CFG" | head -1)
[ -n "$victim" ] || fail "no rc-grasp process on B"
# Seq 250 reaches rc-grasp while it is stuck in seq 200: it waits in the socket of a
# process about to die, so nobody will ever answer it.
onA "$BIN/rc-source" --config "$CFG" --mesh "$M/pipe.off" --up z --first-seq 250 >/dev/null
wait_for launchA.log "rc-rings\] .*seq 250:"
sleep 0.5  # the ring set crosses the veth
t0=$(date +%s.%N)
kill -KILL "$victim"
wait_for launchB.log "rc-grasp\] .*listening on" 2
t1=$(date +%s.%N)
echo "rc-grasp killed while working on seq $(cut -d' ' -f1 "$J" 2>/dev/null || echo 200); listening again after $(python3 -c "print(f'{$t1 - $t0:.2f}')") s"
onA "$BIN/rc-source" --config "$CFG" --mesh "$M/eight.off" "$M/pipe.off" --up z --first-seq 201 --rate 5 >/dev/null
collect_rc=0; wait $collect || collect_rc=$?
cat collect2.log
[ $collect_rc = 4 ] || fail "rc-collect --deadline exited $collect_rc, expected 4 (seq 250 lost)"
grep -q "frame 250: lost: no result and no error status within 5 s" collect2.log || fail "seq 250 not reported lost"
grep -q "frame 200: error from rc-grasp: stage restarted after a crash while working on seq 200" collect2.log \
  || fail "no restart status for seq 200"
grep -q "frame 201: " collect2.log && grep -q "frame 202: " collect2.log || fail "frames after the restart not answered"
kill -INT $launchA $launchB; wait $launchA || fail "rc-launch A"; wait $launchB || fail "rc-launch B"
pids=()
echo "two hosts: OK"
