#include "ropecage/grasp/rope.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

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
    const Loop& loop = tightened(ring, loop_length);
    c.loop = loop.points;
    c.loop_length = loop.length;
    c.tips = loop.tips;
    c.tip_depth = loop.depth;
    c.standoff = loop.knot + rho + s;
    c.back = -c.standoff - p_.hand.x;
    const double target = loop.target, t = loop.knot;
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
      tail.grows = true;  // starts at the knot whatever the stand-off: once it meets the object it always does
      c.parts.push_back(tail);
    }
    return c;
  }

 private:
  /// The tightened loop around an outline (it does not depend on the stand-off).
  struct Loop {
    std::vector<Vec2> outline;  ///< the key: the outline's points, …
    double asked = -1;          ///< … the loop length asked for …
    double diameter = -1;       ///< … and the rope's diameter
    std::vector<Vec2> points;   ///< the rope's centre line
    double length = 0, target = 0, knot = 0, depth = 0;
    std::array<Vec2, 2> tips{Vec2::Zero(), Vec2::Zero()};
  };

  /// Perimeter of the hull of the convex polygon h (counter-clockwise) and the point q, in O(n).
  static double hullPerimeterWith(const std::vector<Vec2>& h, const Vec2& q, double perimeter) {
    const size_t n = h.size();
    if (n < 3) {
      std::vector<Vec2> all = h;
      all.push_back(q);
      return polylineLength(convexHull(all), true);
    }
    double visible = 0;
    int first = -1, last = -1;  // the visible chain runs over edges first … last (cyclically)
    for (size_t i = 0; i < n; ++i) {
      const Vec2 &a = h[i], &b = h[(i + 1) % n];
      const bool seen = (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x()) < 0;
      if (!seen) continue;
      visible += (b - a).norm();
      const size_t prev = (i + n - 1) % n;
      const Vec2 &pa = h[prev], &pb = h[i];
      const bool prev_seen = (pb.x() - pa.x()) * (q.y() - pa.y()) - (pb.y() - pa.y()) * (q.x() - pa.x()) < 0;
      if (!prev_seen) first = static_cast<int>(i);
      const Vec2 &na = h[(i + 1) % n], &nb = h[(i + 2) % n];
      const bool next_seen = (nb.x() - na.x()) * (q.y() - na.y()) - (nb.y() - na.y()) * (q.x() - na.x()) < 0;
      if (!next_seen) last = static_cast<int>((i + 1) % n);
    }
    if (first < 0) return perimeter;  // q inside
    return perimeter - visible + (q - h[first]).norm() + (h[last] - q).norm();
  }

  const Loop& tightened(const RingOutline& ring, double loop_length) const {
    // One per thread: the planner asks for the same loop at every stand-off it tries.
    thread_local std::map<const Rope*, Loop> memo;
    Loop& m = memo[this];
    if (m.asked == loop_length && m.diameter == p_.rope.diameter && m.outline == ring.points) return m;
    m.outline = ring.points;
    m.asked = loop_length;
    m.diameter = p_.rope.diameter;
    const double rho = 0.5 * p_.rope.diameter;
    const std::vector<Vec2> h0 = convexHull(ring.points);
    const double p0 = polylineLength(h0, true);
    // Loop length (centre line) with the knot at (−t, 0): the hull of the
    // outline and the knot, grown by the rope's radius.
    auto lengthAt = [&](double t) { return hullPerimeterWith(h0, Vec2(-t, 0), p0) + 2 * M_PI * rho; };
    m.target = std::max(loop_length, lengthAt(0));
    double lo = 0, hi = m.target;
    for (int it = 0; it < 60 && hi - lo > 1e-7; ++it) {  // 0.1 µm
      const double mid = 0.5 * (lo + hi);
      (lengthAt(mid) < m.target ? lo : hi) = mid;
    }
    m.knot = 0.5 * (lo + hi);
    std::vector<Vec2> q = h0;
    q.emplace_back(-m.knot, 0);
    const std::vector<Vec2> hull = convexHull(q);
    m.points = grow(hull, rho);
    m.length = polylineLength(m.points, true);
    m.depth = -std::numeric_limits<double>::infinity();
    for (const Vec2& p : m.points) m.depth = std::max(m.depth, p.x());
    // The rope leaves the ring towards the knot at the knot's two hull neighbours.
    m.tips = {Vec2::Zero(), Vec2::Zero()};
    for (size_t i = 0; i < hull.size(); ++i)
      if (hull[i] == Vec2(-m.knot, 0)) {
        m.tips = {hull[(i + 1) % hull.size()], hull[(i + hull.size() - 1) % hull.size()]};
        break;
      }
    return m;
  }

  RopeParams p_;
};

}  // namespace

std::shared_ptr<const Gripper> makeRope(const RopeParams& params) { return std::make_shared<Rope>(params); }

namespace detail {

std::unique_ptr<Gripper> ropeFromYaml(const YAML::Node& own) {
  std::set<std::string> known{"rope", "hand"};
  known.insert(gripperCommonKeys().begin(), gripperCommonKeys().end());
  rejectUnknown(own, known, "");
  RopeParams p;
  const Keys rope(own, "rope", {"length", "diameter", "play"});
  p.rope.length = rope.number("length");
  p.rope.diameter = rope.number("diameter");
  p.rope.play = rope.number("play");
  const Keys hand(own, "hand", {"x", "y", "z"});
  p.hand.x = hand.number("x");
  p.hand.y = hand.number("y");
  p.hand.z = hand.number("z");
  return std::make_unique<Rope>(p);
}

}  // namespace detail

}  // namespace ropecage::grasp
