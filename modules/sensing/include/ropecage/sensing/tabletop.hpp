// ropecage/sensing/tabletop.hpp — from raw sensor views to the oriented points
// of one object standing on its support plane, with PCL (the tabletop recipe:
// filters, support plane, clusters, normals).
//
// Per view: points to the world frame (sensor_pose), non-finite points dropped, crop box (pcl::CropBox), voxel grid
// (pcl::VoxelGrid), statistical outlier removal (pcl::StatisticalOutlierRemoval,
// R. B. Rusu et al., "Towards 3D point cloud based object maps for household
// environments", RAS 56(11), 2008). Then on the merged views: support plane
// by RANSAC (pcl::SACSegmentation, M. A. Fischler, R. C. Bolles, CACM 24(6),
// 1981) whose normal, oriented towards the sensors, is `up` and whose
// height is the ground; removal of the plane's points and of everything
// below it; Euclidean clustering (pcl::EuclideanClusterExtraction); choice
// of the target cluster; normals by PCA of the k nearest neighbours
// (pcl::NormalEstimationOMP), each oriented towards the sensor of the view
// its point came from.
#pragma once

#include <string>
#include <vector>

#include "ropecage/sensing/view.hpp"
#include "ropecage/core/log.hpp"

namespace ropecage::sensing {

struct CropOptions {
  bool enabled = false;          ///< keep only points inside [min, max] (world frame, metres)
  Vec3 min = Vec3::Constant(-1.0);
  Vec3 max = Vec3::Constant(1.0);
};

struct PlaneOptions {
  bool enabled = true;           ///< look for a support plane at all
  double distance_threshold = 0.005;  ///< RANSAC inlier distance (m); also the height above the plane below which points are removed
  int max_iterations = 1000;     ///< RANSAC iterations
  /// Only planes whose normal is within this angle of `up` (options) are
  /// candidates (pcl::SACMODEL_PERPENDICULAR_PLANE); 90 = any orientation.
  double max_angle_deg = 30.0;
  int min_inliers = 200;         ///< fewer inliers: no plane
  double min_inlier_fraction = 0.05;  ///< fewer than this fraction of the merged points: no plane
};

struct ClusterOptions {
  double tolerance = 0.01;       ///< neighbour distance linking two points of one cluster (m)
  int min_size = 100;            ///< smaller clusters are discarded (noise)
  int max_size = 10000000;       ///< larger clusters are discarded
};

struct NormalOptions {
  int k = 20;                    ///< neighbours for the PCA normal
  int threads = 0;               ///< OpenMP threads of NormalEstimationOMP (0 = all cores); the result does not depend on it
};

struct CloudOptions {
  /// `up` used to constrain the plane search and when no plane is found
  /// (world frame, need not be unit).
  Vec3 up = Vec3::UnitZ();
  /// Fewer valid points than this at any step (input, after a filter, the
  /// chosen cluster) is an error.
  int min_points = 100;
  CropOptions crop;
  double voxel_leaf = 0.003;     ///< voxel-grid leaf size (m); 0 = no downsampling
  int outlier_mean_k = 20;       ///< statistical outlier removal: neighbours; 0 = off
  double outlier_std_mul = 2.0;  ///< …: points beyond mean + std_mul·σ of the mean neighbour distance are removed
  PlaneOptions plane;
  ClusterOptions cluster;
  /// Target object: "largest" (most points), "nearest_to_view_centre"
  /// (centroid closest to the optical axes of the views, on average) or
  /// "index" (clusters sorted by size, largest first: `target_index`).
  std::string target = "largest";
  int target_index = 0;
  NormalOptions normals;
};

/// Throws core::InputError naming the first invalid option.
void validateOptions(const CloudOptions& options);

/// Points in and out of one filter.
struct FilterStats {
  std::string step;              ///< "finite", "crop", "voxel_grid", "outliers", "plane", "below_plane", "cluster", "normals"
  int in = 0, out = 0;
};

struct CloudResult {
  bool ok = false;
  /// ok: "ok" or "ok; no support plane found (...): up from options, ground at
  /// the object's lowest point". Otherwise the error.
  std::string status;
  /// The chosen object's points, their unit normals (towards the sensor that
  /// saw them) and the index of the view each came from.
  std::vector<Vec3> points, normals;
  std::vector<int> view_of_point;
  Vec3 up = Vec3::UnitZ();       ///< unit: support plane normal towards the sensors, or options.up
  double ground_height = 0;      ///< up · p of the support plane (or of the object's lowest point)
  bool plane_found = false;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  ///< (up, −ground_height): up·p − ground_height = 0
  int plane_inliers = 0;
  std::vector<int> cluster_sizes;  ///< every cluster kept, largest first
  int chosen_cluster = -1;         ///< index into cluster_sizes
  double mean_spacing = 0;         ///< mean nearest-neighbour distance of the object's points (m)
  std::vector<FilterStats> filters;
  core::Timings timings;           ///< per step (ms)
};

/// Runs the whole chain on the views (points in each sensor frame, with its pose). Never throws
/// on bad data: the result says what was wrong (ok = false, status =
/// message). The messages, exactly:
///  - "no points: the views hold 0 points"
///  - "no valid points: all N points are NaN or infinite"
///  - "too few points after STEP: N left, min_points = M" (STEP: finite, crop, voxel_grid, outliers)
///  - "nothing above the support plane: all N points are on or below it"
///  - "no object: no cluster of at least M points above the support plane (N points left)"
///    (or "... in the cloud" when no plane was found)
///  - "target index I out of range: N clusters"
///  - "too few points in the chosen cluster: N, min_points = M"
/// Throws core::InputError on invalid options.
CloudResult processViews(const std::vector<View>& views, const CloudOptions& options = {});

}  // namespace ropecage::sensing
