#!/usr/bin/env bash
# Integration tests of the rc-dataset command line (registered in datasets/tools/CMakeLists.txt).
#
#   rc_dataset_cli.sh CASE RC_DATASET DATASETS_DIR WORK_DIR
#
# Each check runs rc-dataset, asserts its exact exit code and that stdout or
# stderr contains the expected text. Exits 0 when every check passes, 1 on the
# first failure. No test sends LCM packets.
set -u

if [ $# -lt 4 ]; then
  echo "usage: $0 CASE RC_DATASET DATASETS_DIR WORK_DIR" >&2
  exit 1
fi
CASE=$1
RC=$2
DATA=$3
WORK=$4

HARNESS="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../../tests/support/cli.sh"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || { echo "cannot create $WORK" >&2; exit 1; }

# fail, check: the shared harness.
# shellcheck source=tests/support/cli.sh
source "$HARNESS"

# reject TEXT ARGS...: exit 2, TEXT on stderr, no out.lcmlog written.
reject() {
  local text=$1
  shift
  rm -f out.lcmlog
  check 2 stderr "$text" -- "$RC" "$@"
  [ ! -e out.lcmlog ] || fail "out.lcmlog was written for rejected input: $*"
}

SMALL=(--image 160x120 --fx 131.25 --fy 131.25 --cx 79.5 --cy 59.5 --views 3)

case "$CASE" in
  help)
    check 0 stdout "simulate" -- "$RC" --help
    check 0 stdout "import-cloud" -- "$RC" --help
    check 0 stdout "--crop-margin" -- "$RC" simulate --help
    check 0 stdout "--pose" -- "$RC" import-cloud --help
    check 0 stdout "--intrinsics" -- "$RC" import-depth --help
    check 0 stdout "LOG" -- "$RC" info --help
    ;;
  usage_errors)
    check 2 stderr "A subcommand is required" -- "$RC"
    check 2 stderr "unknown subcommand 'teleport'" -- "$RC" teleport
    reject "--out is required" simulate --object spool
    reject "--bogus" simulate --object spool --out out.lcmlog --bogus
    reject "object" simulate --out out.lcmlog
    reject "object" simulate --object spool --mesh "$DATA/meshes/eight.off" --out out.lcmlog
    reject "FILES is required" import-cloud --out out.lcmlog
    reject "--views" simulate --object spool --views three --out out.lcmlog
    ;;
  bad_input)
    reject "unknown built-in object 'teapot' (known: bottle, genus2, mug, sphere, spool)" simulate --object teapot --out out.lcmlog
    reject "missing.off" simulate --mesh missing.off --out out.lcmlog
    reject "--image: expected WIDTHxHEIGHT" simulate --object spool --image 640by480 --out out.lcmlog
    reject "--up must be one of x, y, z, -x, -y, -z or a non-zero vector 'a,b,c' (got 'q')" simulate --mesh "$DATA/meshes/eight.off" --up q --out out.lcmlog
    reject "--up applies to --mesh only" simulate --object mug --up x --out out.lcmlog
    reject "--elevations: 'abc' is not a number" simulate --object spool --elevations 30,abc --out out.lcmlog
    reject "give --elevations or --heights, not both" simulate --object spool --elevations 30 --heights 0.4 --out out.lcmlog
    reject "--views must be at least 1" simulate --object spool --views 0 --out out.lcmlog
    reject "elevation must be in (-90, 90)" simulate --object spool --elevations 90 --out out.lcmlog
    reject "edge_dropout = 2" simulate --object spool --edge-dropout 2 --out out.lcmlog
    reject "focal lengths must be positive" simulate --object spool --fx -1 --out out.lcmlog
    reject "--format: expected depth or cloud" simulate --object spool --format pcl --out out.lcmlog
    reject "--axial: expected 3" simulate --object spool --axial 0.1,0.2 --out out.lcmlog
    reject "--truth-out: extension must be .off or .ply" simulate --object spool --truth-out t.obj --out out.lcmlog
    reject "does not exist" simulate --object spool "${SMALL[@]}" --out no/such/dir/out.lcmlog
    printf 'garbage\001\002\n' >bad.pcd
    reject "bad.pcd: corrupt PCD file" import-cloud bad.pcd --out out.lcmlog
    reject "nothere.pcd: no such file" import-cloud nothere.pcd --out out.lcmlog
    printf 'sensor_pose: {position: [0, 0], orientation: [1, 0, 0, 0]}\n' >bad_pose.yaml
    reject "bad_pose.yaml: key 'sensor_pose.position' must be a list of 3 numbers" \
      import-cloud "$DATA/clouds/coffee_mug_1_4_186.pcd" --pose bad_pose.yaml --out out.lcmlog
    reject "--pose: give one YAML for every file or one per file" \
      import-cloud "$DATA/clouds/coffee_mug_1_4_186.pcd" "$DATA/clouds/coffee_mug_1_4_186.pcd" "$DATA/clouds/coffee_mug_1_4_186.pcd" \
      --pose bad_pose.yaml --pose bad_pose.yaml --out out.lcmlog
    mkdir -p empty_dir
    reject "empty_dir: no .png depth images" import-depth empty_dir --out out.lcmlog
    mkdir -p bad_png && printf 'not a png' >bad_png/000000.png
    printf 'width: 8\nheight: 6\nfx: 10\nfy: 10\ncx: 3.5\ncy: 2.5\n' >bad_png/intrinsics.yaml
    reject "bad_png/000000.png: cannot decode" import-depth bad_png --out out.lcmlog
    printf 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx' >garbage.lcmlog
    check 2 stderr "garbage.lcmlog: event 0 at byte 0: bad sync word (not an LCM log" -- "$RC" info garbage.lcmlog
    check 2 stderr "nolog.lcmlog: no such log file" -- "$RC" info nolog.lcmlog
    ;;
  simulate_roundtrip)
    # Same command, same bytes; PNG + YAML frames import back to the same log;
    # clouds and PCD files.
    check 0 stdout "wrote a.lcmlog: 6 depth frames on ROPECAGE_DEPTH" -- \
      "$RC" simulate --object mug "${SMALL[@]}" --elevations 20,50 --stagger --seed 5 --out a.lcmlog --png-dir png --truth-out mug.off
    check 0 stdout "wrote b.lcmlog: 6 depth frames" -- \
      "$RC" simulate --object mug "${SMALL[@]}" --elevations 20,50 --stagger --seed 5 --out b.lcmlog
    cmp a.lcmlog b.lcmlog || fail "same command, different bytes"
    check 0 stdout "wrote c.lcmlog" -- "$RC" simulate --object mug "${SMALL[@]}" --elevations 20,50 --stagger --seed 6 --out c.lcmlog
    cmp -s a.lcmlog c.lcmlog && fail "another seed gave the same bytes"
    [ -f png/000005.png ] && [ -f png/000005.yaml ] && [ -f png/intrinsics.yaml ] || fail "PNG + YAML frames missing"
    [ -s mug.off ] || fail "truth mesh missing"
    check 0 stdout "wrote d.lcmlog: 6 depth frames" -- "$RC" import-depth png --out d.lcmlog
    # The same frames: every byte equal except the poses, which pass through a
    # rotation matrix (Eigen::Isometry3d) and so agree to rounding only.
    python3 - a.lcmlog d.lcmlog <<'PY' || fail "PNG + YAML frames did not import back to the same log"
import struct, sys
def events(path):
    b = open(path, "rb").read(); i = 0; out = []
    while i < len(b):
        sync, num, ts, cl, dl = struct.unpack(">IqqII", b[i:i + 28]); i += 28
        ch = b[i:i + cl]; i += cl; out.append((ch, b[i:i + dl])); i += dl
    return out
a, d = events(sys.argv[1]), events(sys.argv[2])
assert len(a) == len(d), (len(a), len(d))
for (ca, x), (cd, y) in zip(a, d):
    assert ca == cd and len(x) == len(y)
    pose = 28 + struct.unpack(">i", x[24:28])[0]  # after hash, utime, seq, frame_name
    assert x[:pose] == y[:pose] and x[pose + 56:] == y[pose + 56:], "bytes other than the pose differ"
    pa, pd = struct.unpack(">7d", x[pose:pose + 56]), struct.unpack(">7d", y[pose:pose + 56])
    assert max(abs(u - v) for u, v in zip(pa, pd)) < 1e-12, (pa, pd)
PY
    check 0 stdout "6 event(s), ROPECAGE_DEPTH: 6" -- "$RC" info a.lcmlog
    check 0 stdout "160x120" -- "$RC" info a.lcmlog
    check 0 stdout "wrote e.lcmlog: 6 clouds on ROPECAGE_CLOUD" -- \
      "$RC" simulate --object mug "${SMALL[@]}" --elevations 20,50 --stagger --seed 5 --format cloud --organized \
      --pcd-dir pcd --out e.lcmlog
    check 0 stdout "160x120  finite" -- "$RC" info e.lcmlog
    [ -f pcd/000003.pcd ] || fail "PCD frames missing"
    check 0 stdout "wrote f.lcmlog: 2 clouds on MY_CLOUDS" -- "$RC" import-cloud pcd/000000.pcd pcd/000001.pcd --channel MY_CLOUDS --out f.lcmlog
    check 0 stdout "frame world  160x120" -- "$RC" info f.lcmlog
    check 0 stdout "wrote g.lcmlog: 1 cloud on ROPECAGE_CLOUD" -- \
      "$RC" import-cloud "$DATA/clouds/coffee_mug_1_4_186.pcd" --pose "$DATA/clouds/coffee_mug_1_4_186.pose.yaml" --out g.lcmlog
    check 0 stdout "frame kinect  4382x1  finite 4382  colours 4382" -- "$RC" info g.lcmlog
    ;;
  bundled_reproducible)
    # Every bundled log (and truth mesh) is exactly what datasets/make_datasets.sh makes.
    bash "$DATA/make_datasets.sh" "$RC" "$WORK/logs" >stdout.txt 2>stderr.txt || fail "make_datasets.sh failed"
    n=0
    for f in "$DATA"/logs/*; do
      cmp "$f" "$WORK/logs/$(basename "$f")" || fail "$(basename "$f") differs from what make_datasets.sh makes (after changing the simulator or importer on purpose, regenerate: datasets/make_datasets.sh)"
      n=$((n + 1))
    done
    [ "$n" -ge 4 ] || fail "only $n bundled files"
    for f in "$WORK"/logs/*; do
      [ -e "$DATA/logs/$(basename "$f")" ] || fail "make_datasets.sh makes $(basename "$f"), which is not bundled"
    done
    ;;
  *)
    echo "unknown case $CASE" >&2
    exit 1
    ;;
esac
echo "PASS [$CASE]"
