#!/usr/bin/env bash
# Makes the README's pictures: one figure per bundled dataset (paper Fig. 6 /
# Fig. 8 style: rings on the mesh, and the best grasps beside them when some
# grasp is accepted), rendered by `rc-plan --png` in headless Chromium.
#   * the meshes the main job plans (scripts/run-pipeline.sh, run-main.sh):
#     spool (axis x), eight, pipe, mushroom (open: --repair);
#   * the recorded logs, planned from their views with `rc-plan --log`.
# Writes docs/img/fig-<name>.png (and, with KEEP=1, the pages and results
# next to them in $OUT). Needs a build (BUILD_DIR, default build/) and
# Chromium (scripts/install-deps.sh).
#   scripts/make-figures.sh            # all of them
#   scripts/make-figures.sh spool mug  # only those whose name contains a word
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
OUT="${OUT:-$ROOT/out/figures}"
IMG="$ROOT/docs/img"
RC_PLAN="$BUILD_DIR/pipeline/rc-plan"
SIZE=1200x600  # rings | grasps; rc-plan makes it 675x600 (rings only) when no grasp is accepted
[ -x "$RC_PLAN" ] || { echo "make-figures: no $RC_PLAN (run scripts/build.sh first)" >&2; exit 2; }
mkdir -p "$OUT" "$IMG"
cd "$ROOT"  # paths in the figures' titles are relative to the repository

# name | rc-plan input arguments
FIGURES=(
  "spool|datasets/meshes/spool.off --up x"
  "eight|datasets/meshes/eight.off --up z"
  "pipe|datasets/meshes/pipe.off --up z"
  "mushroom|datasets/meshes/mushroom.off --up z --repair"
  "sim_spool|--log datasets/logs/sim_spool.lcmlog"
  "sim_mug|--log datasets/logs/sim_mug.lcmlog"
  "sim_eight|--log datasets/logs/sim_eight.lcmlog"
  "kinect_coffee_mug|--log datasets/logs/kinect_coffee_mug.lcmlog --up z"
)
made=0
for entry in "${FIGURES[@]}"; do
  name="${entry%%|*}"
  read -r -a args <<< "${entry#*|}"
  if [ $# -gt 0 ]; then
    want=0
    for w in "$@"; do [[ "$name" == *"$w"* ]] && want=1; done
    [ $want = 1 ] || continue
  fi
  "$RC_PLAN" "${args[@]}" --out "$OUT/$name.result.json" --html "$OUT/$name.html" --png "$IMG/fig-$name.png" \
    --png-size "$SIZE" --log-level warn > "$OUT/$name.log"
  echo "make-figures: docs/img/fig-$name.png ($(tail -1 "$OUT/$name.log"))"
  made=$((made + 1))
done
[ "${KEEP:-0}" = 1 ] || rm -f "$OUT"/*.html
echo "make-figures: $made figure(s) in docs/img; results in $OUT"
