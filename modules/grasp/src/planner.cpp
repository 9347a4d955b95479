#include "ropecage/grasp/planner.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "collision.hpp"

namespace ropecage::grasp {

using core::InputError;

namespace {

/// Three significant digits, for reasons ("needs opening 0.2 > max_opening 0.1").
std::string num(double x) {
  std::ostringstream o;
  o << std::setprecision(3) << x;
  return o.str();
}

Eigen::Matrix3d segmentFrame(const Vec3& from, const Vec3& to, const Vec3& z) {
  const Vec3 x = (to - from).normalized();
  const Vec3 y = z.cross(x).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  return r;
}

/// Even-odd point-in-polygon test in the plane.
bool insidePolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      const double x = a.x() + (q.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (q.x() < x) in = !in;
    }
  }
  return in;
}

/// Algorithm 1 at sample k of P plus the closed-finger model and the caging
/// tests (planner.hpp). Fills the pose; returns "" when caging, else the reason.
std::string candidate(const GripperModel& g, const std::vector<RingSample>& P, int k, double parallel_tolerance,
                      Grasp& c) {
  const int n = static_cast<int>(P.size());
  const RingSample& s = P[k];
  const HandFrame frame = handFrame(s.normal, P[(k + 1) % n].normal, s.tangent, parallel_tolerance);
  const Vec3 x = frame.rotation.col(0), y = frame.rotation.col(1);
  const double tau_g = g.thresholds.tau_g, tau_f = g.thresholds.tau_f, tau_tip = g.thresholds.tau_tip;
  std::vector<Eigen::Vector2d> uv(n);
  double vmax = -std::numeric_limits<double>::infinity(), vmin = -vmax, umax = vmax;
  for (int j = 0; j < n; ++j) {
    const Vec3 d = P[j].position - s.position;
    uv[j] = Eigen::Vector2d(d.dot(x), d.dot(y));
    vmax = std::max(vmax, uv[j].y());
    vmin = std::min(vmin, uv[j].y());
    umax = std::max(umax, uv[j].x());
  }
  const double tau[2] = {vmax - tau_tip, vmin + tau_tip};
  const double B[2] = {0.5 * (g.finger.max_opening + g.finger.thickness),
                       -0.5 * (g.finger.max_opening + g.finger.thickness)};
  double uk[2], d[2], need_len[2];
  for (int i = 0; i < 2; ++i) {
    d[i] = std::abs(B[i] - tau[i]);
    uk[i] = std::max(-tau_g, tau_f - d[i]);
    need_len[i] = (uk[i] + tau_g) + std::hypot(tau_f - uk[i], tau[i] - B[i]);
  }

  c.ring_point = s.position;
  c.rotation = frame.rotation;
  c.quaternion = Eigen::Quaterniond(frame.rotation).normalized();
  c.approach = x;
  c.degenerate_frame = frame.degenerate;
  c.position = s.position - tau_g * x;
  for (int i = 0; i < 2; ++i) {
    c.fingertips[i] = s.position + tau_f * x + tau[i] * y;
    c.finger_bases[i] = s.position - tau_g * x + B[i] * y;
    c.knuckles[i] = s.position + uk[i] * x + B[i] * y;
  }
  c.ring_extent = vmax - vmin;
  c.tip_gap = std::abs(tau[0] - tau[1]);
  c.opening_needed = 2 * std::max(vmax, -vmin) + 2 * tau_g;
  c.curl_needed = std::max(d[0], d[1]);

  if (!(c.tip_gap < c.ring_extent))
    return "not caging: fingertip gap " + num(c.tip_gap) + " >= ring extent " + num(c.ring_extent);
  if (c.opening_needed > g.finger.max_opening)
    return "not caging: needs opening " + num(c.opening_needed) + " > max_opening " + num(g.finger.max_opening);
  if (c.curl_needed > g.finger.curl)
    return "not caging: fingertips must curl " + num(c.curl_needed) + " > curl " + num(g.finger.curl);
  const double len = std::max(need_len[0], need_len[1]);
  if (len > g.finger.length)
    return "not caging: fingers need length " + num(len) + " > finger.length " + num(g.finger.length);
  const std::vector<Eigen::Vector2d> loop{{-tau_g, B[0]}, {uk[0], B[0]}, {tau_f, tau[0]},
                                          {tau_f, tau[1]}, {uk[1], B[1]}, {-tau_g, B[1]}};
  int outside = 0;
  for (const auto& q : uv) outside += !insidePolygon(loop, q);
  if (outside > 0)
    return "not caging: ring not inside the closed fingers: " + std::to_string(outside) + " of " + std::to_string(n) +
           " samples outside, ring depth " + num(umax) + " vs fingertips at " + num(tau_f);
  return "";
}

std::string category(const std::string& reason) { return reason.substr(0, reason.find(':')); }

}  // namespace

void validateOptions(const GraspOptions& o) {
  auto check = [](double x, const char* key) {
    if (!std::isfinite(x) || x < 0) {
      std::ostringstream m;
      m << "grasp." << key << " must be finite and >= 0 (got " << x << ")";
      throw InputError(m.str());
    }
  };
  check(o.parallel_tolerance, "parallel_tolerance");
  check(o.min_ring_length, "min_ring_length");
  check(o.topological_weight, "topological_weight");
  check(o.shrink_weight, "shrink_weight");
  check(o.margin_weight, "margin_weight");
  check(o.clearance_weight, "clearance_weight");
}

std::vector<OrientedBox> gripperBoxes(const GripperModel& g, const Grasp& c) {
  std::vector<OrientedBox> boxes;
  const Vec3 x = c.rotation.col(0), z = c.rotation.col(2);
  OrientedBox palm;
  palm.part = "palm";
  palm.centre = c.position - 0.5 * g.palm.x * x;
  palm.rotation = c.rotation;
  palm.size = Vec3(g.palm.x, g.palm.y, g.palm.z);
  boxes.push_back(palm);
  for (int i = 0; i < 2; ++i) {
    const std::string name = "finger" + std::to_string(i);
    const Vec3 pts[3] = {c.finger_bases[i], c.knuckles[i], c.fingertips[i]};
    const char* parts[2] = {".proximal", ".distal"};
    for (int s = 0; s < 2; ++s) {
      const double len = (pts[s + 1] - pts[s]).norm();
      if (!(len > 1e-12)) continue;
      OrientedBox b;
      b.part = name + parts[s];
      b.centre = 0.5 * (pts[s] + pts[s + 1]);
      b.rotation = segmentFrame(pts[s], pts[s + 1], z);
      b.size = Vec3(len, g.finger.thickness, g.finger.width);
      boxes.push_back(b);
    }
  }
  return boxes;
}

struct GraspPlanner::Impl {
  GripperModel gripper;
  GraspOptions options;
  Vec3 up;
  double ground = 0;
  double diagonal = 0;
  double bvh_ms = 0;
  std::unique_ptr<detail::CollisionScene> scene;
};

GraspPlanner::GraspPlanner(const core::SurfaceMesh& mesh, const core::Vec3& up, double ground_height,
                           const GripperModel& gripper, const GraspOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validateGripper(gripper);
  validateOptions(options);
  if (!up.allFinite() || !(up.norm() > 0)) throw InputError("grasp: up must be a finite, non-zero vector");
  if (!std::isfinite(ground_height)) throw InputError("grasp: ground height must be finite");
  if (mesh.numFaces() == 0) throw InputError("grasp: the mesh has no faces");
  impl_->gripper = gripper;
  impl_->options = options;
  impl_->up = up.normalized();
  impl_->ground = ground_height;
  impl_->diagonal = mesh.bbox().diagonal();
  core::Stopwatch sw;
  impl_->scene = std::make_unique<detail::CollisionScene>(mesh, impl_->up, ground_height, options.fast_bvh_fit);
  impl_->bvh_ms = sw.elapsedMs();
}

GraspPlanner::~GraspPlanner() = default;
GraspPlanner::GraspPlanner(GraspPlanner&&) noexcept = default;
GraspPlanner& GraspPlanner::operator=(GraspPlanner&&) noexcept = default;

double GraspPlanner::bvhBuildMs() const { return impl_->bvh_ms; }
const GripperModel& GraspPlanner::gripper() const { return impl_->gripper; }
const GraspOptions& GraspPlanner::options() const { return impl_->options; }

bool GraspPlanner::collidesWithObject(const Grasp& grasp) const {
  return impl_->scene->objectCollides(gripperBoxes(impl_->gripper, grasp));
}
bool GraspPlanner::collidesWithTable(const Grasp& grasp) const {
  return impl_->scene->tableCollides(gripperBoxes(impl_->gripper, grasp));
}
double GraspPlanner::clearance(const Grasp& grasp) const {
  return impl_->scene->objectDistance(gripperBoxes(impl_->gripper, grasp));
}

GraspResult GraspPlanner::plan(const std::vector<rings::PlannedRing>& rings) const {
  const GripperModel& g = impl_->gripper;
  const GraspOptions& o = impl_->options;
  GraspResult r;
  if (rings.empty()) {
    r.status = "no rings: nothing to grasp";
    return r;
  }
  core::Stopwatch sw;
  const int S = g.thresholds.samples_per_ring;
  const double min_length = o.min_ring_length * impl_->diagonal;
  // Per-ring score terms (planner.hpp): T, S (normalised shrink), M.
  std::vector<std::string> defect(rings.size());
  double max_shrink = 0;
  for (size_t i = 0; i < rings.size(); ++i) {
    defect[i] = ringDefect(rings[i], min_length);
    if (defect[i].empty()) max_shrink = std::max(max_shrink, rings[i].initial_length - rings[i].length);
  }
  std::vector<double> ring_score(rings.size(), 0.0);
  for (size_t i = 0; i < rings.size(); ++i) {
    const auto& ring = rings[i];
    const bool topological = ring.caging.simple && !ring.caging.separating;  // a non-simple ring proves nothing
    const double shrink =
        max_shrink > 0 ? std::clamp((ring.initial_length - ring.length) / max_shrink, 0.0, 1.0) : 0.0;
    double margin = 0;
    if (!topological && std::isfinite(ring.caging.escape_margin) && ring.caging.escape_margin > 0)
      margin = ring.caging.escape_margin / (ring.caging.escape_margin + ring.length);
    ring_score[i] = o.topological_weight * (topological ? 1 : 0) + o.shrink_weight * shrink + o.margin_weight * margin;
  }

  std::vector<Grasp>& out = r.grasps;
  std::vector<size_t> caging;  // indices into out of candidates that passed the caging tests
  for (size_t i = 0; i < rings.size(); ++i) {
    if (!defect[i].empty()) {
      Grasp c;
      c.ring = static_cast<int>(i);
      c.sample = -1;
      if (!rings[i].points.empty() && rings[i].points[0].position.allFinite()) {
        c.ring_point = rings[i].points[0].position;
        c.position = c.ring_point;
      }
      c.reason = defect[i];
      out.push_back(c);
      continue;
    }
    const std::vector<RingSample> P = sampleRing(rings[i], S);
    for (int k = 0; k < S; ++k) {
      Grasp c;
      c.ring = static_cast<int>(i);
      c.sample = k;
      c.reason = candidate(g, P, k, o.parallel_tolerance, c);
      if (c.reason.empty()) caging.push_back(out.size());
      out.push_back(std::move(c));
    }
  }
  r.timings.add("candidates", sw.elapsedMs());

  sw.reset();
  std::vector<size_t> off_table;  // caging and clear of the table
  std::vector<std::vector<OrientedBox>> boxes(out.size());
  for (size_t idx : caging) {
    boxes[idx] = gripperBoxes(g, out[idx]);
    if (impl_->scene->tableCollides(boxes[idx]))
      out[idx].reason = "table collision";
    else
      off_table.push_back(idx);
  }
  r.timings.add("table", sw.elapsedMs());

  sw.reset();
  std::vector<size_t> accepted;
  for (size_t idx : off_table) {
    if (impl_->scene->objectCollides(boxes[idx])) {
      out[idx].reason = "object collision";
      out[idx].clearance = 0;
    } else {
      out[idx].accepted = true;
      accepted.push_back(idx);
    }
  }
  r.timings.add("collision", sw.elapsedMs());

  sw.reset();
  if (o.compute_clearance)
    for (size_t idx : accepted) out[idx].clearance = impl_->scene->objectDistance(boxes[idx]);
  r.timings.add("clearance", sw.elapsedMs());

  sw.reset();
  for (size_t idx : accepted) {
    Grasp& c = out[idx];
    const double clear = std::isfinite(c.clearance) ? std::min(c.clearance / g.thresholds.tau_g, 1.0) : 0.0;
    // Rounded to 1e-9 so that rounding noise does not decide between equal grasps (ring, sample order does).
    c.score = std::round((ring_score[c.ring] + o.clearance_weight * clear) * 1e9) * 1e-9;
  }
  std::stable_sort(out.begin(), out.end(), [](const Grasp& a, const Grasp& b) {
    if (a.accepted != b.accepted) return a.accepted;
    if (a.score != b.score) return a.score > b.score;
    if (a.ring != b.ring) return a.ring < b.ring;
    return a.sample < b.sample;
  });
  r.accepted = static_cast<int>(accepted.size());
  std::map<std::string, int> why;
  for (const Grasp& c : out)
    if (!c.accepted) ++why[category(c.reason)];
  std::string list;
  for (const auto& [k, v] : why) list += (list.empty() ? "" : ", ") + std::to_string(v) + " " + k;
  const std::string total = std::to_string(out.size()) + (out.size() == 1 ? " candidate" : " candidates");
  if (r.accepted > 0)
    r.status = "ok: " + std::to_string(r.accepted) + " of " + total + " accepted" +
               (list.empty() ? "" : " (rejected: " + list + ")");
  else
    r.status = "no grasp accepted: " + total + " rejected (" + list + ")";
  r.timings.add("ranking", sw.elapsedMs());
  return r;
}

GraspResult planGrasps(const core::SurfaceMesh& mesh, const std::vector<rings::PlannedRing>& rings,
                       const core::Vec3& up, double ground_height, const GripperModel& gripper,
                       const GraspOptions& options) {
  if (rings.empty()) {
    // Still validate the inputs, but no BVH is needed for nothing.
    validateGripper(gripper);
    validateOptions(options);
    if (!up.allFinite() || !(up.norm() > 0)) throw InputError("grasp: up must be a finite, non-zero vector");
    if (!std::isfinite(ground_height)) throw InputError("grasp: ground height must be finite");
    GraspResult r;
    r.status = "no rings: nothing to grasp";
    return r;
  }
  const GraspPlanner planner(mesh, up, ground_height, gripper, options);
  GraspResult r = planner.plan(rings);
  r.timings.steps.insert(r.timings.steps.begin(), {"bvh", planner.bvhBuildMs()});
  return r;
}

}  // namespace ropecage::grasp
