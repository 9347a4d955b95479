// Depth frames, clouds, poses: the LCM-free part of the dataset module.
#include "ropecage/dataset/types.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace ropecage::dataset {

using core::InputError;

void Intrinsics::validate(const std::string& what) const {
  std::ostringstream msg;
  if (width <= 0 || height <= 0) msg << "image size " << width << "x" << height << " is not positive";
  else if (!(std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) && std::isfinite(cy)))
    msg << "non-finite intrinsics";
  else if (!(fx > 0 && fy > 0)) msg << "focal lengths must be positive (fx " << fx << ", fy " << fy << ")";
  else return;
  throw InputError(what + ": " + msg.str());
}

Eigen::Isometry3d Pose::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = orientation.normalized().toRotationMatrix();
  t.translation() = position;
  return t;
}

Pose Pose::fromTransform(const Eigen::Isometry3d& t) {
  Pose p;
  p.position = t.translation();
  p.orientation = Eigen::Quaterniond(t.rotation()).normalized();
  if (p.orientation.w() < 0) p.orientation.coeffs() *= -1.0;  // canonical sign
  return p;
}

Pose lookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
  const Vec3 forward = target - eye;
  if (!(forward.norm() > 1e-12)) throw InputError("lookAt: camera position equals its target");
  const Vec3 z = forward.normalized();
  const Vec3 x_raw = z.cross(up);
  if (!(x_raw.norm() > 1e-9 * up.norm())) throw InputError("lookAt: view direction is parallel to up");
  const Vec3 x = x_raw.normalized();
  const Vec3 y = z.cross(x);  // image rows: down
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return Pose::fromTransform(t);
}

int DepthFrame::validPixels() const {
  int n = 0;
  for (auto d : depth) n += d != 0;
  return n;
}

int Cloud::finitePoints() const {
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i) n += std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]);
  return n;
}

void Cloud::validate(const std::string& what) const {
  std::ostringstream msg;
  if (y.size() != x.size() || z.size() != x.size())
    msg << "coordinate arrays differ in length (" << x.size() << ", " << y.size() << ", " << z.size() << ")";
  else if (width < 0 || height < 0 || static_cast<long long>(width) * height != static_cast<long long>(x.size()))
    msg << "width x height = " << width << "x" << height << " does not match " << x.size() << " points";
  else if (!rgb.empty() && rgb.size() != x.size())
    msg << rgb.size() << " colours for " << x.size() << " points";
  else return;
  throw InputError(what + ": " + msg.str());
}

Cloud depthToCloud(const DepthFrame& frame, bool organized) {
  const Intrinsics& k = frame.intrinsics;
  k.validate("depth frame " + std::to_string(frame.seq));
  if (frame.depth.size() != static_cast<size_t>(k.width) * k.height)
    throw InputError("depth frame " + std::to_string(frame.seq) + ": " + std::to_string(frame.depth.size()) +
                     " depth values for a " + std::to_string(k.width) + "x" + std::to_string(k.height) + " image");
  Cloud c;
  c.utime = frame.utime;
  c.seq = frame.seq;
  c.frame_name = frame.frame_name;
  c.sensor_pose = frame.camera_pose;
  const Eigen::Isometry3d t = frame.camera_pose.transform();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const size_t n = organized ? frame.depth.size() : static_cast<size_t>(frame.validPixels());
  c.x.reserve(n);
  c.y.reserve(n);
  c.z.reserve(n);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::uint16_t d = frame.at(u, v);
      if (d == 0) {
        if (organized) {
          c.x.push_back(nan);
          c.y.push_back(nan);
          c.z.push_back(nan);
        }
        continue;
      }
      const double z = d * frame.depth_scale;
      const Vec3 p = t * Vec3((u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z);
      c.x.push_back(static_cast<float>(p.x()));
      c.y.push_back(static_cast<float>(p.y()));
      c.z.push_back(static_cast<float>(p.z()));
    }
  }
  if (organized) {
    c.width = k.width;
    c.height = k.height;
  } else {
    c.width = c.size();
    c.height = 1;
  }
  return c;
}

Vec3 parseDirection(const std::string& text) {
  static const std::pair<const char*, Vec3> named[] = {
      {"x", Vec3::UnitX()},   {"y", Vec3::UnitY()},   {"z", Vec3::UnitZ()},
      {"-x", -Vec3::UnitX()}, {"-y", -Vec3::UnitY()}, {"-z", -Vec3::UnitZ()},
      {"+x", Vec3::UnitX()},  {"+y", Vec3::UnitY()},  {"+z", Vec3::UnitZ()}};
  for (const auto& [name, v] : named)
    if (text == name) return v;
  std::istringstream in(text);
  Vec3 v;
  char c1 = 0, c2 = 0;
  if (in >> v.x() >> c1 >> v.y() >> c2 >> v.z() && c1 == ',' && c2 == ',' && (in >> std::ws).eof() &&
      v.allFinite() && v.norm() > 0)
    return v.normalized();
  throw InputError("bad direction '" + text + "': expected x, y, z, -x, -y, -z or a,b,c (not all zero)");
}

}  // namespace ropecage::dataset
