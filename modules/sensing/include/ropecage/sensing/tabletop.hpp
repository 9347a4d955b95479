// ropecage/sensing/tabletop.hpp — from raw sensor views to the oriented points
// of every object standing on their support plane, with PCL (the tabletop
// recipe: filters, support plane, workspace prism, clusters, normals).
//
// Per view: points to the world frame (sensor_pose: PCL's VIEWPOINT, the
// sensor's pose in the world), non-finite points dropped, crop box
// (pcl::CropBox), voxel grid (pcl::VoxelGrid), statistical outlier removal
// (pcl::StatisticalOutlierRemoval, R. B. Rusu et al., "Towards 3D point cloud
// based object maps for household environments", RAS 56(11), 2008). Then on
// the merged views:
//  - support plane: the few largest planes by RANSAC (pcl::SACSegmentation,
//    M. A. Fischler, R. C. Bolles, CACM 24(6), 1981), extracted one after the
//    other from a coarse copy of the cloud; each is oriented towards the
//    sensors; a candidate with points clearly below it inside its own
//    footprint does not carry anything (it is an object's face or a wall seen
//    from behind); among the rest the one with the most points of
//    object-sized clusters standing on it (their lowest point within
//    plane.contact_height) is the support; when nothing stands on any, the
//    largest one with nothing object-sized above it, if it holds at least
//    half of the frame's points (a table seen alone; the errors then say
//    what is above it), else no plane. Up = its normal towards the
//    sensors; no orientation is assumed unless `up_given` (an override).
//  - workspace: the points above the plane's footprint (pcl::ConvexHull of
//    its inliers, pcl::ExtractPolygonalPrismData) up to workspace.max_height;
//  - objects: Euclidean clusters (pcl::EuclideanClusterExtraction) of the
//    workspace, kept when their size (points, bounding-box diagonal in
//    metres) is within the limits; each gets normals by PCA of its k nearest
//    neighbours (pcl::NormalEstimationOMP), each oriented towards the sensor
//    of the view its point came from.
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
  /// With CloudOptions::up_given, only planes whose normal is within this
  /// angle of `up` are candidates (pcl::SACMODEL_PERPENDICULAR_PLANE); 90 =
  /// any orientation. Without up_given every orientation is a candidate.
  double max_angle_deg = 30.0;
  int min_inliers = 200;         ///< fewer inliers (in the full-resolution cloud): not a candidate
  double min_inlier_fraction = 0.0;  ///< fewer than this fraction of the merged points: not a candidate (0 = no such limit)
  int max_planes = 4;            ///< candidates: the largest planes, extracted one after the other
  /// RANSAC runs on a voxel-grid copy with this leaf (m; the larger of it and
  /// the voxel leaf); inliers are then counted in the full cloud. 0 = full cloud.
  double search_leaf = 0.01;
  /// An object stands on a plane when its lowest point is within this height of it (m) ...
  double contact_height = 0.03;
  /// ... and the plane's footprint is at least this many times as wide as the
  /// object (bounding-box diagonals in the plane): a flat patch of an object
  /// does not carry the rest of it.
  double min_support_ratio = 1.5;
  /// A candidate with more than this fraction of the points of its footprint
  /// prism clearly (3 inlier distances) below it carries nothing.
  double max_below_fraction = 0.05;
};

/// The points above the support plane's footprint that may belong to objects.
struct WorkspaceOptions {
  /// Keep only the points above the convex hull of the plane's inliers
  /// (pcl::ConvexHull + pcl::ExtractPolygonalPrismData); false = above the
  /// infinite plane.
  bool footprint = true;
  double max_height = 0.6;       ///< points higher than this above the plane are not in the workspace (m)
};

struct ClusterOptions {
  double tolerance = 0.01;       ///< neighbour distance linking two points of one cluster (m)
  int min_size = 100;            ///< smaller clusters are discarded (noise)
  int max_size = 10000000;       ///< larger clusters are discarded
  /// An object's bounding-box diagonal (m) must be within [min_extent,
  /// max_extent]; clusters outside are listed as rejected, with the reason.
  double min_extent = 0.03;
  double max_extent = 0.5;
};

struct NormalOptions {
  int k = 20;                    ///< neighbours for the PCA normal
  int threads = 0;               ///< OpenMP threads of NormalEstimationOMP (0 = all cores); the result does not depend on it
};

struct CloudOptions {
  /// An `up` override (world frame, need not be unit), used only when
  /// `up_given`: it constrains the plane search (plane.max_angle_deg) and,
  /// when no support plane is found, makes the whole cloud the workspace
  /// (an object-only crop) with the ground at the object's lowest point.
  /// Without it, up comes from the support plane and no plane is an error.
  Vec3 up = Vec3::UnitZ();
  bool up_given = false;
  /// Fewer valid points than this at any step (input, after a filter, the
  /// chosen cluster) is an error.
  int min_points = 100;
  CropOptions crop;
  double voxel_leaf = 0.003;     ///< voxel-grid leaf size (m); 0 = no downsampling
  int outlier_mean_k = 20;       ///< statistical outlier removal: neighbours; 0 = off
  double outlier_std_mul = 2.0;  ///< …: points beyond mean + std_mul·σ of the mean neighbour distance are removed
  PlaneOptions plane;
  WorkspaceOptions workspace;
  ClusterOptions cluster;
  /// Target object: "largest" (most points), "nearest_to_view_centre"
  /// (centroid closest to the optical axes of the views, on average) or
  /// "index" (clusters sorted by size, largest first: `target_index`).
  std::string target = "largest";
  int target_index = 0;
  NormalOptions normals;
  /// Single-view objects: holes of the object's silhouette in the sensor's
  /// image where nothing was measured (NaN depth) are filled with points at
  /// the depth of their border, so a hole is never invented from missing
  /// depth; holes through which the sensor saw something farther (a handle
  /// seen through) are kept.
  bool fill_missing_depth = true;
};

/// Throws core::InputError naming the first invalid option.
void validateOptions(const CloudOptions& options);

/// Points in and out of one filter.
struct FilterStats {
  std::string step;              ///< "finite", "crop", "voxel_grid", "outliers", "plane", "below_plane", "cluster", "normals"
  int in = 0, out = 0;
};

/// One object: a cluster above the support plane.
struct ObjectCloud {
  int id = 0;                    ///< index in CloudResult::objects (clusters sorted by size, largest first)
  std::vector<Vec3> points, normals;  ///< world frame; unit normals towards the sensor that saw the point
  std::vector<int> view_of_point;
  int cluster_points = 0;        ///< points of the cluster (before normals)
  Vec3 centroid = Vec3::Zero();
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();  ///< world-axis-aligned bounding box
  double mean_spacing = 0;       ///< mean nearest-neighbour distance (m)
  double distance_to_view_axis = 0;  ///< centroid to the views' optical axes, mean (m)
  double range = 0;              ///< centroid to the nearest sensor (m)
  /// Points added in holes of its silhouette where the sensor measured
  /// nothing (CloudOptions::fill_missing_depth); they are at the end of `points`.
  int filled_points = 0;
  /// Single views: holes of its silhouette through which the sensor saw
  /// something farther (the most handles its surface can honestly have);
  /// −1 when not known (fused views, filling off).
  int see_through_holes = -1;
};

/// A cluster that is not an object, and why.
struct RejectedCluster {
  int points = 0;
  double extent = 0;             ///< bounding-box diagonal (m)
  Vec3 centroid = Vec3::Zero();
  std::string reason;            ///< e.g. "too small: 2.1 cm diagonal, min_extent 3 cm"
};

/// A support-plane candidate, as judged.
struct PlaneCandidate {
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  ///< oriented towards the sensors
  int inliers = 0;               ///< in the full-resolution cloud
  int object_points = 0;         ///< points of object-sized clusters standing on it (coarse copy)
  int floating_points = 0;       ///< points of object-sized clusters above it that do not touch it
  double below_fraction = 0;     ///< of its footprint prism's points, clearly below it
  std::string verdict;           ///< "support", "carries nothing", "points below it", ...
};

struct CloudResult {
  bool ok = false;
  /// ok: "ok" or "ok; no support plane found (...): up from options, ground at
  /// the object's lowest point". Otherwise the error.
  std::string status;
  /// Every object, largest first.
  std::vector<ObjectCloud> objects;
  std::vector<RejectedCluster> rejected;
  std::vector<PlaneCandidate> plane_candidates;
  int workspace_points = 0;      ///< points above the footprint, before clustering
  /// The chosen object's (CloudOptions::target) points, their unit normals
  /// (towards the sensor that saw them) and the index of the view each came from.
  std::vector<Vec3> points, normals;
  std::vector<int> view_of_point;
  Vec3 up = Vec3::UnitZ();       ///< unit: support plane normal towards the sensors, or options.up
  double ground_height = 0;      ///< up · p of the support plane (or of the object's lowest point)
  bool plane_found = false;
  Eigen::Vector4d plane = Eigen::Vector4d::Zero();  ///< (up, −ground_height): up·p − ground_height = 0
  int plane_inliers = 0;
  std::vector<int> cluster_sizes;  ///< every object kept, largest first (sizes of `objects`)
  int chosen_cluster = -1;         ///< index into cluster_sizes / objects
  double mean_spacing = 0;         ///< mean nearest-neighbour distance of the object's points (m)
  std::vector<FilterStats> filters;
  std::vector<Vec3> sensor_origins;  ///< each view's sensor position (world frame), index = view_of_point
  int see_through_holes = -1;      ///< of the chosen object (ObjectCloud::see_through_holes)
  core::Timings timings;           ///< per step (ms)
};

/// Runs the whole chain on the views (points in each sensor frame, with its pose). Never throws
/// on bad data: the result says what was wrong (ok = false, status =
/// message). The messages, exactly:
///  - "no points: the views hold 0 points"
///  - "no valid points: all N points are NaN or infinite"
///  - "too few points after STEP: N left, min_points = M" (STEP: finite, crop, voxel_grid, outliers)
///  - "no support plane: STATUS" where STATUS says what the candidates were
///    (only without CloudOptions::up_given; with it the whole cloud is the workspace)
///  - "nothing above the support plane: all N points are on or below it"
///  - "empty workspace: no point above the support plane's footprint up to H m (N points above the plane outside it)"
///  - "no object: no cluster of at least M points above the support plane (N points left)"
///    (or "... in the cloud" when no plane was found)
///  - "no object: REASON" when every cluster is outside the size limits, REASON
///    being the largest cluster's (e.g. "the largest cluster (140 points) is too small: 2.1 cm diagonal, min_extent 3 cm")
///  - "target index I out of range: N clusters"
///  - "too few points in the chosen cluster: N, min_points = M"
/// Throws core::InputError on invalid options.
CloudResult processViews(const std::vector<View>& views, const CloudOptions& options = {});

}  // namespace ropecage::sensing
