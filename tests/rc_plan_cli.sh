#!/usr/bin/env bash
# Integration tests of the rc-plan command line (registered in tests/CMakeLists.txt).
#
#   rc_plan_cli.sh CASE RC_PLAN DATASETS_DIR WORK_DIR [CONFIG_FILE]
#
# CASE picks one scenario (see the case statement at the end). WORK_DIR is
# emptied and used for every file the case writes. Each check runs rc-plan,
# then asserts its exact exit code and that stdout or stderr contains the
# expected text. Exits 0 when every check passes, 1 on the first failure.
set -u

if [ $# -lt 4 ]; then
  echo "usage: $0 CASE RC_PLAN DATASETS_DIR WORK_DIR [CONFIG_FILE]" >&2
  exit 1
fi
CASE=$1
RC_PLAN=$2
DATA=$3
WORK=$4
CONFIG=${5:-}
MESHES=$DATA/meshes

HARNESS="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/support/cli.sh"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || { echo "cannot create $WORK" >&2; exit 1; }

HAVE_PYTHON=0
if [ -z "${RC_PLAN_NO_PYTHON:-}" ] && command -v python3 >/dev/null 2>&1 && python3 -c 'import json' >/dev/null 2>&1; then HAVE_PYTHON=1; fi

# fail, check: the shared harness.
# shellcheck source=tests/support/cli.sh
source "$HARNESS"

# reject TEXT MESH [ARGS...]: rc-plan must exit 2 naming the problem on
# stderr, and must not write result.json.
reject() {
  local text=$1
  shift
  rm -f result.json
  check 2 stderr "$text" -- "$RC_PLAN" "$@" --out result.json
  [ ! -e result.json ] || fail "result.json was written for rejected input"
}

# plan MESH [ARGS...]: rc-plan must succeed and write result.json.
plan() {
  rm -f result.json
  check 0 stdout "result: result.json" -- "$RC_PLAN" "$@" --out result.json
  [ -s result.json ] || fail "result.json missing or empty"
  json_valid result.json
}

json_valid() {
  if [ "$HAVE_PYTHON" = 1 ]; then
    python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1" || fail "$1 is not valid JSON"
  else
    head -c 1 "$1" | grep -q '{' || fail "$1 does not start with '{'"
    tail -c 2 "$1" | grep -q '}' || fail "$1 does not end with '}'"
  fi
}

# has FILE REGEX: FILE contains a line matching the extended regex.
has() { grep -Eq -- "$2" "$1" || fail "$1 has no match for /$2/"; }

# components FILE N: result has exactly N entries in "components", all "ok".
components() {
  local n
  if [ "$HAVE_PYTHON" = 1 ]; then
    n=$(python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))["components"]
assert all(x["status"] == "ok" for x in c), "a component failed"
print(len(c))' "$1") || fail "cannot read components of $1"
  else
    has "$1" '"components": \['
    grep -q '"status": "error"' "$1" && fail "a component failed"
    n=$(grep -c '"index": ' "$1")  # only components have an "index" key
  fi
  [ "$n" -eq "$2" ] || fail "$n components in $1, expected $2"
}

# rings_have_length FILE: at least one ring, every ring with a length > 0.
rings_have_length() {
  if [ "$HAVE_PYTHON" = 1 ]; then
    python3 -c '
import json, sys
rings = [r for c in json.load(open(sys.argv[1]))["components"] for r in c["rings"]]
assert rings, "no rings"
for r in rings:
    assert isinstance(r["length"], float) and r["length"] > 0, r["length"]
    assert r["cage"] in ("linked", "waist", "none"), r["cage"]
    assert len(r["points"]) == len(r["on"]) == len(r["normals"]) > 0
    assert isinstance(r["rank"], int) and isinstance(r["linking"], list), r
    assert r["alternates"]["count"] == len(r["alternates"]["rings"]), r["alternates"]
' "$1" || fail "rings of $1 are wrong"
  else
    has "$1" '"rings": \['
    has "$1" '"length": [0-9]'
    has "$1" '"cage": "(linked|waist|none)"'
  fi
}

# ply_polylines FILE: an ASCII PLY with a non-empty edge element.
ply_polylines() {
  [ "$(head -n 1 "$1")" = "ply" ] || fail "$1 does not start with 'ply'"
  has "$1" '^element vertex [1-9]'
  has "$1" '^element edge [1-9]'
  has "$1" '^property int ring$'
  has "$1" '^end_header$'
}

# The octahedron: 6 vertices, 8 outward triangles.
OCTA_V=("1 0 0" "-1 0 0" "0 1 0" "0 -1 0" "0 0 1" "0 0 -1")
OCTA_F=("0 2 4" "2 1 4" "1 3 4" "3 0 4" "2 0 5" "1 2 5" "3 1 5" "0 3 5")

write_octa_stl() {  # each facet has its own 3 vertices
  local f i
  echo "solid octahedron"
  for f in "${OCTA_F[@]}"; do
    echo " facet normal 0 0 0"
    echo "  outer loop"
    for i in $f; do echo "   vertex ${OCTA_V[$i]}"; done
    echo "  endloop"
    echo " endfacet"
  done
  echo "endsolid octahedron"
}

write_octa_obj() {  # triangle soup: 24 vertices, face k uses 3k+1..3k+3
  local f i n=1
  echo "# octahedron as a triangle soup"
  for f in "${OCTA_F[@]}"; do
    for i in $f; do echo "v ${OCTA_V[$i]}"; done
  done
  for f in "${OCTA_F[@]}"; do
    echo "f $n $((n + 1)) $((n + 2))"
    n=$((n + 3))
  done
}

write_two_octa_off() {  # two disjoint octahedra, 5 m apart along x
  local v f
  echo "OFF"
  echo "12 16 0"
  for v in "${OCTA_V[@]}"; do echo "$v"; done
  for v in "${OCTA_V[@]}"; do
    set -- $v
    echo "$(($1 + 5)) $2 $3"
  done
  for f in "${OCTA_F[@]}"; do echo "3 $f"; done
  for f in "${OCTA_F[@]}"; do
    set -- $f
    echo "3 $(($1 + 6)) $(($2 + 6)) $(($3 + 6))"
  done
}

case "$CASE" in
  spool)  # (a) closed mesh: result.json and rings PLY
    plan "$MESHES/spool.off" --up x --rings-ply rings.ply
    has result.json '"components": \['
    has result.json '"indices": "input"'
    has result.json '"ok": true'
    components result.json 1
    rings_have_length result.json
    ply_polylines rings.ply
    ;;
  open_rejected)  # (b)
    reject "64 border edges in 1 hole" "$MESHES/mushroom.off" --up z
    grep -qF -- "--repair" stderr.txt || fail "the message does not suggest --repair"
    ;;
  open_repaired)  # (c)
    plan "$MESHES/mushroom.off" --up z --repair
    has result.json '"indices": "repaired"'
    has result.json '"holes_filled": 1'
    has result.json '"border_edges": 64'
    components result.json 1
    ;;
  empty_file)  # (d)
    : >empty.off
    reject "the file is empty" empty.off
    printf '  \n\t\n' >blank.off
    reject "the file is empty (only whitespace)" blank.off
    ;;
  garbage)  # (e) binary bytes with an .off name
    printf '\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\xff\xfe\x01garbage\n' >garbage.off
    reject "not an OFF file" garbage.off
    ;;
  nan)  # (f)
    printf 'OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n' >nan.off
    reject "vertex 1 has a non-finite coordinate" nan.off
    ;;
  inf)  # (g) inf literal, and a number that overflows to inf
    printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 -inf 0\n3 0 1 2\n' >inf.off
    reject "vertex 2 has a non-finite coordinate" inf.off
    printf 'OFF\n3 1 0\n0 0 0\n1e999 0 0\n0 1 0\n3 0 1 2\n' >overflow.off
    reject "vertex 1 has a non-finite coordinate" overflow.off
    ;;
  index_out_of_range)  # (h)
    printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >oor.off
    reject "face 0 refers to vertex 7 but the file has 3 vertices" oor.off
    ;;
  missing_file)  # (i)
    reject "file does not exist" does-not-exist.off
    ;;
  unknown_extension)  # (j)
    cp "$MESHES/spool.off" spool.xyz || fail "copy"
    reject "unsupported file extension '.xyz'" spool.xyz
    ;;
  non_manifold_edge)  # (k) three triangles on edge 0-1
    printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' >fin.off
    reject "1 non-manifold edge" fin.off
    ;;
  soup_stl)  # (l)
    write_octa_stl >octa.stl
    plan octa.stl
    has result.json '"indices": "welded"'
    has result.json '"vertex_map": \['
    has result.json '"welded_vertices": 18'
    components result.json 1
    ;;
  soup_obj)  # (l)
    write_octa_obj >octa.obj
    plan octa.obj
    has result.json '"indices": "welded"'
    has result.json '"vertex_map": \['
    has result.json '"file_vertices": 24'
    has result.json '"welded_vertices": 18'
    components result.json 1
    ;;
  two_components)  # (m)
    write_two_octa_off >two.off
    plan two.off --up z
    components result.json 2
    has result.json '"components": 2'  # validation.components
    ;;
  bad_up)  # (n)
    reject "--up must be" "$MESHES/spool.off" --up w
    reject "--up must be" "$MESHES/spool.off" --up 0,0,0
    ;;
  usage_error)  # command-line errors are bad input too
    check 2 stderr "--out is required" -- "$RC_PLAN" "$MESHES/spool.off"
    check 2 stderr "--bogus" -- "$RC_PLAN" "$MESHES/spool.off" --out result.json --bogus
    ;;
  config_unknown_key)  # (o)
    printf 'rings:\n  isovalues: 10\n  bogus: 1\n' >c.yaml
    reject "unknown key 'rings.bogus'" "$MESHES/spool.off" --config c.yaml
    printf 'ring:\n  isovalues: 10\n' >s.yaml
    reject "unknown section 'ring'" "$MESHES/spool.off" --config s.yaml
    ;;
  config_wrong_type)  # (o)
    printf 'stretch:\n  max_rounds: many\n' >c.yaml
    reject "'stretch.max_rounds' has the wrong type" "$MESHES/spool.off" --config c.yaml
    ;;
  config_unknown_method)  # (o)
    printf 'field:\n  method: heat\n' >c.yaml
    reject "unknown back-end 'heat'" "$MESHES/spool.off" --config c.yaml
    ;;
  config_empty_section)  # a section whose keys are all commented out keeps the defaults
    printf 'load:\n  # weld: true\nrings:\n  isovalues: 10\n' >c.yaml
    plan "$MESHES/spool.off" --up x --config c.yaml
    has result.json '"isovalues": 10'
    ;;
  config_defaults)  # configs/rings.yaml
    [ -n "$CONFIG" ] || fail "no CONFIG_FILE argument"
    plan "$MESHES/spool.off" --up x --config "$CONFIG"
    components result.json 1
    rings_have_length result.json
    # The file lists the defaults: same "options" echo as without --config ...
    sed -n '/^ "options": {/,/^ },/p' result.json >options_config.txt
    plan "$MESHES/spool.off" --up x
    sed -n '/^ "options": {/,/^ },/p' result.json >options_default.txt
    [ -s options_default.txt ] || fail "no options block in result.json"
    cmp -s options_config.txt options_default.txt || fail "$CONFIG does not hold the default values"
    # ... and every planner option that result.json echoes is in the file.
    for key in $(sed -n 's/^   *"\([a-z_]*\)": [^{].*/\1/p' options_default.txt); do
      grep -Eq "^ +$key:" "$CONFIG" || fail "option '$key' is missing from $CONFIG"
    done
    ;;
  rings_cages)  # issue 12: linked cages first, one ring per cage, unlinked rings with a reason
    plan "$MESHES/couplingdown.off" --up z --no-grasps --rings-ply rings.ply
    rings_have_length result.json
    ply_polylines rings.ply
    if [ "$HAVE_PYTHON" = 1 ]; then
      python3 -c '
import json, sys
c = json.load(open(sys.argv[1]))["components"][0]
h = c["homology"]
assert h["genus"] == 9 and len(h["solid_cycles"]) == 9, h["genus"]
rings = c["rings"]
kinds = [r["cage"] for r in rings]
assert kinds.index("linked") == 0 and "none" in kinds, kinds
ranked = [r["rank"] for r in rings if r["cage"] != "none"]
assert ranked == list(range(len(ranked))), ranked
for r in rings:
    assert len(r["linking"]) == 9
    linked = any(x != 0 for x in r["linking"])
    assert linked == (r["cage"] == "linked"), r["cage"]
    if r["cage"] == "none":
        assert r["rank"] == -1 and "not linked" in r["cage_reason"], r
    for a in r["alternates"]["rings"]:
        assert a["cage"] == r["cage"] and a["length"] >= r["length"] and a["rank"] == -1
        assert "alternates" not in a
s = c["summary"]
assert s["homology_rings"] > 0 and s["stopped_early"] > 0, s
' result.json || fail "cages of result.json are wrong"
    else
      has result.json '"cage": "linked"'
      has result.json '"cage_reason": "not linked'
    fi
    ;;
  help)  # (p)
    check 0 stdout "--repair" -- "$RC_PLAN" --help
    grep -qF -- "--rings-ply" stdout.txt || fail "--help does not list --rings-ply"
    ;;
  mesh_out)  # (q) the written mesh loads again (OFF after repair, PLY)
    plan "$MESHES/mushroom.off" --repair --mesh-out repaired.off
    grep -qF "mesh:   repaired.off" stdout.txt || fail "stdout does not name repaired.off"
    [ "$(head -n 1 repaired.off)" = "OFF" ] || fail "repaired.off does not start with 'OFF'"
    plan repaired.off  # closed now: no --repair needed
    has result.json '"indices": "input"'
    has result.json '"ok": true'
    plan "$MESHES/spool.off" --up x --mesh-out spool.ply
    [ "$(head -n 1 spool.ply)" = "ply" ] || fail "spool.ply does not start with 'ply'"
    plan spool.ply --up x
    has result.json '"format": "ply"'
    has result.json '"file_vertices": 649'
    check 2 stderr "cannot save with extension '.stl'" -- "$RC_PLAN" "$MESHES/spool.off" --out result.json \
      --mesh-out out.stl
    ;;
  grasps)  # grasps that cage: the true 8 cm spool of the simulated log with the rope (issue 11)
    GRIPPERS=$(dirname "$CONFIG")  # CONFIG: a file in configs/gripper/
    plan "$DATA/logs/sim_spool.truth.off" --up z --gripper "$GRIPPERS/rope.yaml" --grasps-ply grasps.ply
    grep -qF "32 grasp candidate(s), 32 accepted" stdout.txt || fail "the rope does not cage the spool's neck"
    has result.json '"grasp_status": "ok: 32 of 32 candidates accepted, [0-9]+ distinct"'
    has result.json '"summary": "ring 0 \(waist, 0.126 m, escape width 0.25[0-9] m, loop 0.157 m\): 32 of 32 accepted, best rank 0"'
    if [ "$HAVE_PYTHON" = 1 ]; then
      python3 -c '
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j["gripper"]["type"] == "rope", j["gripper"]
c = j["components"][0]
g = c["grasps"]
assert [x["rank"] for x in g[:c["grasps_distinct"]]] == list(range(c["grasps_distinct"]))
for x in g:
    assert x["accepted"] and x["cage"] == "waist" and x["enclosed_pieces"] == 1 and x["crossed_pieces"] == 0, x
    assert x["loop_length"] < x["escape_width"] and abs(x["slack"] - (x["escape_width"] - x["loop_length"])) < 1e-9
    assert len(x["hand_loop"]) >= 8 and x["approach_up_deg"] <= 10
    L = sum(math.dist(a, b) for a, b in zip(x["hand_loop"], x["hand_loop"][1:] + x["hand_loop"][:1]))
    assert abs(L - x["loop_length"]) < 1e-9, (L, x["loop_length"])
' result.json || fail "grasps in result.json are wrong"
    fi
    [ "$(head -n 1 grasps.ply)" = "ply" ] || fail "grasps.ply does not start with 'ply'"
    has grasps.ply '^element edge [1-9]'
    has grasps.ply '^property int grasp$'
    # The soft gripper's closed hand is longer than what slips over the flanges: none, and why.
    plan "$DATA/logs/sim_spool.truth.off" --up z --gripper "$GRIPPERS/soft_two_finger.yaml"
    grep -qF "32 grasp candidate(s), 0 accepted" stdout.txt || fail "the soft hand should not cage this neck"
    has result.json '"grasp_status": "no grasp accepted: 32 candidates rejected \(32 loop too long\)"'
    has result.json '"reason": "loop too long: loop 0.2[0-9]* m ≥ escape width 0.25[0-9]* m"'
    ;;
  gripper_errors)  # bad gripper files: exit 2 naming the file's key
    GRIPPERS=$(dirname "$CONFIG")  # CONFIG: a file in configs/gripper/
    sed 's/^type: rope/type: lasso/' "$GRIPPERS/rope.yaml" > lasso.yaml
    reject "gripper: unknown type 'lasso' (known: rope, soft_two_finger)" "$MESHES/spool.off" --up x --gripper lasso.yaml
    sed 's/^  play: 0.25 /  play: 3 /' "$GRIPPERS/rope.yaml" > loose.yaml
    reject "gripper: 'rope.play' must be in [0, 2] (got 3)" "$MESHES/spool.off" --up x --gripper loose.yaml
    sed 's/^  curl:/  curls:/' "$GRIPPERS/soft_two_finger.yaml" > typo.yaml
    reject "gripper: unknown key 'finger.curls' (known: curl, length, max_opening, thickness, tip_margin, width)" \
      "$MESHES/spool.off" --up x --gripper typo.yaml
    sed 's/^  samples_per_ring: 32 /  samples_per_ring: 5000 /' "$GRIPPERS/soft_two_finger.yaml" > many.yaml
    reject "gripper: 'placement.samples_per_ring' must be in [3, 1024] (got 5000)" "$MESHES/spool.off" --up x \
      --gripper many.yaml
    reject "gripper: cannot read 'nonexistent.yaml'" "$MESHES/spool.off" --up x --gripper nonexistent.yaml
    ;;
  *)
    echo "unknown case '$CASE'" >&2
    exit 1
    ;;
esac
echo "PASS [$CASE]"
exit 0
