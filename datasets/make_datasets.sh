#!/usr/bin/env bash
# Makes the bundled LCM logs in datasets/logs/. These are the exact commands
# recorded in datasets/README.md ("Recorded datasets"), run from datasets/.
#
#   datasets/make_datasets.sh [RC_DATASET] [OUT_DIR]
#
# RC_DATASET defaults to build/datasets/tools/rc-dataset, OUT_DIR to
# datasets/logs. Same binary, same bytes: the CTest test
# rc_dataset.bundled_reproducible runs this into a scratch directory and
# compares every file with the bundled one.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rc="$(realpath "${1:-$HERE/../build/datasets/tools/rc-dataset}")"
out="$(realpath -m "${2:-$HERE/logs}")"
mkdir -p "$out"
cd "$HERE"

# Spool / bottle neck (built-in core::shapes::spool: flanges R 40 mm, neck r 20 mm, height 100 mm).
"$rc" simulate --object spool --views 8 --radius 0.5 --elevations 25,55 --stagger --crop-margin 60 --seed 1 \
  --out "$out/sim_spool.lcmlog" --truth-out "$out/sim_spool.truth.off"
# Object with a handle (built-in mug: revolved cup + torus handle).
"$rc" simulate --object mug --views 8 --radius 0.5 --elevations 25,55 --stagger --crop-margin 60 --seed 2 \
  --out "$out/sim_mug.lcmlog" --truth-out "$out/sim_mug.truth.off"
# Genus 2 (CGAL's figure-eight, standing on its end, 200 mm tall).
"$rc" simulate --mesh meshes/eight.off --up z --size 0.2 --views 8 --radius 0.5 --elevations 25,55 --stagger \
  --crop-margin 60 --seed 3 --out "$out/sim_eight.lcmlog" --truth-out "$out/sim_eight.truth.off"
# Real Kinect capture (one view of a coffee mug).
"$rc" import-cloud clouds/coffee_mug_1_4_186.pcd --pose clouds/coffee_mug_1_4_186.pose.yaml \
  --out "$out/kinect_coffee_mug.lcmlog"
# Real Kinect scene (PCL's test frame: several objects on a carpeted floor; camera frame, VIEWPOINT identity).
"$rc" import-cloud clouds/milk_cartoon_all_small_clorox.pcd --out "$out/milk_scene.lcmlog"
