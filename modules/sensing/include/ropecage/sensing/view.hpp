// ropecage/sensing/view.hpp — what a depth sensor gives: a view (a point
// cloud in the sensor's frame with the sensor's pose) and a depth frame (a
// depth image with its pinhole intrinsics and the camera's pose).
//
// Frames (PCL's convention, pcl::PointCloud::sensor_origin_ /
// sensor_orientation_, a PCD file's VIEWPOINT): points are in the sensor
// frame; `sensor_pose` maps sensor coordinates to the world (the frame named
// `frame_name`), so its translation is the sensor's position. A camera's
// optical frame has +z along the line of sight, +x to the right of the
// image and +y down it. Pinhole model: pixel (u, v) (column u, row v, its
// centre at integer coordinates) sees the ray through
// ((u − cx)/fx, (v − cy)/fy, 1) of the optical frame.
//
// Header-only: these types carry data between modules (transport converts
// them to and from LCM messages) without linking the sensing library.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"

namespace ropecage::sensing {

using core::Vec3;

/// Pinhole intrinsics in pixels: u = fx·x/z + cx, v = fy·y/z + cy.
struct Intrinsics {
  int width = 640;    ///< image width, pixels
  int height = 480;   ///< image height, pixels
  double fx = 525.0;  ///< focal length along x, pixels
  double fy = 525.0;  ///< focal length along y, pixels
  double cx = 319.5;  ///< principal point x, pixels
  double cy = 239.5;  ///< principal point y, pixels

  /// tan(85°): the widest half field of view accepted.
  static constexpr double kMaxTanHalfFov = 11.430052302761343;
  /// Throws core::InputError (prefixed with `what`) unless width, height > 0,
  /// fx, fy > 0, every value is finite and the field of view (from the
  /// principal point to the farther image edge) is at most 85° each way.
  void validate(const std::string& what = "intrinsics") const {
    std::ostringstream msg;
    if (width <= 0 || height <= 0)
      msg << "image size " << width << "x" << height << " is not positive";
    else if (!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy)))
      msg << "non-finite intrinsics";
    else if (!(fx > 0 && fy > 0))
      msg << "focal lengths must be positive (fx " << fx << ", fy " << fy << ")";
    else if (std::max(std::abs(cx), std::abs(width - cx)) > kMaxTanHalfFov * fx ||
             std::max(std::abs(cy), std::abs(height - cy)) > kMaxTanHalfFov * fy)
      // A tiny focal length throws the points kilometres away, and every later step pays for it.
      msg << "field of view wider than 170 degrees (fx " << fx << ", fy " << fy << " for " << width << "x" << height
          << " pixels): not a pinhole depth camera";
    else
      return;
    throw core::InputError(what + ": " + msg.str());
  }
  bool operator==(const Intrinsics& o) const {
    return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy;
  }
};

/// Throws core::InputError (prefixed with `what`) unless `pose` is finite and
/// its linear part a rotation (orthonormal, det +1, to 1e-6).
inline void validatePose(const Eigen::Isometry3d& pose, const std::string& what) {
  const Eigen::Matrix3d r = pose.linear();
  if (!pose.matrix().allFinite()) throw core::InputError(what + ": the sensor pose is not finite");
  if (!(r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || !(r.determinant() > 0))
    throw core::InputError(what + ": the sensor pose is not a rotation and a translation");
}

/// One sensor view: points in the sensor frame with the sensor's pose.
struct View {
  /// Points in metres, sensor frame. NaN entries are "no return" and are
  /// normal in organized clouds (the processing drops them).
  std::vector<Vec3> points;
  /// Organized layout: width · height == points.size() with height > 1; an
  /// unorganized cloud has width = size and height 1 (0 × 0 when empty).
  int width = 0, height = 0;
  /// Sensor frame → world frame (`frame_name`).
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();
  /// The camera's intrinsics when the view is an organized image.
  std::optional<Intrinsics> intrinsics;
  /// Empty, or one packed 0x00RRGGBB colour per point.
  std::vector<std::uint32_t> rgb;
  std::int64_t utime = 0;            ///< microseconds since the Unix epoch (time of the data)
  std::int64_t seq = 0;              ///< sequence number of the frame
  std::string frame_name = "world";  ///< frame the sensor pose is expressed in
  std::string name;                  ///< file name or any label (used in messages)

  Vec3 sensorOrigin() const { return sensor_pose.translation(); }
  /// The optical axis (+z of the sensor frame) in the world frame, unit.
  Vec3 opticalAxis() const { return sensor_pose.linear().col(2).normalized(); }
  int size() const { return static_cast<int>(points.size()); }
  /// Points that are finite (not NaN, not inf).
  int finitePoints() const {
    int n = 0;
    for (const Vec3& p : points) n += p.allFinite() ? 1 : 0;
    return n;
  }
  /// The points in the world frame (NaN entries stay NaN).
  std::vector<Vec3> worldPoints() const {
    std::vector<Vec3> out;
    out.reserve(points.size());
    for (const Vec3& p : points) out.push_back(p.allFinite() ? Vec3(sensor_pose * p) : p);
    return out;
  }
  /// Throws core::InputError (prefixed with `what`) when the layout does not
  /// match the point count, colours do not match, a point is infinite or the
  /// pose is not rigid.
  void validate(const std::string& what) const {
    const long long n = static_cast<long long>(points.size());
    std::ostringstream msg;
    if (width < 0 || height < 0 || static_cast<long long>(width) * height != n)
      msg << "width x height = " << width << "x" << height << " does not match " << n << " points";
    else if (!rgb.empty() && static_cast<long long>(rgb.size()) != n)
      msg << rgb.size() << " colours for " << n << " points";
    if (!msg.str().empty()) throw core::InputError(what + ": " + msg.str());
    for (size_t i = 0; i < points.size(); ++i)
      if ((points[i].array().isInf()).any())
        throw core::InputError(what + ": point " + std::to_string(i) + " has an infinite coordinate");
    validatePose(sensor_pose, what);
  }
};

/// One depth image with its intrinsics and camera pose.
struct DepthFrame {
  std::int64_t utime = 0;            ///< microseconds since the Unix epoch (time of the data)
  std::int64_t seq = 0;              ///< sequence number of the frame
  std::string frame_name = "world";  ///< frame the camera pose is expressed in
  /// Optical frame (z forward, x right, y down) → `frame_name`.
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();
  Intrinsics intrinsics;
  double depth_scale = 0.001;  ///< metres per depth unit (Kinect / RealSense PNG: 1 mm)
  /// Row-major depth in depth_scale units, width · height values; 0 = no
  /// measurement. Values must be ≤ 32767 (depth_frame_t stores int16).
  std::vector<std::uint16_t> depth;

  std::uint16_t at(int u, int v) const { return depth[static_cast<size_t>(v) * intrinsics.width + u]; }
  /// Depth in metres at pixel (u, v); 0 when missing.
  double metres(int u, int v) const { return at(u, v) * depth_scale; }
  int validPixels() const {
    int n = 0;
    for (auto d : depth) n += d != 0;
    return n;
  }
  /// Throws core::InputError (prefixed with `what`) on bad intrinsics, a
  /// pixel count that is not width · height, a depth_scale that is not > 0
  /// and finite, a value above 32767, or a pose that is not rigid.
  void validate(const std::string& what) const {
    intrinsics.validate(what);
    const unsigned long long need = static_cast<unsigned long long>(intrinsics.width) * intrinsics.height;
    if (depth.size() != need)
      throw core::InputError(what + ": " + std::to_string(depth.size()) + " depth values for a " +
                             std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height) + " image");
    if (!(std::isfinite(depth_scale) && depth_scale > 0))
      throw core::InputError(what + ": depth_scale must be > 0 and finite");
    for (size_t i = 0; i < depth.size(); ++i)
      if (depth[i] > 32767)
        throw core::InputError(what + ": pixel " + std::to_string(i) + " has depth " + std::to_string(depth[i]) +
                               " > 32767 (not representable in depth_frame_t)");
    validatePose(sensor_pose, what);
  }
};

}  // namespace ropecage::sensing
