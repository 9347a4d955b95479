#!/usr/bin/env bash
# rc-plan on whole scenes (issue 10): the real milk scene gives one entry per
# object (at least three of 10-45 cm), --object selects, and frames that give
# no object exit 2 with the scene's exact message, never a blob planned.
#   tests/rc_plan_scenes.sh RC_PLAN DATA_DIR WORK_DIR
set -uo pipefail
PLAN="$1"; DATA="$2"; WORK="$3"
mkdir -p "$WORK"; cd "$WORK"
fail() { echo "FAIL: $*"; exit 1; }

# 1. The real scene: every object, up from the floor, each with its mesh file.
"$PLAN" "$DATA/clouds/milk_cartoon_all_small_clorox.pcd" --no-grasps --out milk.json --mesh-out milk.ply --log-level warn \
  > milk.out 2>&1 || { cat milk.out; fail "milk scene: exit $?"; }
python3 - <<'PY' || fail "milk scene result"
import json, os
j = json.load(open("milk.json"))
objs = j["objects"]
plausible = [o for o in objs if 0.10 <= o["bbox"]["diagonal"] <= 0.45 and o["status"] == "ok"]
assert len(plausible) >= 3, [(o["id"], o["bbox"]["diagonal"], o["status"]) for o in objs]
for o in objs:
    assert o["status"] == "ok", o
    assert o["component"] is not None and j["components"][o["component"]]["object"] == o["id"]
    assert os.path.exists(o["mesh_file"]), o["mesh_file"]
    assert o["genus"] == 0, (o["id"], o["genus"])  # no handle is seen through in this frame
assert j["reconstruction"]["scene"]["plane_found"]
assert j["up"][1] < -0.5, j["up"]  # the floor's normal towards the camera: image up (-y)
print("milk:", len(objs), "objects,", len(plausible), "of 10-45 cm")
PY
# --object nearest plans one object; an id out of range is bad input.
"$PLAN" "$DATA/clouds/milk_cartoon_all_small_clorox.pcd" --object nearest --no-grasps --out near.json --log-level warn \
  >/dev/null 2>&1 || fail "--object nearest"
python3 -c "
import json; j = json.load(open('near.json'))
sel = [o for o in j['objects'] if o['selected']]
assert len(sel) == 1 and len(j['components']) == 1, sel
assert sel[0]['range'] == min(o['range'] for o in j['objects'])" || fail "--object nearest selects one"
"$PLAN" "$DATA/clouds/milk_cartoon_all_small_clorox.pcd" --object 99 --no-grasps --out x.json --log-level warn > o99.out 2>&1
[ $? -eq 2 ] || fail "--object 99: exit code"
grep -q -- "--object 99: the scene has [0-9]* object(s) (ids 0\.\.[0-9]*)" o99.out || { cat o99.out; fail "--object 99 message"; }

# 2. Bad frames (camera frame: x right, y down, z forward; the table is y = 0.3 below the camera).
python3 - <<'PY'
import math
def pcd(name, pts):
    with open(name, "w") as f:
        f.write("VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n")
        f.write(f"WIDTH {len(pts)}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {len(pts)}\nDATA ascii\n")
        for p in pts: f.write("%.5f %.5f %.5f\n" % p)
def table(step=0.004):
    return [(-0.3 + i * step, 0.3, 0.5 + k * step) for i in range(151) for k in range(151)]
def box(cx, cy, cz, hx, hy, hz, step=0.004):  # the faces a camera at the origin sees (front z-, top y-, sides)
    out = []
    n = lambda h: int(round(2 * h / step)) + 1
    for i in range(n(hx)):
        for j in range(n(hy)): out.append((cx - hx + i * step, cy - hy + j * step, cz - hz))
        for k in range(n(hz)): out.append((cx - hx + i * step, cy - hy, cz - hz + k * step))
    side = -1 if cx > 0 else 1
    for j in range(n(hy)):
        for k in range(n(hz)): out.append((cx + side * hx, cy - hy + j * step, cz - hz + k * step))
    return out
sphere = []
for i in range(60):
    for j in range(120):
        t, p = math.pi * (i + 0.5) / 60, 2 * math.pi * j / 120
        sphere.append((0.1 * math.sin(t) * math.cos(p), 0.1 * math.cos(t), 0.8 + 0.1 * math.sin(t) * math.sin(p)))
pcd("no_plane.pcd", sphere)
pcd("only_plane.pcd", table())
pcd("empty_workspace.pcd", table() + box(0.5, 0.1, 0.8, 0.03, 0.05, 0.03))   # beside the table, above it
pcd("small.pcd", table() + box(0.0, 0.275, 0.8, 0.025, 0.025, 0.025))       # a 5 cm box on it
PY
expect2() {  # NAME REGEX [ARGS...]: exit 2 and the message
  local name="$1" re="$2"; shift 2
  rm -f "$name.json"
  "$PLAN" "$name.pcd" --no-grasps --out "$name.json" --log-level warn "$@" > "$name.out" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || { cat "$name.out"; fail "$name: exit $rc, not 2"; }
  grep -Eq "$re" "$name.out" || { cat "$name.out"; fail "$name: message"; }
  [ ! -s "$name.json" ] || fail "$name: a result was written"
  echo "$name: $(grep -Eo "$re" "$name.out" | head -1)"
}
expect2 no_plane "reconstruction failed: no support plane: (RANSAC found no plane|the best plane has [0-9]+ inliers, [0-9]+ needed|none of the [0-9]+ largest planes can carry an object \(.*\))"
expect2 only_plane "reconstruction failed: nothing above the support plane: all [0-9]+ points are on or below it"
expect2 empty_workspace "reconstruction failed: empty workspace: no point above the support plane's footprint up to 60 cm \([0-9]+ points above the plane outside it\)"
printf 'cluster:\n  min_extent: 0.12\n' > small.yaml
expect2 small "reconstruction failed: no object: the largest cluster \([0-9]+ points\) is too small: [0-9.]+ cm diagonal, min_extent 12 cm" \
  --reconstruct-config small.yaml
echo "scenes-ok"
