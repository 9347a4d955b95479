#!/usr/bin/env bash
# The README's main command: installs dependencies, builds, runs the LCM
# pipeline (rc-launch: rc-reconstruct -> rc-rings -> rc-grasp) on the bundled
# recorded depth log and meshes (scripts/run-pipeline.sh), and also plans one
# mesh offline with rc-plan. Prints where the results are.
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
