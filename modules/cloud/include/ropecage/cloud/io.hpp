// ropecage/cloud/io.hpp — reading views: PCD and PLY point clouds through
// PCL, 16-bit depth PNGs through OpenCV, and the views YAML that gives poses
// (and intrinsics) to files that carry none.
//
// Every failure throws core::InputError with the file name and the problem.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ropecage/cloud/view.hpp"

namespace ropecage::cloud {

/// Reads a PCD file (ASCII, binary or binary_compressed; any fields as long
/// as x, y and z are there — extra fields such as rgb, normals or the
/// Washington RGB-D Object Dataset's imX imY are ignored). The VIEWPOINT
/// header (tx ty tz qw qx qy qz) becomes the sensor pose; the quaternion is
/// normalised (a zero quaternion is an error). Organized clouds keep their
/// width × height and NaNs. A file with 0 points gives an empty view.
View loadPcd(const std::string& path);

/// Reads the vertices of a PLY file (point cloud or mesh; faces are
/// ignored) with `sensor_pose` as its pose (PLY has no viewpoint field).
View loadPly(const std::string& path, const Eigen::Isometry3d& sensor_pose);

/// Writes a view as a binary PCD with its pose in VIEWPOINT (organized
/// layout kept). For tests and tools.
void savePcd(const std::string& path, const View& view);

/// Reads a single-channel 16-bit PNG (depth in units of `depth_scale` metres).
DepthImage loadDepthPng(const std::string& path, double depth_scale = 0.001);
/// Writes a 16-bit PNG.
void saveDepthPng(const std::string& path, const DepthImage& image);

/// Per-file settings from a views YAML (see loadViews).
struct ViewSpec {
  std::optional<Eigen::Isometry3d> sensor_pose;  ///< from `viewpoint: [tx, ty, tz, qw, qx, qy, qz]`
  std::optional<PinholeIntrinsics> intrinsics;   ///< from `intrinsics: {width, height, fx, fy, cx, cy}`
  double depth_scale = 0.001;                    ///< `depth_scale` (metres per PNG unit)
};

/// Parses a views YAML:
///
///     views:
///       - file: side.ply                       # matched by path as given, or by file name
///         viewpoint: [0.6, 0, 0.3, 0.5, -0.5, 0.5, -0.5]  # tx ty tz qw qx qy qz, like PCD's VIEWPOINT
///       - file: top.png                        # depth PNG: needs intrinsics too
///         viewpoint: [0, 0, 0.8, 0, 1, 0, 0]
///         intrinsics: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5}
///         depth_scale: 0.001
///
/// Unknown keys, wrong types and repeated files are rejected with the key's
/// name. Keys of the map are the `file` strings.
std::map<std::string, ViewSpec> loadViewSpecs(const std::string& views_yaml);

/// Loads one view per path, by extension: `.pcd` (pose from VIEWPOINT, or
/// from the YAML when it lists the file), `.ply` (pose from the YAML,
/// required), `.png` (16-bit depth: pose and intrinsics from the YAML,
/// required). `views_yaml` may be empty when no file needs it.
std::vector<View> loadViews(const std::vector<std::string>& paths, const std::string& views_yaml = "");

}  // namespace ropecage::cloud
