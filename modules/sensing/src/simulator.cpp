// Simulated Kinect-like depth camera: placement, scene, noise model, views.
#include "ropecage/sensing/simulator.hpp"

#include "ropecage/sensing/backproject.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "ropecage/core/shapes.hpp"

namespace ropecage::sensing {

using core::InputError;
using core::TriangleSoup;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Random numbers from std::mt19937_64 (whose output sequence the standard
/// fixes) through hand-written transforms, so the same seed gives the same
/// numbers with every standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box–Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void checkSoup(const TriangleSoup& soup, const std::string& what) {
  if (soup.points.empty() || soup.triangles.empty()) throw InputError(what + ": no triangles");
  for (size_t i = 0; i < soup.points.size(); ++i)
    if (!soup.points[i].allFinite()) throw InputError(what + ": point " + std::to_string(i) + " is not finite");
  for (size_t f = 0; f < soup.triangles.size(); ++f)
    for (int c : soup.triangles[f])
      if (c < 0 || static_cast<size_t>(c) >= soup.points.size())
        throw InputError(what + ": triangle " + std::to_string(f) + " has vertex index " + std::to_string(c) +
                         " out of range");
}

}  // namespace

std::uint64_t frameSeed(std::uint64_t seed, std::uint64_t index) {
  return splitmix64(splitmix64(seed) ^ (index * 0xD1B54A32D192ED03ull + 1));
}

// ---------------------------------------------------------------- objects

TriangleSoup placeOnTable(const TriangleSoup& soup, const Placement& placement) {
  checkSoup(soup, "object");
  if (!(placement.up.allFinite() && placement.up.norm() > 0)) throw InputError("placement: up direction is zero");
  if (!(std::isfinite(placement.scale) && placement.scale > 0))
    throw InputError("placement: scale must be positive (got " + std::to_string(placement.scale) + ")");
  if (!(std::isfinite(placement.size) && placement.size >= 0))
    throw InputError("placement: size must be positive (got " + std::to_string(placement.size) + ")");
  if (!std::isfinite(placement.yaw_deg)) throw InputError("placement: yaw is not finite");
  const Eigen::Matrix3d stand =
      Eigen::Quaterniond::FromTwoVectors(placement.up.normalized(), Vec3::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d yaw = Eigen::AngleAxisd(placement.yaw_deg * kPi / 180.0, Vec3::UnitZ()).toRotationMatrix();
  TriangleSoup out = soup;
  for (auto& p : out.points) p = yaw * (stand * p);
  double scale = placement.scale;
  if (placement.size > 0) {
    const core::BoundingBox b = core::boundingBox(out.points);
    const double extent = (b.max - b.min).maxCoeff();
    if (!(extent > 0)) throw InputError("placement: the object has zero extent");
    scale = placement.size / extent;
  }
  for (auto& p : out.points) p *= scale;
  const core::BoundingBox b = core::boundingBox(out.points);
  if (!placement.offset.allFinite()) throw InputError("placement: offset is not finite");
  const Vec3 shift(placement.offset.x() - (b.min.x() + b.max.x()) / 2, placement.offset.y() - (b.min.y() + b.max.y()) / 2,
                   -b.min.z());
  for (auto& p : out.points) p += shift;
  return out;
}

// ---------------------------------------------------------------- noise

NoiseModel NoiseModel::none() {
  NoiseModel m;
  m.noisy = false;
  m.max_incidence_deg = 90.0;
  m.min_range = 0.0;
  m.max_range = std::numeric_limits<double>::infinity();
  return m;
}

void NoiseModel::validate() const {
  auto bad = [](const std::string& field, double v, const std::string& rule) {
    std::ostringstream s;
    s << "noise model: " << field << " = " << v << " (" << rule << ")";
    throw InputError(s.str());
  };
  auto nonneg = [&](const char* f, double v) {
    if (!(std::isfinite(v) && v >= 0)) bad(f, v, "must be finite and >= 0");
  };
  auto prob = [&](const char* f, double v) {
    if (!(v >= 0 && v <= 1)) bad(f, v, "must be a probability in [0, 1]");
  };
  nonneg("axial_a", axial_a);
  nonneg("axial_b", axial_b);
  if (!std::isfinite(axial_z0)) bad("axial_z0", axial_z0, "must be finite");
  nonneg("lateral_px", lateral_px);
  if (!(max_incidence_deg > 0 && max_incidence_deg <= 90)) bad("max_incidence_deg", max_incidence_deg, "must be in (0, 90]");
  nonneg("edge_threshold", edge_threshold);
  nonneg("edge_relative", edge_relative);
  prob("edge_dropout", edge_dropout);
  prob("random_dropout", random_dropout);
  nonneg("min_range", min_range);
  if (!(max_range > min_range)) bad("max_range", max_range, "must exceed min_range");
}

// ---------------------------------------------------------------- simulator

DepthSimulator::DepthSimulator(const TriangleSoup& object, const TableOptions& table) {
  checkSoup(object, "object");
  box_ = core::boundingBox(object.points);
  std::vector<Vec3> points = object.points;
  std::vector<core::Tri> triangles = object.triangles;
  object_triangles_ = static_cast<int>(triangles.size());
  if (table.enabled) {
    const double h = table.half_size;
    if (!(std::isfinite(h) && h > 0)) throw InputError("table: half size must be positive");
    const int b = static_cast<int>(points.size());
    points.insert(points.end(), {Vec3(-h, -h, 0), Vec3(h, -h, 0), Vec3(h, h, 0), Vec3(-h, h, 0)});
    triangles.push_back({b, b + 1, b + 2});
    triangles.push_back({b, b + 2, b + 3});
  }
  caster_ = std::make_unique<RayCaster>(points, triangles);
}

DepthSimulator::~DepthSimulator() = default;

double DepthSimulator::trueDepth(const Eigen::Isometry3d& camera, const Intrinsics& k, double u, double v,
                                 bool* object) const {
  const auto hit = caster_->cast(camera.translation(), camera.linear() * Vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0));
  if (object) *object = hit && hit->triangle < object_triangles_;
  return hit ? hit->t : 0.0;
}

DepthFrame DepthSimulator::render(const Eigen::Isometry3d& camera, const RenderOptions& options, std::uint64_t seed,
                                  std::int64_t utime, std::int64_t seq) const {
  const Intrinsics& k = options.intrinsics;
  k.validate("camera intrinsics");
  const NoiseModel& noise = options.noise;
  noise.validate();
  if (!(std::isfinite(options.depth_scale) && options.depth_scale > 0))
    throw InputError("depth_scale must be positive");
  validatePose(camera, "camera");

  const int w = k.width, h = k.height;
  const size_t n = static_cast<size_t>(w) * h;
  const Eigen::Matrix3d rot = camera.linear();
  const Vec3 eye = camera.translation();
  const double cos_max = std::cos(noise.max_incidence_deg * kPi / 180.0);
  const double inf = std::numeric_limits<double>::infinity();

  // Pass 1: cast every pixel's (jittered) ray; draw every random number in a
  // fixed order (5 per pixel) whatever the geometry, so the stream never depends on it.
  std::vector<double> hit_z(n, inf);  // optical-axis depth of the first hit (inf = miss)
  std::vector<std::uint8_t> keep(n, 0), on_object(n, 0);
  std::vector<double> axial(n, 0.0), edge_draw(n, 1.0), random_draw(n, 1.0);
  Rng rng(seed);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const double du = rng.normal(), dv = rng.normal();
      axial[i] = rng.normal();
      edge_draw[i] = rng.uniform();
      random_draw[i] = rng.uniform();
      const double su = u + (noise.noisy ? noise.lateral_px * du : 0.0);
      const double sv = v + (noise.noisy ? noise.lateral_px * dv : 0.0);
      const Vec3 dir = rot * Vec3((su - k.cx) / k.fx, (sv - k.cy) / k.fy, 1.0);
      const auto hit = caster_->cast(eye, dir);
      if (!hit) continue;
      hit_z[i] = hit->t;  // dir has optical z = 1, so t is the depth along the optical axis
      on_object[i] = hit->triangle < object_triangles_;
      const double cos_incidence = std::abs(hit->normal.dot(dir)) / dir.norm();
      keep[i] = cos_incidence >= cos_max && hit->t >= noise.min_range && hit->t <= noise.max_range;
    }
  }

  // Pass 2: depth edges (8-neighbourhood jumps, misses count as infinitely
  // far), axial noise, quantization.
  DepthFrame frame;
  frame.utime = utime;
  frame.seq = seq;
  frame.frame_name = options.frame_name;
  frame.sensor_pose = camera;
  frame.intrinsics = k;
  frame.depth_scale = options.depth_scale;
  frame.depth.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      if (!keep[i]) continue;
      const double z = hit_z[i];
      if (noise.noisy) {
        if (random_draw[i] < noise.random_dropout) continue;
        bool edge = false;
        const double threshold = noise.edge_threshold + noise.edge_relative * z;
        for (int dy = -1; dy <= 1 && !edge; ++dy)
          for (int dx = -1; dx <= 1 && !edge; ++dx) {
            const int x = u + dx, y = v + dy;
            if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= w || y >= h) continue;
            edge = std::abs(hit_z[static_cast<size_t>(y) * w + x] - z) > threshold;
          }
        if (edge && edge_draw[i] < noise.edge_dropout) continue;
      }
      const double zn = noise.noisy ? z + noise.axialSigma(z) * axial[i] : z;
      const double q = std::nearbyint(zn / options.depth_scale);
      if (q >= 1 && q <= 32767) frame.depth[i] = static_cast<std::uint16_t>(q);
    }
  }

  // Crop to the object's pixels plus a margin: an exact pinhole camera with a shifted principal point.
  if (options.crop_margin >= 0) {
    int u0 = w, v0 = h, u1 = -1, v1 = -1;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (on_object[static_cast<size_t>(v) * w + u]) {
          u0 = std::min(u0, u);
          u1 = std::max(u1, u);
          v0 = std::min(v0, v);
          v1 = std::max(v1, v);
        }
    if (u1 >= 0) {
      u0 = std::max(0, u0 - options.crop_margin);
      v0 = std::max(0, v0 - options.crop_margin);
      u1 = std::min(w - 1, u1 + options.crop_margin);
      v1 = std::min(h - 1, v1 + options.crop_margin);
      std::vector<std::uint16_t> cropped;
      cropped.reserve(static_cast<size_t>(u1 - u0 + 1) * (v1 - v0 + 1));
      for (int v = v0; v <= v1; ++v)
        for (int u = u0; u <= u1; ++u) cropped.push_back(frame.depth[static_cast<size_t>(v) * w + u]);
      frame.depth = std::move(cropped);
      frame.intrinsics.width = u1 - u0 + 1;
      frame.intrinsics.height = v1 - v0 + 1;
      frame.intrinsics.cx -= u0;
      frame.intrinsics.cy -= v0;
    }
  }
  return frame;
}

// ---------------------------------------------------------------- views

std::vector<Eigen::Isometry3d> circleViews(const Vec3& target, const ViewCircle& c) {
  if (c.views < 1) throw InputError("view circle: need at least one view (got " + std::to_string(c.views) + ")");
  if (!(std::isfinite(c.radius) && c.radius > 0)) throw InputError("view circle: radius must be positive");
  if (!std::isfinite(c.height) || !std::isfinite(c.azimuth_deg)) throw InputError("view circle: height/azimuth not finite");
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < c.views; ++i) {
    const double a = (c.azimuth_deg + 360.0 * i / c.views) * kPi / 180.0;
    const Vec3 eye(target.x() + c.radius * std::cos(a), target.y() + c.radius * std::sin(a), c.height);
    poses.push_back(lookAt(eye, target));
  }
  return poses;
}

double heightForElevation(const Vec3& target, double radius, double elevation_deg) {
  if (!(elevation_deg > -90 && elevation_deg < 90))
    throw InputError("elevation must be in (-90, 90) degrees (got " + std::to_string(elevation_deg) + ")");
  return target.z() + radius * std::tan(elevation_deg * kPi / 180.0);
}

void simulateSequence(const DepthSimulator& sim, const std::vector<Eigen::Isometry3d>& cameras,
                      const SequenceOptions& options, const std::function<void(const DepthFrame&)>& sink) {
  for (size_t i = 0; i < cameras.size(); ++i)
    sink(sim.render(cameras[i], options.render, frameSeed(options.seed, i),
                    options.start_utime + static_cast<std::int64_t>(i) * options.period_us,
                    options.first_seq + static_cast<std::int64_t>(i)));
}

std::vector<DepthFrame> simulateSequence(const DepthSimulator& sim, const std::vector<Eigen::Isometry3d>& cameras,
                                         const SequenceOptions& options) {
  std::vector<DepthFrame> frames;
  frames.reserve(cameras.size());
  simulateSequence(sim, cameras, options, [&](const DepthFrame& f) { frames.push_back(f); });
  return frames;
}

Eigen::Isometry3d lookAt(const Vec3& eye, const Vec3& target, const Vec3& up) {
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
  return t;
}

std::vector<View> simulateTabletop(const TriangleSoup& objects, const TabletopViews& setup) {
  if (setup.views < 1) throw InputError("tabletop views: need at least one view");
  const core::BoundingBox box = core::boundingBox(objects.points);
  const Vec3 centre = 0.5 * (box.min + box.max);
  const DepthSimulator sim(objects, TableOptions{true, setup.table_half_size});
  DepthSimulator::RenderOptions render;
  render.intrinsics = setup.intrinsics;
  render.noise = setup.noise;
  std::vector<View> views;
  for (int i = 0; i < setup.views; ++i) {
    const double az = (setup.azimuth0_deg + 360.0 * i / setup.views) * kPi / 180.0;
    const double el = setup.elevation_deg * kPi / 180.0;
    const Vec3 eye =
        centre + setup.distance * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const DepthFrame f = sim.render(lookAt(eye, centre), render, frameSeed(setup.seed, static_cast<std::uint64_t>(i)),
                                    0, i);
    views.push_back(backProject(f, "view" + std::to_string(i)));
  }
  return views;
}

}  // namespace ropecage::sensing
