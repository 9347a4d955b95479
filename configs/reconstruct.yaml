# Reconstruction stage options (ropecage::reconstruct::loadReconstructOptions):
# sensor views → the target object's oriented points → Poisson → a closed,
# consistently oriented 2-manifold standing on its support plane.
# Every option is listed with its default value, so this file gives the same
# result as no file. Any key you leave out keeps its default. Unknown sections
# or keys, values of the wrong type and invalid values are rejected, and the
# message names the key. Lengths are in metres (world frame), angles in degrees.
# Defaults were measured with bench/bench_reconstruct (numbers in BENCHMARKS.md).

cloud:
  # up: [0, 0, 1]            # an "up" override (default: none, up is the support plane's normal towards the sensor).
  #                          # Given, it constrains the plane search (plane.max_angle_deg) and lets a frame without a
  #                          # support plane (an object-only crop) through: up from here, ground at the object's lowest point.
  fill_missing_depth: true   # single views: fill holes of an object's silhouette where nothing was measured (NaN),
                             #   keep those through which the sensor saw something farther (a handle seen through)
  min_points: 100            # fewer valid points than this at any step (input, after a filter, the chosen cluster) is an error; >= 1

crop:                        # pcl::CropBox, applied to every view (world frame)
  enabled: false             # keep only the points inside [min, max]
  min: [-1, -1, -1]          # box corner (m); min < max on every axis
  max: [1, 1, 1]

voxel:                       # pcl::VoxelGrid, per view (one centroid per occupied voxel)
  leaf_size: 0.003           # voxel edge (m); 0 = no downsampling; >= 0

outliers:                    # pcl::StatisticalOutlierRemoval, per view
  mean_k: 20                 # neighbours for the mean distance; 0 = off; in [0, 1000]
  std_mul: 2.0               # points beyond mean + std_mul·sigma of the neighbour distances are removed; > 0

plane:                       # support plane by RANSAC (pcl::SACSegmentation) on the merged views
  enabled: true              # false: no plane search (up from cloud.up, ground at the object's lowest point)
  distance_threshold: 0.005  # inlier distance (m); points less than this above the plane (and all below) are removed; > 0
  max_iterations: 1000       # RANSAC iterations; in [1, 1000000]
  max_angle_deg: 30          # with cloud.up given: only planes whose normal is within this angle of it; 90 = any; (0, 90]
  min_inliers: 200           # a candidate plane needs at least this many inliers; >= 3
  min_inlier_fraction: 0.0   # ... and at least this fraction of the points (0 = no such limit); [0, 1]
  max_planes: 4              # candidates: the largest planes, extracted one after the other; in [1, 64]
  search_leaf: 0.01          # RANSAC on a voxel-grid copy with this leaf (m), inliers counted in the full cloud; 0 = full cloud
  contact_height: 0.03       # an object stands on a plane when its lowest point is within this height of it (m); > 0
  min_support_ratio: 1.5     # ... and the plane's footprint is this many times as wide as the object (in-plane bbox diagonals); >= 0
  max_below_fraction: 0.05   # a candidate with more of its footprint's points clearly below it carries nothing; [0, 1]
  # The support plane is the candidate with the most points of object-sized
  # clusters standing on it (walls, floors beyond a table edge and
  # backgrounds carry none); when none carries anything, the largest one
  # (the errors then say what is above it). No candidate: "no support plane: ..."
  # (an error unless cloud.up is given; then up = cloud.up, ground = the
  # object's lowest point, and the status says so).

workspace:                   # the points above the support plane's footprint
  footprint: true            # pcl::ConvexHull of the plane's inliers + pcl::ExtractPolygonalPrismData; false = the whole half-space
  max_height: 0.6            # points higher above the plane than this (m) are not in the workspace; > 0

cluster:                     # pcl::EuclideanClusterExtraction of what is above the plane
  tolerance: 0.01            # points closer than this (m) are in one cluster; > 0
  min_size: 100              # smaller clusters are noise; >= 1
  max_size: 10000000         # larger clusters are dropped; >= min_size
  min_extent: 0.03           # an object's bounding-box diagonal (m) is at least this ...
  max_extent: 0.5            # ... and at most this; clusters outside are listed as rejected (result.json)

target:                      # which cluster is "the" object for single-object callers (rc-plan and rc-reconstruct reconstruct every object)
  choice: largest            # largest (most points) | nearest_to_view_centre (centroid closest to the sensors' optical axes) | index
  index: 0                   # for choice: index — clusters sorted by size, largest first; >= 0

normals:                     # pcl::NormalEstimationOMP, each normal turned towards the sensor of the view its point came from
  k: 20                      # neighbours of the PCA normal; in [3, 1000]
  threads: 0                 # OpenMP threads, 0 = all cores (the result does not depend on it); in [0, 256]

complete:                    # single views: the unseen back from the seen front (Bohg et al., "Mind the gap", ICRA 2011)
  mode: auto                 # auto (mirror when all of an object's points come from one view) | mirror | none
  silhouette_fraction: 0.1   # mirror plane (contains up, faces the view) at the median depth of the points in this outer
                             #   fraction of the lateral range on either side (a round object's axis); (0, 0.5]
  min_half_depth: 0.5        # ... at least this x the lateral half-width behind the nearest point (face-on boxes); >= 0

poisson:                     # surface reconstruction back-end (a reconstructor plugin)
  backend: pcl_poisson       # pcl_poisson (pcl::Poisson) | open3d_poisson (Open3D CreateFromPointCloudPoisson) | a plugin's
  # Every other key of this section belongs to the back-end and is checked by it (unknown keys are rejected):
  depth: 7                   # octree depth (2^depth cells across the reconstruction cube); [1, 12]
  scale: 1.1                 # reconstruction cube / bounding cube of the points; [1, 100]
  samples_per_node: 5.0      # pcl_poisson only (remove for open3d_poisson): minimum points per octree node (noisy data: 1.5-5); > 0
  point_weight: 4.0          # pcl_poisson only (remove for open3d_poisson): screening weight of the points; >= 0
  threads: 1                 # solver threads; 1 = deterministic (multithreaded Open3D Poisson is reported to crash); [1, 64]

trim:                        # density trimming (back-ends that return densities: open3d_poisson)
  density_quantile: 0.02     # remove the vertices below this quantile of the densities (holes are filled by repair); 0 = off; [0, 1)
  max_distance_spacing: 3.0  # remove faces farther than this x the point spacing from every input point (Poisson's
                             #   extrapolated balloon; repair closes the holes); 0 = off; >= 0

component:
  keep_object: true          # keep only the mesh component most of the object's points are nearest to
  topology_retries: 3        # single views: more handles than holes seen through -> Poisson again one octree level
                             #   coarser, at most this many times, then a larger alpha wrap (the lowest genus is kept;
                             #   the status says so); 0 = off
  poisson_cell_spacing: 2.0  # pcl/open3d Poisson: octree depth lowered (not below 5) so cells are >= this x the point
                             #   spacing (finer cells fit noise and cost 8x per level); 0 = always poisson.depth

repair:                      # core::repairMesh (CGAL Polygon Mesh Processing), run after Poisson and again after the cut
  fill_holes: true           # triangulate, refine and fair every hole
  fair_holes: true           # fairing after refinement
  max_hole_edges: 100000     # holes with more border edges are left open (then repair fails and the wrap takes over); in [3, 1000000]

cut:                         # cut away what lies below the ground and close the cut with a flat cap
  enabled: true
  offset: 0.0                # cut plane height above the ground (m)

wrap:                        # CGAL alpha_wrap_3: watertight, manifold, no self-intersections by construction
  mode: fallback             # fallback (when repair cannot close the surface) | always | never (report the error)
  alpha_spacing: 3.0         # alpha = this × the object's mean point spacing; openings narrower than about alpha are closed; > 0
  offset_spacing: 0.3        # offset of the wrap from the surface = this × the spacing; (0, 2]
  on_self_intersection: true # in fallback mode, also wrap when the repaired surface intersects itself
  below_points: 1000         # objects with fewer points are wrapped directly (no Poisson; not in mode never); >= 0

# Extra plugin files (.so) with more back-ends, relative to this file; also
# found through ROPECAGE_PLUGIN_PATH (colon-separated files or directories).
# Loaded only when `poisson.backend` is not an in-tree one, e.g.
# examples/plugin (ball pivoting): plugins: [../examples/plugin/build/ropecage_ball_pivoting.so]
plugins: []
