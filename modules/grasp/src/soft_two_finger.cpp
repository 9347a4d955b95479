#include "ropecage/grasp/soft_two_finger.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "yaml_keys.hpp"

namespace ropecage::grasp {

using core::InputError;
using detail::num;
using detail::num3;

namespace {

constexpr int kLoopArcSegments = 8;  ///< segments per finger curl in the hand loop
constexpr int kPartArcSegments = 4;  ///< boxes per finger curl

/// Perimeter of a quarter ellipse with semi-axes a, b (Ramanujan's second approximation).
double quarterEllipse(double a, double b) {
  if (a + b <= 0) return 0;
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  return 0.25 * M_PI * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
}

Part box(const std::string& name, const Vec2& from, const Vec2& to, double thickness, double width, double extra) {
  Part p;
  p.name = name;
  const Vec2 d = to - from;
  const double len = d.norm();
  const Vec2 x = d / len;
  p.centre = core::Vec3(0.5 * (from.x() + to.x()), 0.5 * (from.y() + to.y()), 0);
  p.rotation.col(0) = core::Vec3(x.x(), x.y(), 0);
  p.rotation.col(1) = core::Vec3(-x.y(), x.x(), 0);
  p.rotation.col(2) = core::Vec3::UnitZ();
  p.size = core::Vec3(len + extra, thickness, width);
  return p;
}

class SoftTwoFinger final : public Gripper {
 public:
  explicit SoftTwoFinger(const SoftTwoFingerParams& p) : p_(p) {
    using detail::requirePositive;
    requirePositive(p.palm.x, "palm.x");
    requirePositive(p.palm.y, "palm.y");
    requirePositive(p.palm.z, "palm.z");
    requirePositive(p.finger.length, "finger.length");
    requirePositive(p.finger.width, "finger.width");
    requirePositive(p.finger.thickness, "finger.thickness");
    requirePositive(p.finger.max_opening, "finger.max_opening");
    requirePositive(p.finger.curl, "finger.curl");
    requirePositive(p.finger.tip_margin, "finger.tip_margin");
    const double span = p.finger.max_opening + 2 * p.finger.thickness;
    if (p.palm.y < span - 1e-12)
      throw InputError("gripper: 'palm.y' (" + num(p.palm.y) + ") must be >= 'finger.max_opening' + 2 × " +
                       "'finger.thickness' (" + num(span) + "): the fingers are mounted on the palm");
  }

  std::string type() const override { return "soft_two_finger"; }

  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"palm.x", p_.palm.x},
            {"palm.y", p_.palm.y},
            {"palm.z", p_.palm.z},
            {"finger.length", p_.finger.length},
            {"finger.width", p_.finger.width},
            {"finger.thickness", p_.finger.thickness},
            {"finger.max_opening", p_.finger.max_opening},
            {"finger.curl", p_.finger.curl},
            {"finger.tip_margin", p_.finger.tip_margin}};
  }

  double reach() const override { return p_.finger.length; }

  double loopLength(double, double) const override { return std::numeric_limits<double>::quiet_NaN(); }

  Closure close(const RingOutline& ring, double s, double) const override {
    const auto& f = p_.finger;
    Closure c;
    c.standoff = s;
    c.back = -s - p_.palm.x;
    c.loop_width = f.width;
    c.loop_thickness = f.thickness;
    const double opening = 2 * std::max(ring.v_max, -ring.v_min);
    if (opening > f.max_opening) {
      c.failure = "gripper cannot close: needs opening " + num3(opening) + " m > max_opening " + num3(f.max_opening) + " m";
      return c;
    }
    const double B[2] = {0.5 * (f.max_opening + f.thickness), -0.5 * (f.max_opening + f.thickness)};
    const double vc = 0.5 * (ring.v_min + ring.v_max);
    const double vt[2] = {vc + 0.5 * f.thickness, vc - 0.5 * f.thickness};
    const double d[2] = {std::abs(B[0] - vt[0]), std::abs(B[1] - vt[1])};
    const double curl = std::max(d[0], d[1]);
    if (curl > f.curl) {
      c.failure = "gripper cannot close: fingertips must curl " + num3(curl) + " m > curl " + num3(f.curl) + " m";
      return c;
    }
    const double ut = ring.depth + f.tip_margin;
    c.tip_depth = ut;
    double uk[2], need = 0;
    for (int i = 0; i < 2; ++i) {
      uk[i] = std::max(-s, ut - d[i]);
      need = std::max(need, (uk[i] + s) + quarterEllipse(ut - uk[i], d[i]));
    }
    if (need > f.length) {
      c.failure = "gripper cannot close: fingers need length " + num3(need) + " m > finger.length " + num3(f.length) +
                  " m";
      c.beyond_reach = true;
      return c;
    }
    const double sigma[2] = {1, -1};
    auto arc = [&](int i, double theta) {
      return Vec2(uk[i] + (ut - uk[i]) * std::sin(theta), vt[i] + sigma[i] * d[i] * std::cos(theta));
    };
    // Counter-clockwise: finger 1 (v < 0) forwards, the tips, finger 0 backwards, the palm front closes it.
    c.loop.emplace_back(-s, B[1]);
    if (uk[1] > -s) c.loop.emplace_back(uk[1], B[1]);
    for (int k = 1; k <= kLoopArcSegments; ++k) c.loop.push_back(arc(1, 0.5 * M_PI * k / kLoopArcSegments));
    for (int k = kLoopArcSegments; k >= 0; --k) c.loop.push_back(arc(0, 0.5 * M_PI * k / kLoopArcSegments));
    if (uk[0] > -s) c.loop.emplace_back(-s, B[0]);
    c.loop_length = polylineLength(c.loop, true);
    c.tips = {Vec2(ut, vt[0]), Vec2(ut, vt[1])};

    Part palm;
    palm.name = "palm";
    palm.body = true;
    palm.centre = core::Vec3(-s - 0.5 * p_.palm.x, 0, 0);
    palm.size = core::Vec3(p_.palm.x, p_.palm.y, p_.palm.z);
    c.parts.push_back(palm);
    for (int i = 0; i < 2; ++i) {
      const std::string name = "finger" + std::to_string(i);
      if (uk[i] + s > 1e-9) c.parts.push_back(box(name + ".proximal", Vec2(-s, B[i]), Vec2(uk[i], B[i]), f.thickness, f.width, 0));
      // Chord boxes, lengthened so that they overlap at the joints on the outside of the curl.
      const double extra = f.thickness * std::tan(0.25 * M_PI / kPartArcSegments);
      for (int k = 0; k < kPartArcSegments; ++k) {
        const Vec2 a = arc(i, 0.5 * M_PI * k / kPartArcSegments), b = arc(i, 0.5 * M_PI * (k + 1) / kPartArcSegments);
        if ((b - a).norm() > 1e-12)
          c.parts.push_back(box(name + ".distal" + std::to_string(k + 1), a, b, f.thickness, f.width, extra));
      }
    }
    return c;
  }

 private:
  SoftTwoFingerParams p_;
};

}  // namespace

std::shared_ptr<const Gripper> makeSoftTwoFinger(const SoftTwoFingerParams& params) {
  return std::make_shared<SoftTwoFinger>(params);
}

namespace detail {

std::unique_ptr<Gripper> softTwoFingerFromYaml(const YAML::Node& own) {
  std::set<std::string> known{"palm", "finger"};
  known.insert(gripperCommonKeys().begin(), gripperCommonKeys().end());
  rejectUnknown(own, known, "");
  SoftTwoFingerParams p;
  const Keys palm(own, "palm", {"x", "y", "z"});
  p.palm.x = palm.number("x");
  p.palm.y = palm.number("y");
  p.palm.z = palm.number("z");
  const Keys finger(own, "finger", {"length", "width", "thickness", "max_opening", "curl", "tip_margin"});
  p.finger.length = finger.number("length");
  p.finger.width = finger.number("width");
  p.finger.thickness = finger.number("thickness");
  p.finger.max_opening = finger.number("max_opening");
  p.finger.curl = finger.number("curl");
  p.finger.tip_margin = finger.number("tip_margin");
  return std::make_unique<SoftTwoFinger>(p);
}

YAML::Node softTwoFingerYaml(const SoftTwoFingerParams& p) {
  YAML::Node n(YAML::NodeType::Map);
  n["palm"]["x"] = p.palm.x;
  n["palm"]["y"] = p.palm.y;
  n["palm"]["z"] = p.palm.z;
  n["finger"]["length"] = p.finger.length;
  n["finger"]["width"] = p.finger.width;
  n["finger"]["thickness"] = p.finger.thickness;
  n["finger"]["max_opening"] = p.finger.max_opening;
  n["finger"]["curl"] = p.finger.curl;
  n["finger"]["tip_margin"] = p.finger.tip_margin;
  return n;
}

}  // namespace detail

}  // namespace ropecage::grasp
