// ropecage/cloud/simulate.cpp — z-buffer depth camera (plain C++, no PCL).
#include "ropecage/cloud/simulate.hpp"

#include "ropecage/core/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace ropecage::cloud {

using core::InputError;
using core::TriangleSoup;

Eigen::Isometry3d lookAt(const Vec3& eye, const Vec3& target, const Vec3& world_up) {
  const Vec3 z = (target - eye).normalized();
  Vec3 x = z.cross(world_up);
  if (x.norm() < 1e-9) x = z.cross(Vec3::UnitX());
  if (x.norm() < 1e-9) x = z.cross(Vec3::UnitY());
  x.normalize();
  const Vec3 y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

std::vector<double> renderDepth(const TriangleSoup& scene, const PinholeIntrinsics& K,
                                const Eigen::Isometry3d& sensor_pose) {
  if (K.width <= 0 || K.height <= 0 || !(K.fx > 0) || !(K.fy > 0))
    throw InputError("renderDepth: intrinsics need width, height, fx, fy > 0");
  const int W = K.width, H = K.height;
  std::vector<double> depth(static_cast<std::size_t>(W) * H, std::numeric_limits<double>::infinity());
  const Eigen::Isometry3d world_to_sensor = sensor_pose.inverse();
  constexpr double kNear = 0.05;  // triangles reaching closer than this are skipped (no clipping)
  std::vector<Vec3> cam(scene.points.size());
  for (std::size_t i = 0; i < scene.points.size(); ++i) cam[i] = world_to_sensor * scene.points[i];
  for (const auto& t : scene.triangles) {
    const Vec3& a = cam[t[0]];
    const Vec3& b = cam[t[1]];
    const Vec3& c = cam[t[2]];
    if (a.z() <= kNear || b.z() <= kNear || c.z() <= kNear) continue;
    const double ua = K.fx * a.x() / a.z() + K.cx, va = K.fy * a.y() / a.z() + K.cy;
    const double ub = K.fx * b.x() / b.z() + K.cx, vb = K.fy * b.y() / b.z() + K.cy;
    const double uc = K.fx * c.x() / c.z() + K.cx, vc = K.fy * c.y() / c.z() + K.cy;
    const double area = (ub - ua) * (vc - va) - (uc - ua) * (vb - va);
    if (std::abs(area) < 1e-12) continue;
    const int u0 = std::max(0, static_cast<int>(std::ceil(std::min({ua, ub, uc}))));
    const int u1 = std::min(W - 1, static_cast<int>(std::floor(std::max({ua, ub, uc}))));
    const int v0 = std::max(0, static_cast<int>(std::ceil(std::min({va, vb, vc}))));
    const int v1 = std::min(H - 1, static_cast<int>(std::floor(std::max({va, vb, vc}))));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        // Barycentric coordinates in the image (edge functions), either winding.
        const double w0 = ((ub - u) * (vc - v) - (uc - u) * (vb - v)) / area;
        const double w1 = ((uc - u) * (va - v) - (ua - u) * (vc - v)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        // 1/z is affine in the image: perspective-correct depth.
        const double z = 1.0 / (w0 / a.z() + w1 / b.z() + w2 / c.z());
        double& d = depth[static_cast<std::size_t>(v) * W + u];
        if (z < d) d = z;
      }
  }
  for (double& d : depth)
    if (!std::isfinite(d)) d = 0;
  return depth;
}

namespace {

/// Rendered depth with noise (0 = no return).
std::vector<double> noisyDepth(const TriangleSoup& scene, const PinholeIntrinsics& K, const Eigen::Isometry3d& pose,
                               const DepthNoise& noise) {
  std::vector<double> depth = renderDepth(scene, K, pose);
  if (!noise.enabled) return depth;
  std::mt19937_64 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (double& z : depth)
    if (z > 0) z = std::max(1e-3, z + noise.sigma(z) * gauss(rng));
  return depth;
}

}  // namespace

View simulateView(const TriangleSoup& scene, const PinholeIntrinsics& K, const Eigen::Isometry3d& sensor_pose,
                  const DepthNoise& noise, const std::string& name) {
  const std::vector<double> depth = noisyDepth(scene, K, sensor_pose, noise);
  View view;
  view.name = name;
  view.width = K.width;
  view.height = K.height;
  view.sensor_pose = sensor_pose;
  view.points.assign(depth.size(), Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      const double z = depth[static_cast<std::size_t>(v) * K.width + u];
      if (z <= 0) continue;
      const Vec3 p(z * (u - K.cx) / K.fx, z * (v - K.cy) / K.fy, z);
      view.points[static_cast<std::size_t>(v) * K.width + u] = sensor_pose * p;
    }
  return view;
}

DepthImage simulateDepthImage(const TriangleSoup& scene, const PinholeIntrinsics& K,
                              const Eigen::Isometry3d& sensor_pose, const DepthNoise& noise) {
  const std::vector<double> depth = noisyDepth(scene, K, sensor_pose, noise);
  DepthImage img;
  img.width = K.width;
  img.height = K.height;
  img.depth_scale = 0.001;
  img.depth.resize(depth.size());
  for (std::size_t i = 0; i < depth.size(); ++i)
    img.depth[i] = static_cast<std::uint16_t>(std::clamp(std::lround(depth[i] / img.depth_scale), 0L, 65535L));
  return img;
}

TriangleSoup tableTop(const Vec3& centre, double half_size, int cells) {
  if (cells < 1 || !(half_size > 0)) throw std::invalid_argument("tableTop: need cells >= 1 and half_size > 0");
  TriangleSoup s;
  const int n = cells + 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      s.points.push_back(centre + Vec3(-half_size + 2 * half_size * i / cells, -half_size + 2 * half_size * j / cells, 0));
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      s.triangles.push_back({a, b, d});
      s.triangles.push_back({a, d, c});
    }
  return s;
}

TriangleSoup concat(const TriangleSoup& a, const TriangleSoup& b) {
  TriangleSoup s = a;
  const int off = static_cast<int>(a.points.size());
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (const auto& t : b.triangles) s.triangles.push_back({t[0] + off, t[1] + off, t[2] + off});
  return s;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Smooth minimum (polynomial, k = blend radius).
double smin(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1.0 - h);
}

}  // namespace

TriangleSoup tabletopObject(const std::string& name) {
  if (name == "sphere") return core::shapes::icosphere(0.05, 4, Vec3(0, 0, 0.05));
  if (name == "bottle") {
    const std::vector<std::pair<double, double>> profile{
        {0.031, 0.0},   {0.035, 0.004}, {0.035, 0.04},  {0.035, 0.08},  {0.035, 0.12},  {0.033, 0.132},
        {0.028, 0.145}, {0.021, 0.156}, {0.015, 0.165}, {0.013, 0.172}, {0.013, 0.195}, {0.012, 0.2}};
    return core::shapes::revolveProfile(profile, 0.0, 0.2, 96);
  }
  if (name == "mug") {
    const double R = 0.04, H = 0.1, round = 0.004;
    auto f = [=](const Vec3& p) {
      // Rounded solid cylinder standing on z = 0.
      const double dr = std::hypot(p.x(), p.y()) - (R - round);
      const double dz = std::abs(p.z() - H / 2) - (H / 2 - round);
      const double body = std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) - round;
      // Handle: torus around the y axis through (0.055, 0, 0.05).
      const double qx = std::hypot(p.x() - 0.055, p.z() - 0.05) - 0.03;
      const double handle = std::hypot(qx, p.y()) - 0.008;
      return smin(body, handle, 0.004);
    };
    return core::shapes::implicitSurface(f, Vec3(-0.05, -0.05, -0.01), Vec3(0.1, 0.05, 0.11), 100);
  }
  throw std::invalid_argument("tabletopObject: unknown object '" + name + "' (known: bottle, mug, sphere)");
}

std::vector<View> simulateTabletop(const TriangleSoup& object, const TabletopViews& setup) {
  const core::BoundingBox box = core::boundingBox(object.points);
  const Vec3 centre = 0.5 * (box.min + box.max);
  const TriangleSoup scene = concat(object, tableTop(Vec3(centre.x(), centre.y(), 0.0), setup.table_half_size, 8));
  std::vector<View> views;
  for (int i = 0; i < setup.views; ++i) {
    const double az = (setup.azimuth0_deg + 360.0 * i / setup.views) * kPi / 180.0;
    const double el = setup.elevation_deg * kPi / 180.0;
    const Vec3 eye = centre + setup.distance * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    DepthNoise noise = setup.noise;
    noise.seed = setup.noise.seed + static_cast<std::uint64_t>(i);
    views.push_back(simulateView(scene, setup.intrinsics, lookAt(eye, centre), noise, "view" + std::to_string(i)));
  }
  return views;
}

}  // namespace ropecage::cloud
