// ropecage/cloud/view.hpp — one sensor view: a point cloud in the world
// frame with the pose of the sensor that took it, and the pinhole depth
// image it may come from.
//
// Conventions (PCL's): the sensor frame has +z along the optical axis, +x to
// the right of the image and +y down it; `sensor_pose` maps sensor
// coordinates to world coordinates, so its translation is the sensor's
// position — what a PCD file's VIEWPOINT header stores (tx ty tz qw qx qy qz).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"

namespace ropecage::cloud {

using core::Vec3;

struct View {
  /// Points in metres, world frame. NaN entries are "no return" and are
  /// normal in organized clouds (they are dropped by the processing).
  std::vector<Vec3> points;
  /// Organized layout: width · height == points.size() with height > 1; an
  /// unorganized cloud has height 1 (or 0 when empty).
  int width = 0, height = 0;
  /// Sensor frame → world frame.
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();
  /// File name or any label (used in messages).
  std::string name;

  Vec3 sensorOrigin() const { return sensor_pose.translation(); }
  /// The optical axis (+z of the sensor frame) in the world frame, unit.
  Vec3 opticalAxis() const { return sensor_pose.linear().col(2).normalized(); }
  /// Points that are finite (not NaN, not inf).
  int finitePoints() const;
};

/// Pinhole intrinsics of a depth camera (pixels): u = fx·x/z + cx, v = fy·y/z + cy.
struct PinholeIntrinsics {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0;
  double cx = 319.5, cy = 239.5;
};

/// A depth image: one depth per pixel along the optical axis, 0 = no return.
/// Stored as 16-bit PNG in millimetres (`depth_scale` = metres per unit).
struct DepthImage {
  int width = 0, height = 0;
  std::vector<std::uint16_t> depth;  ///< row-major, width · height entries
  double depth_scale = 0.001;        ///< metres per depth unit (Kinect / RealSense PNG: 1 mm)
};

/// Back-projects a depth image: pixel (u, v) with depth d > 0 becomes the
/// sensor-frame point d·scale·((u − cx)/fx, (v − cy)/fy, 1), then world
/// frame through `sensor_pose`. The view is organized (width × height) with
/// NaN where the depth is 0. Throws core::InputError when the image size does
/// not match the intrinsics or fx, fy are not positive.
View depthToView(const DepthImage& image, const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& sensor_pose,
                 const std::string& name = "depth");

}  // namespace ropecage::cloud
