#include "ropecage/transport/views.hpp"

#include <cmath>

namespace ropecage::transport {

using core::InputError;

namespace {

ropecage::header_t header(std::int64_t utime, std::int64_t seq, const std::string& frame_name) {
  ropecage::header_t h;
  h.utime = utime;
  h.seq = seq;
  h.frame_name = frame_name;
  return h;
}

std::string seqName(const char* type, std::int64_t seq) { return std::string(type) + " seq " + std::to_string(seq); }

}  // namespace

ropecage::pose_t toLcm(const Eigen::Isometry3d& pose) {
  ropecage::pose_t m;
  const Eigen::Vector3d t = pose.translation();
  Eigen::Quaterniond q(pose.rotation());
  if (q.w() < 0) q.coeffs() *= -1.0;  // canonical sign
  for (int i = 0; i < 3; ++i) m.position[i] = t[i];
  m.orientation[0] = q.w();
  m.orientation[1] = q.x();
  m.orientation[2] = q.y();
  m.orientation[3] = q.z();
  return m;
}

Eigen::Isometry3d poseFromLcm(const ropecage::pose_t& m, const std::string& what) {
  const Eigen::Vector3d t(m.position[0], m.position[1], m.position[2]);
  Eigen::Quaterniond q(m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3]);
  if (!t.allFinite() || !q.coeffs().allFinite() || !(q.norm() > 1e-9))
    throw InputError(what + ": invalid pose (non-finite, or a zero quaternion)");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

ropecage::point_cloud_t toLcm(const sensing::View& v) {
  v.validate(seqName("point_cloud_t", v.seq));
  ropecage::point_cloud_t m;
  m.header = header(v.utime, v.seq, v.frame_name);
  m.sensor_pose = toLcm(v.sensor_pose);
  m.width = v.width;
  m.height = v.height;
  m.num_points = v.size();
  m.x.reserve(v.points.size());
  m.y.reserve(v.points.size());
  m.z.reserve(v.points.size());
  for (const auto& p : v.points) {
    m.x.push_back(static_cast<float>(p.x()));
    m.y.push_back(static_cast<float>(p.y()));
    m.z.push_back(static_cast<float>(p.z()));
  }
  m.num_colors = static_cast<int32_t>(v.rgb.size());
  m.rgb.assign(v.rgb.begin(), v.rgb.end());
  return m;
}

sensing::View viewFromLcm(const ropecage::point_cloud_t& m) {
  const std::string what = seqName("point_cloud_t", m.header.seq);
  const size_t n = m.num_points < 0 ? 0 : static_cast<size_t>(m.num_points);
  if (m.num_points < 0 || m.x.size() != n || m.y.size() != n || m.z.size() != n)
    throw InputError(what + ": array sizes do not match num_points");
  if (m.num_colors < 0 || static_cast<size_t>(m.num_colors) != m.rgb.size() || (m.num_colors != 0 && m.rgb.size() != n))
    throw InputError(what + ": num_colors must be 0 or num_points");
  if (m.width < 0 || m.height < 0 || static_cast<long long>(m.width) * m.height != static_cast<long long>(n))
    throw InputError(what + ": width x height = " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                     " does not match num_points = " + std::to_string(n));
  sensing::View v;
  v.utime = m.header.utime;
  v.seq = m.header.seq;
  v.frame_name = m.header.frame_name;
  v.name = "seq " + std::to_string(m.header.seq);
  v.sensor_pose = poseFromLcm(m.sensor_pose, what);
  v.width = m.width;
  v.height = m.height;
  v.points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(m.x[i], m.y[i], m.z[i]);  // NaN = no return: kept
    if (p.array().isInf().any()) throw InputError(what + ": point " + std::to_string(i) + " is infinite");
    v.points.push_back(p);
  }
  for (auto c : m.rgb) v.rgb.push_back(static_cast<std::uint32_t>(c) & 0x00FFFFFFu);
  return v;
}

ropecage::depth_frame_t toLcm(const sensing::DepthFrame& f) {
  f.validate(seqName("depth_frame_t", f.seq));
  ropecage::depth_frame_t m;
  m.header = header(f.utime, f.seq, f.frame_name);
  m.sensor_pose = toLcm(f.sensor_pose);
  m.width = f.intrinsics.width;
  m.height = f.intrinsics.height;
  m.fx = f.intrinsics.fx;
  m.fy = f.intrinsics.fy;
  m.cx = f.intrinsics.cx;
  m.cy = f.intrinsics.cy;
  m.depth_scale = f.depth_scale;
  m.num_pixels = static_cast<int32_t>(f.depth.size());
  m.depth.assign(f.depth.begin(), f.depth.end());
  return m;
}

sensing::DepthFrame depthFrameFromLcm(const ropecage::depth_frame_t& m) {
  const std::string what = seqName("depth_frame_t", m.header.seq);
  if (m.width <= 0 || m.height <= 0 || m.num_pixels < 0 ||
      static_cast<long long>(m.width) * m.height != static_cast<long long>(m.num_pixels) ||
      m.depth.size() != static_cast<size_t>(m.num_pixels))
    throw InputError(what + ": width x height = " + std::to_string(m.width) + "x" + std::to_string(m.height) +
                     " does not match num_pixels = " + std::to_string(m.num_pixels));
  sensing::DepthFrame f;
  f.utime = m.header.utime;
  f.seq = m.header.seq;
  f.frame_name = m.header.frame_name;
  f.sensor_pose = poseFromLcm(m.sensor_pose, what);
  f.intrinsics = sensing::Intrinsics{m.width, m.height, m.fx, m.fy, m.cx, m.cy};
  f.intrinsics.validate(what);
  if (!(std::isfinite(m.depth_scale) && m.depth_scale > 0)) throw InputError(what + ": depth_scale must be > 0");
  f.depth_scale = m.depth_scale;
  f.depth.resize(m.depth.size());
  for (size_t i = 0; i < m.depth.size(); ++i) f.depth[i] = m.depth[i] > 0 ? static_cast<std::uint16_t>(m.depth[i]) : 0;
  return f;
}

}  // namespace ropecage::transport
