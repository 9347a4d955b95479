 are in metres (world frame), angles in degrees.
# Defaults were measured with bench/bench_reconstruct (numbers in BENCHMARKS.md).

cloud:
  up: [0, 0, 1]              # prior "up": constrains the plane search (alpne.max_angle_deg) and is used when no support plane is found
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

plane:        result as no file. Any key you leave out keeps its default. Unknown sections
# or keys, values of the wrong type and invalid values are rejected, and the
# message names the key. Lengths are in metres (world frame), angles in degrees.
# Defaults were measured with bench/bench_reconstruct (numbers in BENCHMARKS.md).

cloud:
  up: [0, 0, 1]              # prior "up": constrains the plane search (alpne.max_angle_deg) and is used when no support plane is found
  min_points: 100            # fewer valid points than this at any step (input, after a filter, the chosen cluster) is an ein_inlier_fraction: 0.05  # ... and at least this fraction of the points; [0, 1]
  # A plane with more than 5% of the other points below it does not carry
  # thArings$
  
