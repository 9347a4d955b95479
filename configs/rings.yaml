# rc-plan options (rc-plan MESH --config configs/rings.yaml ...).
# Every option that rc-plan reads is listed here with its default value, so
# running with this file gives the same result as running without --config.
# Any key you leave out keeps its default. Unknown sections or keys, values of
# the wrong type and invalid values are rejected (exit code 2), and the message
# names the key. Lengths are in metres and angles in radians.

load:
  weld: true                 # merge vertices with identical coordinates (OBJ/STL soups repeat every vertex once per face)
  weld_tolerance: 0.0        # also merge vertices closer than this (metres); 0 = exact duplicates only; >= 0

repair:                      # used only with --repair (CGAL Polygon Mesh Processing)
  fill_holes: true           # triangulate, refine and fair every hole
  fair_holes: true           # fairing after refinement (needs Eigen)
  max_hole_edges: 100000     # holes with more border edges are left open, so the repair fails; >= 3
  keep_largest_component_only: false  # drop every connected component except the largest

field:                       # approximate geodesic distance (AGD) from the ground (paper §III-A)
  method: steiner            # back-end (a field_solver plugin): steiner (Kanai–Suzuki virtual paths) or edge_graph (Dijkstra on mesh edges only)
  ground_tolerance: 0.001    # vertices within this fraction of the bbox diagonal of the lowest height along --up are the ground (sources); >= 0
  # Every other key of this section belongs to the back-end and is checked by it (unknown keys are rejected):
  steiner_points: 2          # steiner: Steiner points per edge, [1, 64] (more = closer to exact geodesics, slower); edge_graph takes no keys: remove it

rings:                       # initial rings = isocurves of the field (paper §III-B)
  isovalues: 50              # k: uniform isovalues i/(k+1)·g_max, i = 1..k (the paper uses 50); >= 1
  missed_branches: true      # add a ring between consecutive critical values that no uniform isovalue separates
  merge_tolerance: 0.01      # merge rings closer than this fraction of the bbox diagonal (Hausdorff distance and length difference); >= 0
  early_merge: true          # stop stretching a ring as soon as it is within merge_tolerance of an already converged ring (it would merge anyway)

stretch:                     # stretching rings into closed geodesics (paper §III-C)
  angle_tolerance: 1.0e-7    # push the ring across a vertex when its outer-side angle is below π minus this (radians); >= 0
  max_rounds: 5000           # cap on push rounds (each round pushes every qualifying vertex); a ring hitting it is unconverged; >= 0
  bisection_iterations: 50   # bisection steps for where the ring crosses its first edge; >= 1
  collapse_length: 1.0e-6    # a ring shorter than this fraction of the bbox diagonal has collapsed to a point and is removed; >= 0

caging:                      # separating test and escape margin of each ring
  sweep_levels: 128          # uniform field levels in (0, g_max) for the isocurve-sweep estimate of the escape margin; >= 1

# Extra plugin files (.so) with more back-ends, relative to this file; also
# found through ROPECAGE_PLUGIN_PATH (colon-separated files or directories).
# Loaded only when a back-end name is not an in-tree one (docs/plugins.md).
plugins: []
