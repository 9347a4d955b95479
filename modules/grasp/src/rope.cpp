#include "ropecage/grasp/rope.hpp"

#include <algorithm>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "yaml_keys.hpp"

namespace ropecage::grasp {

using detail::num3;

namespace {

/// The convex polygon `hull` (counter-clockwise) grown by `r`: the centre
/// line of a rope of radius r lying on it, arcs of at most 30° at the corners.
std::vector<Vec2> grow(const std::vector<Vec2>& hull, double r) {
  std::vector<Vec2> out;
  const size_t n = hull.size();
  if (n == 0) return out;
  if (n == 1) {
    for (int k = 0; k < 12; ++k) out.push_back(hull[0] + r * Vec2(std::cos(k * M_PI / 6), std::sin(k * M_PI / 6)));
    return out;
  }
  auto normal = [&](size_t i) {  // outward normal of edge i → i+1
    const Vec2 e = hull[(i + 1) % n] - hull[i];
    return Vec2(e.y(), -e.x()).normalized();
  };
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = normal((i + n - 1) % n), b = normal(i);
    double from = std::atan2(a.y(), a.x()), to = std::atan2(b.y(), b.x());
    while (to < from) to += 2 * M_PI;
    const int steps = std::max(1, static_cast<int>(std::ceil((to - from) / (M_PI / 6))));
    for (int k = 0; k <= steps; ++k) {
      const double phi = from + (to - from) * k / steps;
      out.push_back(hull[i] + r * Vec2(std::cos(phi), std::sin(phi)));
    }
  }
  return out;
}

class Rope final : public Gripper {
 public:
  explicit Rope(const RopeParams& p) : p_(p) {
    using detail::requirePositive;
    requirePositive(p.rope.length, "rope.length");
    requirePositive(p.rope.diameter, "rope.diameter");
    detail::requireRange(p.rope.play, 0, 2, "rope.play");
    requirePositive(p.hand.x, "hand.x");
    requirePositive(p.hand.y, "hand.y");
    requirePositive(p.hand.z, "hand.z");
  }

  std::string type() const override { return "rope"; }

  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"rope.length", p_.rope.length}, {"rope.diameter", p_.rope.diameter}, {"rope.play", p_.rope.play},
            {"hand.x", p_.hand.x},           {"hand.y", p_.hand.y},               {"hand.z", p_.hand.z}};
  }

  double reach() const override { return 0.5 * p_.rope.length; }

  double loopLength(double ring_length, double escape_width) const override {
    if (!std::isfinite(escape_width)) return ring_length * (1 + p_.rope.play);
    return ring_length + p_.rope.play * (escape_width - ring_length);
  }

  Closure close(const RingOutline& ring, double s, double loop_length) const override {
    const double d = p_.rope.diameter, rho = 0.5 * d;
    Closure c;
    c.loop_width = d;
    c.loop_thickness = d;
    const std::vector<Vec2> h0 = convexHull(ring.points);
    // Loop length (centre line) with the knot at (−t, 0): the hull of the
    // outline and the knot, grown by the rope's radius.
    auto loopAt = [&](double t) {
      std::vector<Vec2> q = h0;
      q.emplace_back(-t, 0);
      return convexHull(q);
    };
    auto lengthAt = [&](double t) { return polylineLength(loopAt(t), true) + 2 * M_PI * rho; };
    const double target = std::max(loop_length, lengthAt(0));
    double lo = 0, hi = target;
    for (int it = 0; it < 60 && hi - lo > 1e-7; ++it) {  // 0.1 µm
      const double mid = 0.5 * (lo + hi);
      (lengthAt(mid) < target ? lo : hi) = mid;
    }
    const double t = 0.5 * (lo + hi);
    const std::vector<Vec2> hull = loopAt(t);
    c.loop = grow(hull, rho);
    c.loop_length = polylineLength(c.loop, true);
    c.standoff = t + rho + s;
    c.back = -c.standoff - p_.hand.x;
    c.tip_depth = -std::numeric_limits<double>::infinity();
    for (const Vec2& q : c.loop) c.tip_depth = std::max(c.tip_depth, q.x());
    // The rope leaves the ring towards the knot at the knot's two hull neighbours.
    for (size_t i = 0; i < hull.size(); ++i)
      if (hull[i] == Vec2(-t, 0)) {
        c.tips = {hull[(i + 1) % hull.size()], hull[(i + hull.size() - 1) % hull.size()]};
        break;
      }
    const double used = target + s + rho;
    if (used > p_.rope.length) {
      c.failure = "gripper cannot close: rope too short: loop " + num3(target) + " m + tail " + num3(s + rho) +
                  " m > rope.length " + num3(p_.rope.length) + " m";
      c.beyond_reach = true;
      return c;
    }
    Part hand;
    hand.name = "hand";
    hand.body = true;
    hand.centre = core::Vec3(-c.standoff - 0.5 * p_.hand.x, 0, 0);
    hand.size = core::Vec3(p_.hand.x, p_.hand.y, p_.hand.z);
    c.parts.push_back(hand);
    if (s > 1e-9) {
      Part tail;
      tail.name = "rope.tail";
      tail.body = true;
      tail.centre = core::Vec3(-t - rho - 0.5 * s, 0, 0);
      tail.size = core::Vec3(s, d, d);
      c.parts.push_back(tail);
    }
    return c;
  }

 private:
  RopeParams p_;
};

}  // namespace

std::shared_ptr<const Gripper> makeRope(const RopeParams& params) { return std::make_shared<Rope>(params); }

namespace detail {

void addRope(GripperKindRegistry& registry) {
  registry.add("rope", {"rope", "hand"}, [](const YAML::Node& root) {
    RopeParams p;
    const Keys rope(root, "rope", {"length", "diameter", "play"});
    p.rope.length = rope.number("length");
    p.rope.diameter = rope.number("diameter");
    p.rope.play = rope.number("play");
    const Keys hand(root, "hand", {"x", "y", "z"});
    p.hand.x = hand.number("x");
    p.hand.y = hand.number("y");
    p.hand.z = hand.number("z");
    return makeRope(p);
  });
}

}  // namespace detail

}  // namespace ropecage::grasp
