#!/usr/bin/env bash
# out_of_tree_plugin.sh BUILD_DIR SOURCE_DIR WORK_DIR CMAKE GENERATOR
# (registered in tests/sdk/CMakeLists.txt; see there.) Prints
# "sdk: out-of-tree plugin OK" when every check passes, exits 1 on the first failure.
set -u
BUILD=$1 SRC=$2 WORK=$3 CMAKE=$4 GEN=$5
STAGE=$WORK/stage
VIEW=$SRC/datasets/clouds/coffee_mug_1_4_186.pcd
fail() { echo "FAIL: $*" >&2; for f in "$WORK"/*.txt; do [ -f "$f" ] && { echo "---- $f" >&2; tail -n 30 "$f" >&2; }; done; exit 1; }
step() { echo "sdk: $*"; }

rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || fail "cannot create $WORK"

step "staging the install into $STAGE"
"$CMAKE" --install "$BUILD" --prefix "$STAGE" >install.txt 2>&1 || fail "cmake --install failed"
for f in lib/cmake/ropecage/ropecageConfig.cmake lib/cmake/ropecage/ropecageConfigVersion.cmake \
         lib/ropecage/plugins/ropecage_pcl_poisson.so lib/ropecage/plugins/ropecage_open3d_poisson.so \
         lib/ropecage/plugins/ropecage_field_solvers.so include/ropecage/core/plugin.hpp bin/rc-plan; do
  [ -e "$STAGE/$f" ] || fail "the install lacks $f"
done
RC_PLAN=$STAGE/bin/rc-plan

step "building examples/plugin against it (find_package(ropecage), Release, -j2)"
LAUNCHER=()
if command -v ccache >/dev/null 2>&1; then LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
"$CMAKE" -S "$SRC/examples/plugin" -B "$WORK/build" -G "$GEN" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$STAGE" "${LAUNCHER[@]}" >configure.txt 2>&1 || fail "configuring the example failed"
"$CMAKE" --build "$WORK/build" -j2 >build.txt 2>&1 || fail "building the example failed"
PLUGIN=$WORK/build/ropecage_ball_pivoting.so
[ -f "$PLUGIN" ] || fail "no $PLUGIN"

# check_result JSON: the back-end's name and a closed mesh that validates.
check_result() {
  python3 - "$1" <<'PY' || fail "$1: wrong result"
import json, sys
r = json.load(open(sys.argv[1]))
rec = r["reconstruction"]
assert rec["backend"] == "ball_pivoting", rec["backend"]
assert rec["status"].startswith("ok"), rec["status"]
assert r["validation"]["ok"] is True, r["validation"]
assert rec["faces"] > 100 and rec["genus"] >= 0, rec
print("sdk: %s: backend %s, %d faces, genus %d, wrapped %s, %s" % (sys.argv[1], rec["backend"], rec["faces"],
      rec["genus"], rec["wrapped"], r["validation"]["summary"]))
PY
}

step "selected by config: backend: ball_pivoting, plugins: [its .so]"
cp "$SRC/examples/plugin/ball_pivoting.yaml" by_config.yaml  # plugins: [build/ropecage_ball_pivoting.so], relative to it
"$RC_PLAN" "$VIEW" --up z --no-grasps --out by_config.json --reconstruct-config by_config.yaml --log-level warn \
  >run_config.txt 2>&1 || fail "rc-plan with plugins: in the config failed"
check_result by_config.json

step "selected by config, found through ROPECAGE_PLUGIN_PATH"
printf 'poisson:\n  backend: ball_pivoting\n  radii: [1.5, 2.5, 4.0]\n' >by_env.yaml
ROPECAGE_PLUGIN_PATH=$WORK/build "$RC_PLAN" "$VIEW" --up z --no-grasps --out by_env.json \
  --reconstruct-config by_env.yaml --log-level warn >run_env.txt 2>&1 || fail "rc-plan with ROPECAGE_PLUGIN_PATH failed"
check_result by_env.json

step "without the plugin: the known back-ends and their installed plugin files"
"$RC_PLAN" "$VIEW" --up z --no-grasps --out none.json --reconstruct-config by_env.yaml >run_none.txt 2>&1
code=$?
[ $code -eq 2 ] || fail "without the plugin: exit $code, expected 2"
grep -qF "reconstructor: unknown back-end 'ball_pivoting' (known: open3d_poisson (from $STAGE/lib/ropecage/plugins/ropecage_open3d_poisson.so), pcl_poisson (from $STAGE/lib/ropecage/plugins/ropecage_pcl_poisson.so))" run_none.txt \
  || fail "without the plugin: not the expected message"

step "its options are checked by its factory"
printf 'poisson:\n  backend: ball_pivoting\n  radius: [2]\n' >bad.yaml
ROPECAGE_PLUGIN_PATH=$PLUGIN "$RC_PLAN" "$VIEW" --up z --no-grasps --out bad.json --reconstruct-config bad.yaml \
  >run_bad.txt 2>&1
code=$?
[ $code -eq 2 ] || fail "bad option: exit $code, expected 2"
grep -qF "reconstructor 'ball_pivoting': unknown key 'radius' (known: close, radii)" run_bad.txt \
  || fail "bad option: not the expected message"

step "a mesh run never opens extra plugins (a broken one on the path does not matter)"
printf 'not a plugin\n' >broken.so
ROPECAGE_PLUGIN_PATH=$WORK/broken.so "$RC_PLAN" "$SRC/datasets/meshes/spool.off" --up x --no-grasps --out mesh.json \
  --log-level warn >run_mesh.txt 2>&1 || fail "rc-plan on a mesh with a broken plugin on ROPECAGE_PLUGIN_PATH failed"

step "selected by config in rc-reconstruct (LCM, in a private network namespace): its status names the back-end"
if command -v unshare >/dev/null && unshare -n true 2>/dev/null; then
  cat >pipeline.yaml <<YAML
lcm_url: "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
stages:
  rc-reconstruct:
    config: by_config.yaml
    up: z              # an object-only crop: no support plane, up given
  rc-rings: {}
YAML
  unshare -n bash -c '
    ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo
    B='"$STAGE"'/bin
    "$B/rc-reconstruct" --config pipeline.yaml >reconstruct.txt 2>&1 & r=$!
    "$B/rc-rings" --config pipeline.yaml >rings.txt 2>&1 & g=$!
    "$B/rc-collect" --config pipeline.yaml --input cloud --final rings --expect 1 --timeout 120 --out lcm.json >collect.txt 2>&1 & c=$!
    for _ in $(seq 1 100); do grep -q "listening" reconstruct.txt rings.txt collect.txt 2>/dev/null &&       [ "$(cat reconstruct.txt rings.txt collect.txt | grep -c listening)" -ge 3 ] && break; sleep 0.1; done
    "$B/rc-source" --config pipeline.yaml --cloud '"$VIEW"' >source.txt 2>&1
    wait $c; rc=$?
    kill -INT $r $g; wait $r $g
    exit $rc' || fail "rc-reconstruct with the plugin: rc-collect saw no ring set"
  grep -q "backend ball_pivoting: ok" reconstruct.txt || fail "rc-reconstruct did not report the plugin back-end"
  python3 - lcm.json <<'PY' || fail "lcm.json: no rings planned on the plugin's mesh"
import json, sys
f = json.load(open(sys.argv[1]))["frames"]
assert len(f) == 1 and f[0]["done"] and f[0]["rings"] is not None and not f[0]["errors"], f
print("sdk: rc-reconstruct -> rc-rings: %d rings on the ball_pivoting mesh" % len(f[0]["rings"]["rings"]))
PY
else
  echo "sdk: (no network namespace here: the rc-reconstruct check is skipped)"
fi

echo "sdk: out-of-tree plugin OK"
