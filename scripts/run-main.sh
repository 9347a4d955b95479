#!/usr/bin/env bash
# The README's main command: installs dependencies, builds, runs the LCM
# pipeline (rc-launch: rc-reconstruct -> rc-rings -> rc-grasp) on the bundled
# recorded depth log, the recorded real scene (datasets/logs/milk_scene.lcmlog)
# and the meshes (scripts/run-pipeline.sh), and also plans one mesh and the
# real scene offline with rc-plan. Prints where the results are.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
OUT="${OUT:-$ROOT/out}"
MESH="${1:-$ROOT/datasets/meshes/eight.off}"
UP="${2:-z}"
"$ROOT/scripts/install-deps.sh"
"$ROOT/scripts/build.sh" -DROPECAGE_BUILD_TESTS=OFF -DROPECAGE_BUILD_BENCHMARKS=OFF
mkdir -p "$OUT"
OUT="$OUT" BUILD_DIR="$BUILD_DIR" "$ROOT/scripts/run-pipeline.sh"
name="$(basename "${MESH%.*}")"
"$BUILD_DIR/pipeline/rc-plan" "$MESH" --up "$UP" --config "$ROOT/configs/rings.yaml" \
  --out "$OUT/$name.result.json" --rings-ply "$OUT/$name.rings.ply" --grasps-ply "$OUT/$name.grasps.ply" \
  --mesh-out "$OUT/$name.mesh.ply" --html "$OUT/$name.html"
echo "offline results in $OUT: $name.result.json (docs/output-format.md), $name.rings.ply, $name.grasps.ply"
echo "  and $name.mesh.ply (open the PLYs together in MeshLab); $name.html shows it all in a browser"
# The real scene offline: every object on the floor, each reconstructed and planned on its own.
"$BUILD_DIR/pipeline/rc-plan" "$ROOT/datasets/clouds/milk_cartoon_all_small_clorox.pcd" --config "$ROOT/configs/rings.yaml" \
  --out "$OUT/milk_scene.result.json" --mesh-out "$OUT/milk_scene.mesh.ply" --html "$OUT/milk_scene.html" --log-level warn
echo "real scene: $OUT/milk_scene.result.json (objects: [...]), $OUT/milk_scene.mesh.ply (all objects),"
echo "  $OUT/milk_scene.mesh.object-N.ply (each object), $OUT/milk_scene.html; pipeline replay: $OUT/milk_scene_results.json"
