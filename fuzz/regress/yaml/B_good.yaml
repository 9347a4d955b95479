B# Reconstruction stage options (ropecage::reconstruct::loadReconstructOptions):
# sensor views → the target object's oriented points → Poisson → a closed,
# consistently oriented 2-manifold standing on its support plane.
# Every option is listed with its default value, so this file gives the same
# result as no file. Any key you leave out keeps its default. Unknown sections
# or keys, values of the wrong type and invalid values are rejected, and the
# message names the key. Lengths are in metres (world frame), angles in degrees.
# Defaults were measured with bench/bench_reconstruct (numbers in BENCHMARKS.md).

cloud:
  up: [0, 0, 1]              # prior "up": constrains the plane search (plane.max_angle_deg) and is used when no support plane is found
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
  max_angle_deg: 30          # only planes whose normal is within this angle of cloud.up; 90 = any orientation; (0, 90]
  min_inliers: 200           # a plane needs at least this many inliers; >= 3
  min_inlier_fraction: 0.05  # ... and at least this fraction of the points; [0, 1]
  # A plane with more than 5% of the other points below it does not carry
  # the object and is rejected. No plane: up = cloud.up, ground = the
  # object's lowest point, and the status says so.

cluster:                     # pcl::EuclideanClusterExtraction of what is above the plane
  tolerance: 0.01            # points closer than this (m) are in one cluster; > 0
  min_size: 100              # smaller clusters are noise; >= 1
  max_size: 10000000         # larger clusters are dropped; >= min_size

target:                      # which cluster is the object
  choice: largest            # largest (most points) | nearest_to_view_centre (centroid closest to the sensors' optical axes) | index
  index: 0                   # for choice: index — clusters sorted by size, largest first; >= 0

normals:                     # pcl::NormalEstimationOMP, each normal turned towards the sensor of the view its point came from
  k: 20                      # neighbours of the PCA normal; in [3, 1000]
  threads: 0                 # OpenMP threads, 0 = all cores (the result does not depend on it); in [0, 256]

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

component:
  keep_object: true          # keep only the mesh component most of the object's points are nearest to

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
  offset_spacing: 0.3        # offset of the wrap from the surface = this × the spacing; > 0
  on_self_intersection: true # in fallback mode, also wrap when the repaired surface intersects itself

# Extra plugin files (.so) with more back-ends, relative to this file; also
# found through ROPECAGE_PLUGIN_PATH (colon-separated files or directories).
# Loaded only when `poisson.backend` is not an in-tree one, e.g.
# examples/plugin (ball pivoting): plugins: [../examples/plugin/build/ropecage_ball_pivoting.so]
plugins: []
