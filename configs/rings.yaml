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
  max_hole_edges: 100000     # holes with more border edges are left open, so the repair fails; in [3, 1000000]
  keep_largest_component_only: false  # drop every connected component except the largest

field:                       # approximate geodesic distance (AGD) from the ground (paper §III-A)
  method: steiner            # back-end (a field_solver plugin): steiner (Kanai–Suzuki virtual paths) or edge_graph (Dijkstra on mesh edges only)
  ground_tolerance: 0.001    # vertices within this fraction of the bbox diagonal of the lowest height along --up are the ground (sources); >= 0
  # Every other key of this section belongs to the back-end and is checked by it (unknown keys are rejected):
  steiner_points: 2          # steiner: Steiner points per edge, [1, 64] (more = closer to exact geodesics, slower); edge_graph takes no keys: remove it

rings:                       # initial rings = isocurves of the field (paper §III-B), and how they are stretched
  isovalues: 50              # k: uniform isovalues i/(k+1)·g_max, i = 1..k (the paper uses 50); 1..100000
  missed_branches: true      # add a ring on every branch (arc of the Reeb graph) that no uniform isovalue crosses
  merge_tolerance: 0.01      # merge rings closer than this fraction of the bbox diagonal (Hausdorff distance and length difference); >= 0
  early_merge: true          # stop stretching a ring as soon as it is within merge_tolerance of an already converged ring (it would merge anyway)
  early_sweep: true          # stop stretching a ring once half its strip lies in faces an earlier ring of its branch swept (it ends the same way)
  threads: 0                 # threads for stretching, stability and caging (with 2+, the homology basis and the flood run beside the field, the isocurve rings beside the homology loops and early stability tests); 0 = all hardware threads; 0..256; the result does not depend on it
  progress_faces: 100000     # log progress (step, %, elapsed, ETA) at info level for meshes with at least this many faces; 0 = never; >= 0
  coarse_above_faces: 150000 # meshes with at least this many faces are planned on a topology-preserving simplification first, rings finished on the full mesh; 0 = never; >= 0
  coarse_faces: 40000        # faces of that simplification; 1000..100000000

homology:                    # the solid's cycles, linking numbers, and rings started from the shortest loops of every linked class
  enabled: true              # also stretch the shortest loops of every linked class (finds cages no isocurve crosses, e.g. through a bolt hole)
  classes_per_genus: 2       # at most this many linked classes (times the genus), a greedy basis of them first; 0..100
  loops_per_class: 2         # initial rings per linked class; 0..100
  max_linking: 1             # only classes whose linking numbers are all within ±this; 1..1000
  roots: 8                   # shortest-path trees from up to this many split/merge critical points (besides the lowest vertex); 0..10000
  roots_per_genus: 2         # ... or up to this many per handle when that is more (roots = max(roots, roots_per_genus * genus)); 0..100
  root_budget: 2.0e6         # cap on those trees' work in vertices visited: roots at most max(2, root_budget / #vertices); 0..1e10
  root_spacing: 0.05         # roots closer than this fraction of the bbox diagonal to an earlier root are skipped; 0..10
  explore_rows: 64           # the shortest ring of each greedy-basis linked class is displaced 2, 4, 8, ... rows of vertices to each side (at most this many, and half its length) and stretched again; a shorter stable ring replaces it; 0 = off; 0..10000
  push_fraction: 0.001       # the solid's cycles are pushed inside by this fraction of the local edge length; in (0, 0.5)

stretch:                     # stretching rings into closed geodesics (paper §III-C)
  angle_tolerance: 1.0e-7    # push the ring across a vertex when its outer-side angle is below π minus this (radians); in [0, π)
  max_rounds: 5000           # cap on push rounds (each round pushes every qualifying vertex); a ring hitting it is unconverged; 0..10000000
  bisection_iterations: 50   # bisection steps for where the ring crosses its first edge; 1..10000
  collapse_length: 1.0e-6    # a ring shorter than this fraction of the bbox diagonal has collapsed to a point and is removed; >= 0

stability:                   # only strict local minima are rings
  enabled: true              # displace every ring to each side and stretch it again: collapses = dropped, comes back shorter = replaced
  length_tolerance: 1.0e-6   # "comes back" = no shorter than (1 - this) · its length; in [0, 1)
  max_descents: 16           # at most this many replacements by a shorter displaced copy; 0..1000

caging:                      # separating test, escape margin and cage kind of each ring
  sweep_levels: 128          # uniform field levels in (0, g_max) for the isocurve-sweep estimate of the escape margin; 1..100000
  min_escape_margin: 0.01    # a separating ring is a waist only if its escape margin is at least this fraction of its length, else dropped; >= 0

# Extra plugin files (.so) with more back-ends, relative to this file; also
# found through ROPECAGE_PLUGIN_PATH (colon-separated files or directories).
# Loaded only when a back-end name is not an in-tree one (docs/plugins.md).
plugins: []
