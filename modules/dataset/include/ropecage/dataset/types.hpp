// ropecage/dataset/types.hpp — depth frames and point clouds as recorded by a
// depth camera (simulated or real), independent of LCM. The LCM messages
// ropecage::depth_frame_t / point_cloud_t carry exactly these fields
// (conversions in ropecage/dataset/lcm_log.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"

namespace ropecage::dataset {

using core::Vec3;

/// Pinhole intrinsics in pixels. Pixel (u, v) is column u, row v; its centre
/// is at integer coordinates, so the optical axis of a 640×480 image with a
/// centred principal point hits (319.5, 239.5).
struct Intrinsics {
  int width = 640;    ///< image width, pixels
  int height = 480;   ///< image height, pixels
  double fx = 525.0;  ///< focal length along x, pixels
  double fy = 525.0;  ///< focal length along y, pixels
  double cx = 319.5;  ///< principal point x, pixels
  double cy = 239.5;  ///< principal point y, pixels
  /// Throws core::InputError (prefixed with `what`) unless width, height > 0,
  /// fx, fy > 0 and every value is finite.
  void validate(const std::string& what = "intrinsics") const;
  bool operator==(const Intrinsics& o) const {
    return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy;
  }
};

/// A rigid pose: the frame's origin and orientation in a parent frame. Stored
/// as position + unit quaternion (w, x, y, z), exactly as in pose_t, so a
/// pose survives an LCM round trip bit for bit.
struct Pose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  /// Maps child-frame coordinates to parent-frame coordinates.
  Eigen::Isometry3d transform() const;
  static Pose fromTransform(const Eigen::Isometry3d& t);
};

/// Pose of a camera (optical frame: z forward, x right, y down) at `eye`
/// looking at `target`, image rows pointing down along -`up` as far as possible.
/// Throws core::InputError when eye == target or the view direction is parallel to up.
Pose lookAt(const Vec3& eye, const Vec3& target, const Vec3& up = Vec3::UnitZ());

/// One depth image with its intrinsics and camera pose (what depth_frame_t carries).
struct DepthFrame {
  std::int64_t utime = 0;              ///< microseconds since the Unix epoch (time of the data)
  std::int64_t seq = 0;                ///< sequence number of the frame
  std::string frame_name = "world";    ///< frame the camera pose is expressed in
  Pose camera_pose;                    ///< optical frame (z forward, x right, y down) in frame_name
  Intrinsics intrinsics;
  double depth_scale = 0.001;          ///< metres per depth unit
  /// Row-major depth in depth_scale units, width·height values; 0 = no
  /// measurement. Values must be ≤ 32767 (depth_frame_t stores int16).
  std::vector<std::uint16_t> depth;

  std::uint16_t at(int u, int v) const { return depth[static_cast<size_t>(v) * intrinsics.width + u]; }
  /// Depth in metres at pixel (u, v); 0 when missing.
  double metres(int u, int v) const { return at(u, v) * depth_scale; }
  int validPixels() const;
};

/// One view as a point cloud in frame_name (what point_cloud_t carries).
struct Cloud {
  std::int64_t utime = 0;
  std::int64_t seq = 0;
  std::string frame_name = "world";
  Pose sensor_pose;                    ///< pose of the sensor that took the view, in frame_name
  /// Organized: image width and height (NaN marks a missing point);
  /// unorganized: width = number of points, height = 1.
  int width = 0;
  int height = 1;
  std::vector<float> x, y, z;          ///< metres
  std::vector<std::int32_t> rgb;       ///< empty, or one packed 0x00RRGGBB per point

  int size() const { return static_cast<int>(x.size()); }
  /// Points with finite coordinates.
  int finitePoints() const;
  /// Throws core::InputError (prefixed with `what`) when the arrays
  /// disagree with width·height or each other.
  void validate(const std::string& what = "cloud") const;
};

/// Back-projects a depth frame into a cloud in the frame's frame_name
/// (points = camera_pose · (K⁻¹ (u, v, 1) · depth)); sensor_pose = camera_pose,
/// same utime, seq, frame_name. `organized`: keep width × height with NaN for
/// missing pixels; otherwise only valid pixels, row-major (width = count, height = 1).
Cloud depthToCloud(const DepthFrame& frame, bool organized = false);

/// Parses a direction: x, y, z, -x, -y, -z or "a,b,c" (normalised). Throws core::InputError.
Vec3 parseDirection(const std::string& text);

}  // namespace ropecage::dataset
