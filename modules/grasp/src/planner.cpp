#include "ropecage/grasp/planner.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "yaml_keys.hpp"

namespace ropecage::grasp {

using core::InputError;
using core::Vec3;
using detail::num3;

namespace {

std::string category(const std::string& reason) { return reason.substr(0, reason.find(':')); }
std::string detailOf(const std::string& reason) {
  const auto at = reason.find(": ");
  return at == std::string::npos ? reason : reason.substr(at + 2);
}
/// Millimetres, three significant digits ("19.7", "44").
std::string mm(double metres) { return num3(metres * 1000); }
std::string plural(int n, const std::string& word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

/// The hand's coordinates (u, v, w) → world.
struct HandPose {
  Vec3 origin;          ///< p_r
  Eigen::Matrix3d R;    ///< [x_p y_p z_p]
  Vec3 world(const Vec2& q) const { return origin + R.col(0) * q.x() + R.col(1) * q.y(); }
};

/// Everything the planner knows about one ring before its samples.
struct RingPrep {
  rings::CageKind cage = rings::CageKind::None;  ///< what the ring cages (its own, or inferred)
  std::string no_grasp;           ///< why the ring gets no candidates ("" = it does)
  std::vector<RingSample> samples;
  bool width_known = false;       ///< escape_width / loop_length computed (on demand: the sweep costs)
  double escape_width = kNaN;     ///< Linked: +inf; Waist: W
  double loop_length = kNaN;      ///< Gripper::loopLength (NaN: fixed fingers)
  double shrink = 0;
};

/// Least-squares plane of the samples: centroid and unit normal (zero when degenerate).
void ringPlane(const std::vector<RingSample>& P, Vec3& centroid, Vec3& normal) {
  centroid.setZero();
  for (const auto& s : P) centroid += s.position;
  centroid /= static_cast<double>(P.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& s : P) cov += (s.position - centroid) * (s.position - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);
  const Eigen::Vector3d ev = es.eigenvalues();
  normal = (ev[2] > 0 && ev[1] >= 1e-6 * ev[2]) ? Vec3(es.eigenvectors().col(0).normalized()) : Vec3::Zero();
}

/// The closed outer chain of the piece nearest `q` in `s` (−1: none, or open).
int pieceAt(const Section& s, const Vec2& q) {
  const LoopEvidence ev = classifyLoop(s, {}, q);
  return ev.ring_piece_closed ? ev.ring_piece : -1;
}

double hullPerimeter(const std::vector<const SectionChain*>& pieces) {
  std::vector<Vec2> pts;
  for (const SectionChain* c : pieces) pts.insert(pts.end(), c->points.begin(), c->points.end());
  return polylineLength(convexHull(pts), true);
}

}  // namespace

void validateOptions(const GraspOptions& o) {
  auto check = [](double x, const char* key) {
    if (!std::isfinite(x) || x < 0) {
      std::ostringstream m;
      m << "grasp." << key << " must be finite and >= 0 (got " << x << ")";
      throw InputError(m.str());
    }
  };
  check(o.min_ring_length, "min_ring_length");
  check(o.parallel_tolerance, "parallel_tolerance");
  if (!(o.clearance_cap > 0)) {
    std::ostringstream m;
    m << "grasp.clearance_cap must be > 0 (got " << o.clearance_cap << ")";
    throw InputError(m.str());
  }
  if (o.clearance_ranks < 0 || o.clearance_ranks > 4096)
    throw InputError("grasp.clearance_ranks must be in [0, 4096] (got " + std::to_string(o.clearance_ranks) + ")");
  if (o.sweep_levels < 1 || o.sweep_levels > 256)
    throw InputError("grasp.sweep_levels must be in [1, 256] (got " + std::to_string(o.sweep_levels) + ")");
  if (o.alternates < 0 || o.alternates > 64)
    throw InputError("grasp.alternates must be in [0, 64] (got " + std::to_string(o.alternates) + ")");
  if (o.collision_checker.empty()) throw InputError("grasp.collision_checker must not be empty");
}

struct GraspPlanner::Impl {
  GripperModel gripper;
  GraspOptions options;
  core::SurfaceMesh mesh;
  Vec3 up;
  double ground = 0;
  double diagonal = 0;
  std::unique_ptr<CollisionChecker> checker;
  std::unique_ptr<MeshSlicer> slicer;
  bool adjustable_loop = false;  ///< the gripper chooses its loop length per ring (the rope)

  // ---- per ring ----
  /// `cage`: what the ring cages (an alternate's is its ring's).
  RingPrep prepare(const rings::PlannedRing& ring, rings::CageKind cage) const;
  RingPrep prepare(const rings::PlannedRing& ring) const { return prepare(ring, ring.cage); }
  /// Fills prep.escape_width and prep.loop_length once.
  void escapeWidth(const rings::PlannedRing& ring, RingPrep& prep) const;
  double sweepWidth(const std::vector<RingSample>& P) const;
  // ---- per candidate, in order (planner.hpp steps 1–8) ----
  void candidate(const rings::PlannedRing& ring, RingPrep& prep, int k, Grasp& g) const;
  RingOutline outline(const std::vector<RingSample>& P, const HandPose& pose) const;
  std::string searchStandoff(const RingOutline& ring, double loop_length, const HandPose& pose, Closure& out,
                             std::vector<Part>& body) const;
  std::string holeReason(const HandPose& pose, const Closure& c, const Section& section, const LoopEvidence& ev,
                         const Vec3& ball, double radius) const;
  Part wrist(const Closure& c) const;
  // ---- over all candidates ----
  void rank(GraspResult& r) const;
  void summarise(const std::vector<rings::PlannedRing>& rings, const std::vector<RingPrep>& preps,
                 GraspResult& r) const;
};

GraspPlanner::GraspPlanner(const core::SurfaceMesh& mesh, const core::Vec3& up, double ground_height,
                           const GripperModel& gripper, const GraspOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validateGripper(gripper);
  validateOptions(options);
  if (!up.allFinite() || !(up.norm() > 0)) throw InputError("grasp: up must be a finite, non-zero vector");
  if (!std::isfinite(ground_height)) throw InputError("grasp: ground height must be finite");
  if (mesh.numFaces() == 0) throw InputError("grasp: the mesh has no faces");
  Impl& I = *impl_;
  I.gripper = gripper;
  I.options = options;
  I.mesh = mesh;
  I.up = up.normalized();
  I.ground = ground_height;
  I.diagonal = mesh.bbox().diagonal();
  I.checker = makeCollisionChecker(options.collision_checker, I.mesh, TablePlane{I.up, ground_height},
                                         options.collision);
  I.slicer = std::make_unique<MeshSlicer>(I.mesh);
  I.adjustable_loop = !std::isnan(gripper.hand->loopLength(1.0, 2.0));
}

GraspPlanner::~GraspPlanner() = default;
GraspPlanner::GraspPlanner(GraspPlanner&&) noexcept = default;
GraspPlanner& GraspPlanner::operator=(GraspPlanner&&) noexcept = default;

double GraspPlanner::checkerBuildMs() const { return impl_->checker->buildMs(); }
double GraspPlanner::slicerBuildMs() const { return impl_->slicer->buildMs(); }
const GripperModel& GraspPlanner::gripper() const { return impl_->gripper; }
const GraspOptions& GraspPlanner::options() const { return impl_->options; }

bool GraspPlanner::collidesWithObject(const Grasp& g) const { return impl_->checker->firstObjectContact(g.parts) >= 0; }
bool GraspPlanner::collidesWithTable(const Grasp& g) const { return impl_->checker->firstTableContact(g.parts) >= 0; }
double GraspPlanner::clearance(const Grasp& g) const { return impl_->checker->objectClearance(g.parts); }
Section GraspPlanner::section(const Grasp& g) const {
  return impl_->slicer->slice(g.ring_point, g.rotation.col(0), g.rotation.col(1), g.ring_point);
}

RingPrep GraspPlanner::Impl::prepare(const rings::PlannedRing& ring, rings::CageKind cage) const {
  RingPrep p;
  p.cage = cage;
  if (p.cage == rings::CageKind::None) {
    p.no_grasp = ring.cage_reason.empty() ? "not a cage" : ring.cage_reason;
    return p;
  }
  p.no_grasp = ringDefect(ring, options.min_ring_length * diagonal);
  if (!p.no_grasp.empty()) return p;
  p.samples = sampleRing(ring, gripper.placement.samples_per_ring);
  if (ring.initial_length > 0) p.shrink = std::clamp((ring.initial_length - ring.length) / ring.initial_length, 0.0, 1.0);
  return p;
}

void GraspPlanner::Impl::escapeWidth(const rings::PlannedRing& ring, RingPrep& p) const {
  if (p.width_known) return;
  p.width_known = true;
  if (p.cage == rings::CageKind::Linked) {
    p.escape_width = kInf;
  } else {
    double w = sweepWidth(p.samples);
    const auto& c = ring.caging;
    if (c.simple && c.separating)
      for (const auto& side : c.sides)
        if (std::isfinite(side.margin) && side.faces > 0) w = std::min(w, ring.length + side.margin);
    if (std::isfinite(c.escape_margin)) w = std::min(w, ring.length + c.escape_margin);
    p.escape_width = w;  // +inf: no estimate; the length test then rejects
  }
  p.loop_length = gripper.hand->loopLength(ring.length, p.escape_width);
}

double GraspPlanner::Impl::sweepWidth(const std::vector<RingSample>& P) const {
  Vec3 c, n;
  ringPlane(P, c, n);
  if (n.isZero()) return kInf;
  const Vec3 e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  auto to2d = [&](const Vec3& p) { return Vec2((p - c).dot(e1), (p - c).dot(e2)); };
  // Sections are taken inside a ball around the piece being followed, grown
  // (up to the whole mesh) while a cut curve near the piece shows it is too small.
  auto sliceAround = [&](const Vec3& origin, const Eigen::AlignedBox2d& near, double radius, Section& s) {
    for (;;) {
      const Vec3 centre = origin + e1 * near.center().x() + e2 * near.center().y();
      s = slicer->slice(origin, e1, e2, centre, radius >= diagonal ? kInf : radius);
      bool cut = false;
      for (const auto& ch : s.chains) cut |= !ch.closed && near.intersects(ch.box);
      if (!cut) return;
      radius *= 2;
    }
  };
  Eigen::AlignedBox2d ring_box;
  for (const auto& q : P) ring_box.extend(to2d(q.position));
  Section s0;
  sliceAround(c, ring_box, 0.75 * ring_box.diagonal().norm(), s0);
  const int piece = pieceAt(s0, to2d(P[0].position));
  if (piece < 0) return kInf;
  const double w0 = hullPerimeter({&s0.chains[piece]});
  const int levels = options.sweep_levels;
  double width = kInf;
  for (const double sigma : {1.0, -1.0}) {
    double extent = 0;
    for (const Vec3& v : mesh.positions()) extent = std::max(extent, sigma * (v - c).dot(n));
    double side = w0;
    Eigen::AlignedBox2d box = s0.chains[piece].box;
    const double step = extent / levels;
    for (int k = 1; k <= levels && step > 0; ++k) {
      const Vec3 o = c + sigma * (k * step - (k == levels ? 1e-6 * step : 0.0)) * n;
      Eigen::AlignedBox2d grown = box;
      grown.min().array() -= 2 * step;
      grown.max().array() += 2 * step;
      Section s;
      sliceAround(o, grown, 0.5 * grown.diagonal().norm() + step, s);
      std::vector<const SectionChain*> pieces;
      Eigen::AlignedBox2d next;
      for (const auto& ch : s.chains)
        if (ch.closed && ch.area > 0 && grown.intersects(ch.box)) {
          pieces.push_back(&ch);
          next.extend(ch.box);
        }
      if (pieces.empty()) break;  // the side ends here
      side = std::max(side, hullPerimeter(pieces));
      box = next;
    }
    width = std::min(width, side);
  }
  return width;
}

namespace {

void measure(RingOutline& o) {
  o.depth = -kInf;
  o.v_min = kInf;
  o.v_max = -kInf;
  for (const Vec2& q : o.points) {
    o.depth = std::max(o.depth, q.x());
    o.v_min = std::min(o.v_min, q.y());
    o.v_max = std::max(o.v_max, q.y());
  }
}

}  // namespace

RingOutline GraspPlanner::Impl::outline(const std::vector<RingSample>& P, const HandPose& pose) const {
  RingOutline o;
  for (const auto& s : P) {
    const Vec3 d = s.position - pose.origin;
    o.points.emplace_back(d.dot(pose.R.col(0)), d.dot(pose.R.col(1)));
  }
  measure(o);
  return o;
}

Part GraspPlanner::Impl::wrist(const Closure& c) const {
  Part w;
  w.name = "wrist";
  w.shape = Part::Shape::Cylinder;
  w.body = true;
  w.centre = Vec3(c.back - 0.5 * gripper.reach.wrist_length, 0, 0);
  w.rotation << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // columns (0,0,−1), (0,1,0), (1,0,0): its axis along u
  w.size = Vec3(gripper.reach.wrist_radius, gripper.reach.wrist_radius, gripper.reach.wrist_length);
  return w;
}

std::string GraspPlanner::Impl::searchStandoff(const RingOutline& ring, double loop_length, const HandPose& pose,
                                               Closure& out, std::vector<Part>& body) const {
  const auto& pl = gripper.placement;
  const int steps = static_cast<int>(std::floor((pl.max_standoff - pl.min_standoff) / pl.standoff_step + 1e-9)) + 1;
  std::string blocked;  // "object collision: palm hits the object"
  double last = pl.min_standoff;
  for (int i = 0; i < steps; ++i) {
    const double s = pl.min_standoff + i * pl.standoff_step;
    Closure c = gripper.hand->close(ring, s, loop_length);
    if (!c.failure.empty()) {
      if (i == 0) return c.failure;
      return blocked + " up to stand-off " + num3(last) + " m, and from " + num3(s) + " m " + c.failure;
    }
    body.clear();
    for (const Part& p : c.parts)
      if (p.body) body.push_back(transformed(p, pose.origin, pose.R));
    body.push_back(transformed(wrist(c), pose.origin, pose.R));
    last = s;
    if (const int t = checker->firstTableContact(body); t >= 0) {
      blocked = "table collision: " + body[t].name + " under the table";
      continue;
    }
    if (const int o = checker->firstObjectContact(body); o >= 0) {
      blocked = "object collision: " + body[o].name + " hits the object";
      if (body[o].grows) return blocked + " from stand-off " + num3(s) + " m on";  // and at every larger one
      continue;
    }
    out = std::move(c);
    return "";
  }
  return blocked + " at every stand-off from " + num3(pl.min_standoff) + " to " + num3(last) + " m";
}

std::string GraspPlanner::Impl::holeReason(const HandPose& pose, const Closure& c, const Section& section,
                                           const LoopEvidence& ev, const Vec3& ball, double radius) const {
  // The passage: the narrowest gap between the ring's piece and any other curve of the section.
  const SectionChain& piece = section.chains[ev.ring_piece];
  double gap = kInf;
  for (size_t j = 0; j < section.chains.size(); ++j) {
    const SectionChain& other = section.chains[j];
    if (static_cast<int>(j) == ev.ring_piece || static_cast<int>(j) == ev.ring_chain || other.points.size() < 2) continue;
    if (piece.box.exteriorDistance(other.box) >= gap) continue;
    if (insidePolygon(piece.points, other.points[0])) continue;  // a hole in the ring's own piece
    gap = std::min(gap, distanceBetween(piece.points, true, other.points, other.closed));
  }
  if (!std::isfinite(gap)) return "";
  // Its extent across the loop plane: how far the loop stays clean in offset sections.
  const Vec3 z = pose.R.col(2);
  auto clean = [&](double delta) {
    const Section s = slicer->slice(pose.origin + delta * z, pose.R.col(0), pose.R.col(1), ball + delta * z, radius);
    const LoopEvidence e = classifyLoop(s, c.loop, Vec2::Zero());
    return e.ring_piece_closed && e.ring_piece_enclosed && e.crossed == 0 && e.enclosed_pieces == 1;
  };
  const double half = 0.5 * c.loop_width;
  double extent = 0;
  for (const double sigma : {1.0, -1.0}) {
    if (clean(sigma * half)) {
      extent += half;
      continue;
    }
    double lo = 0, hi = half;
    for (int it = 0; it < 5; ++it) {  // to half a finger width / 32
      const double mid = 0.5 * (lo + hi);
      (clean(sigma * mid) ? lo : hi) = mid;
    }
    extent += lo;
  }
  const std::string hole = "hole too small: hole " + mm(extent) + " × " + mm(gap) + " mm < ";
  if (extent < c.loop_width - 1e-9) return hole + "finger width " + mm(c.loop_width) + " mm";
  if (gap < c.loop_thickness) return hole + "finger thickness " + mm(c.loop_thickness) + " mm";
  return "";
}

void GraspPlanner::Impl::candidate(const rings::PlannedRing& ring, RingPrep& prep, int k, Grasp& g) const {
  const std::vector<RingSample>& P = prep.samples;
  // 1. Frame from the ring.
  const HandFrame frame = ringFrame(P, k, options.parallel_tolerance);
  const HandPose pose{P[k].position, frame.rotation};
  const Vec3 x = frame.rotation.col(0);
  g.ring_point = pose.origin;
  g.rotation = frame.rotation;
  g.quaternion = Eigen::Quaterniond(frame.rotation).normalized();
  g.approach = x;
  g.position = pose.origin;
  g.frame_from_normals = frame.degenerate;
  // 2. Approach cone.
  g.approach_up_deg = std::asin(std::clamp(x.dot(up), -1.0, 1.0)) * 180 / M_PI;
  if (g.approach_up_deg > gripper.reach.max_approach_up_deg + 1e-9) {
    g.reason = "approach from below: " + num3(g.approach_up_deg) + "° upward > " +
               num3(gripper.reach.max_approach_up_deg) + "°";
    return;
  }
  // 3–4. Close around the ring's outline; search the stand-off.
  if (adjustable_loop) escapeWidth(ring, prep);  // the rope's loop length depends on it
  RingOutline ro = outline(P, pose);
  g.ring_depth = ro.depth;
  Closure c;
  std::vector<Part> body;
  g.reason = searchStandoff(ro, prep.loop_length, pose, c, body);
  if (!g.reason.empty()) return;
  // 5. Caging evidence from the section in the loop plane (inside a ball around the loop).
  Section section;
  LoopEvidence ev;
  Vec3 ball;
  double radius = 0;
  auto sliceAndClassify = [&] {
    Eigen::AlignedBox2d lb;
    for (const Vec2& q : c.loop) lb.extend(q);
    ball = pose.world(lb.center());
    radius = 0.5 * lb.diagonal().norm() + 2 * c.loop_thickness + 1e-3 * diagonal;
    section = slicer->slice(pose.origin, x, frame.rotation.col(1), ball, radius);
    ev = classifyLoop(section, c.loop, Vec2::Zero());
  };
  sliceAndClassify();
  // Where the object's own section around the ring reaches beyond the ring's
  // samples (a ring off its plane, a bulge next to it), the hand closes around
  // that section instead: once more, with the piece in the outline.
  if (ev.ring_piece >= 0 && ev.ring_piece_closed) {
    const SectionChain& piece = section.chains[ev.ring_piece];
    Eigen::AlignedBox2d rb;
    for (const Vec2& q : ro.points) rb.extend(q);
    rb.min().array() -= 5e-4;
    rb.max().array() += 5e-4;
    if (!rb.contains(piece.box)) {
      ro.points.insert(ro.points.end(), piece.points.begin(), piece.points.end());
      measure(ro);
      g.ring_depth = ro.depth;
      g.reason = searchStandoff(ro, prep.loop_length, pose, c, body);
      if (!g.reason.empty()) return;
      sliceAndClassify();
    }
  }
  g.standoff = c.standoff;
  g.tip_depth = c.tip_depth;
  g.loop_length = c.loop_length;
  g.position = pose.origin - c.standoff * x;
  for (const Vec2& q : c.loop) g.hand_loop.push_back(pose.world(q));
  g.fingertips = {pose.world(c.tips[0]), pose.world(c.tips[1])};
  std::vector<Part> loop_parts;
  for (const Part& p : c.parts)
    if (!p.body) loop_parts.push_back(transformed(p, pose.origin, pose.R));
  g.parts = body;
  g.parts.insert(g.parts.end(), loop_parts.begin(), loop_parts.end());
  g.enclosed_pieces = ev.enclosed_pieces;
  g.crossed_pieces = ev.crossed;
  if (ev.ring_piece < 0 || !ev.ring_piece_closed) {
    g.reason = "not caging: the ring's part leaves the hand's reach";
    return;
  }
  if (ev.crossed > 0) {
    g.reason = "not caging: crosses " + plural(ev.crossed, "part") + " of the object";
    return;
  }
  if (!ev.ring_piece_enclosed) {
    g.reason = "not caging: does not enclose the ring's part";
    return;
  }
  if (ev.enclosed_pieces > 1) {
    const int others = ev.enclosed_pieces - 1;
    g.reason = "not caging: encloses " + std::to_string(others) + " other part" + (others == 1 ? "" : "s") +
               " of the object";
    return;
  }
  // 6. A length cage needs a loop shorter than what slips off.
  escapeWidth(ring, prep);
  if (prep.cage == rings::CageKind::Waist && !std::isfinite(prep.escape_width)) {
    g.reason = "not caging: no escape width to check the length cage against";
    return;
  }
  if (prep.cage == rings::CageKind::Waist && !(c.loop_length < prep.escape_width)) {
    g.reason = "loop too long: loop " + num3(c.loop_length) + " m ≥ escape width " + num3(prep.escape_width) + " m";
    return;
  }
  // 7. The loop's own parts.
  if (const int t = checker->firstTableContact(loop_parts); t >= 0) {
    g.reason = "table collision: " + loop_parts[t].name + " under the table";
    return;
  }
  if (const int o = checker->firstObjectContact(loop_parts); o >= 0) {
    if (prep.cage == rings::CageKind::Linked) g.reason = holeReason(pose, c, section, ev, ball, radius);
    if (g.reason.empty()) g.reason = "object collision: " + loop_parts[o].name + " hits the object";
    return;
  }
  // 8. Accepted.
  g.accepted = true;
}

void GraspPlanner::Impl::rank(GraspResult& r) const {
  std::vector<Grasp>& out = r.grasps;
  auto key = [](const Grasp& g) {
    const double slack = g.cage == rings::CageKind::Linked ? 0.0 : std::floor(g.slack * 1000);
    return std::make_tuple(g.cage == rings::CageKind::Linked ? 0 : 1, -slack, -std::round(g.shrink * 1e6), g.ring,
                           g.alternate, g.sample);
  };
  std::stable_sort(out.begin(), out.end(), [&](const Grasp& a, const Grasp& b) {
    if (a.accepted != b.accepted) return a.accepted;
    if (!a.accepted)
      return std::make_tuple(a.ring, a.alternate, a.sample) < std::make_tuple(b.ring, b.alternate, b.sample);
    return key(a) < key(b);
  });
  const double cos_half = std::cos(0.5 * gripper.ranking.nms_angle_deg * M_PI / 180);
  std::vector<size_t> kept;
  for (size_t i = 0; i < out.size() && out[i].accepted; ++i) {
    Grasp& g = out[i];
    for (size_t j : kept) {
      const Grasp& h = out[j];
      // Rotation angle between the two frames: |w| of the relative quaternion = cos(angle/2).
      const double w = std::abs(h.quaternion.dot(g.quaternion));
      if ((g.position - h.position).norm() < gripper.ranking.nms_distance && w > cos_half) {
        g.suppressed_by = h.rank;
        break;
      }
    }
    if (g.suppressed_by < 0) {
      g.rank = static_cast<int>(kept.size());
      kept.push_back(i);
    }
  }
  r.distinct = static_cast<int>(kept.size());
  for (Grasp& g : out) g.score = g.rank >= 0 ? static_cast<double>(r.distinct - g.rank) / r.distinct : 0.0;
  // Kept grasps first (by rank), then suppressed, then rejected.
  std::stable_sort(out.begin(), out.end(), [](const Grasp& a, const Grasp& b) {
    const int ca = a.rank >= 0 ? 0 : a.accepted ? 1 : 2, cb = b.rank >= 0 ? 0 : b.accepted ? 1 : 2;
    return ca < cb;
  });
}

void GraspPlanner::Impl::summarise(const std::vector<rings::PlannedRing>& rings, const std::vector<RingPrep>& preps,
                                   GraspResult& r) const {
  struct Count {
    int n = 0;
    std::string example;
  };
  std::vector<std::map<std::string, Count>> why(rings.size());
  std::map<std::string, int> all;
  r.rings.resize(rings.size());
  for (size_t i = 0; i < rings.size(); ++i) {
    RingSummary& s = r.rings[i];
    s.ring = static_cast<int>(i);
    s.cage = preps[i].cage;
    s.length = rings[i].length;
    s.escape_width = preps[i].escape_width;
    s.loop_length = preps[i].loop_length;
  }
  for (const Grasp& g : r.grasps) {
    RingSummary& s = r.rings[g.ring];
    ++s.candidates;
    s.alternates_tried = std::max(s.alternates_tried, g.alternate + 1);
    if (g.accepted) {
      ++s.accepted;
      if (g.rank >= 0 && (s.best_rank < 0 || g.rank < s.best_rank)) s.best_rank = g.rank;
      continue;
    }
    Count& c = why[g.ring][category(g.reason)];
    if (c.n++ == 0) c.example = detailOf(g.reason);
    ++all[category(g.reason)];
  }
  int none = 0, defective = 0;
  for (size_t i = 0; i < rings.size(); ++i) {
    RingSummary& s = r.rings[i];
    std::string head = "ring " + std::to_string(i) + " (" + rings::toString(s.cage) +
                       ", " + num3(s.length) + " m";
    if (s.cage == rings::CageKind::Waist && std::isfinite(s.escape_width))
      head += ", escape width " + num3(s.escape_width) + " m";
    if (std::isfinite(s.loop_length)) head += ", loop " + num3(s.loop_length) + " m";
    head += "): ";
    if (!preps[i].no_grasp.empty()) {
      s.line = head + "no grasp: " + preps[i].no_grasp;
      ++(s.cage == rings::CageKind::None ? none : defective);
      continue;
    }
    s.line = head + std::to_string(s.accepted) + " of " + std::to_string(s.candidates) + " accepted";
    if (s.alternates_tried > 0) s.line += " (" + plural(s.alternates_tried, "alternate") + " tried)";
    if (s.best_rank >= 0) s.line += ", best rank " + std::to_string(s.best_rank);
    std::string list;
    for (const auto& [cat, c] : why[i])
      list += (list.empty() ? "" : ", ") + std::to_string(c.n) + " " + cat + " (e.g. " + c.example + ")";
    if (!list.empty()) s.line += ": " + list;
  }
  const int total = static_cast<int>(r.grasps.size());
  std::string list;
  for (const auto& [cat, n] : all) list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + cat;
  if (none > 0) list += (list.empty() ? "" : ", ") + plural(none, "ring") + " no cage";
  if (defective > 0) list += (list.empty() ? "" : ", ") + plural(defective, "degenerate ring");
  if (r.accepted > 0)
    r.status = "ok: " + std::to_string(r.accepted) + " of " + plural(total, "candidate") + " accepted, " +
               std::to_string(r.distinct) + " distinct" + (list.empty() ? "" : " (rejected: " + list + ")");
  else
    r.status = "no grasp accepted: " + plural(total, "candidate") + " rejected (" + list + ")";
}

GraspResult GraspPlanner::plan(const std::vector<rings::PlannedRing>& rings) const {
  const Impl& I = *impl_;
  GraspResult r;
  if (rings.empty()) {
    r.status = "no rings: nothing to grasp";
    return r;
  }
  core::Stopwatch sw;
  std::vector<RingPrep> preps;
  for (const auto& ring : rings) preps.push_back(I.prepare(ring));
  r.timings.add("rings", sw.elapsedMs());
  sw.reset();
  // Candidates on one ring (the ring i itself, alt = −1, or its alternate alt); how many were accepted.
  auto plant = [&](const rings::PlannedRing& ring, RingPrep& prep, int i, int alt) {
    const size_t first = r.grasps.size();
    int accepted = 0;
    for (int k = 0; k < static_cast<int>(prep.samples.size()); ++k) {
      Grasp g;
      g.ring = i;
      g.alternate = alt;
      g.sample = k;
      g.cage = prep.cage;
      g.shrink = prep.shrink;
      I.candidate(ring, prep, k, g);
      accepted += g.accepted;
      r.grasps.push_back(std::move(g));
    }
    // What the ring's escape width is (when some candidate needed it), on all of its candidates.
    for (size_t j = first; j < r.grasps.size(); ++j) {
      Grasp& g = r.grasps[j];
      g.escape_width = prep.escape_width;
      if (std::isfinite(g.loop_length) && prep.width_known)
        g.slack = prep.cage == rings::CageKind::Linked ? kInf : prep.escape_width - g.loop_length;
    }
    r.accepted += accepted;
    return accepted;
  };
  for (size_t i = 0; i < rings.size(); ++i) {
    if (!preps[i].no_grasp.empty()) continue;
    if (plant(rings[i], preps[i], static_cast<int>(i), -1) > 0) continue;
    const int n_alt = std::min<int>(I.options.alternates, static_cast<int>(rings[i].alternates.size()));
    for (int a = 0; a < n_alt; ++a) {
      const rings::PlannedRing& alt = rings[i].alternates[static_cast<size_t>(a)];
      RingPrep prep = I.prepare(alt, preps[i].cage);
      if (!prep.no_grasp.empty()) continue;
      if (plant(alt, prep, static_cast<int>(i), a) > 0) break;
    }
  }
  r.timings.add("candidates", sw.elapsedMs());
  sw.reset();
  I.rank(r);
  I.summarise(rings, preps, r);
  r.timings.add("ranking", sw.elapsedMs());
  sw.reset();
  for (Grasp& g : r.grasps) {
    if (g.rank < 0 || g.rank >= I.options.clearance_ranks) continue;
    // The hand's clearance: not the arm (far behind), nor a rope's tail (it
    // leaves the knot next to the object by design).
    std::vector<Part> hand;
    for (const Part& p : g.parts)
      if (p.name != "wrist" && !p.grows) hand.push_back(p);
    g.clearance = I.checker->objectClearance(hand, I.options.clearance_cap);
  }
  r.timings.add("clearance", sw.elapsedMs());
  for (const RingSummary& s : r.rings) {
    if (r.accepted == 0)
      spdlog::info("grasps: {}", s.line);
    else
      spdlog::debug("grasps: {}", s.line);
  }
  return r;
}

GraspResult planGrasps(const core::SurfaceMesh& mesh, const std::vector<rings::PlannedRing>& rings,
                       const core::Vec3& up, double ground_height, const GripperModel& gripper,
                       const GraspOptions& options) {
  if (rings.empty()) {
    // Still validate the inputs, but nothing needs building for nothing.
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
  r.timings.steps.insert(r.timings.steps.begin(), {{"checker", planner.checkerBuildMs()},
                                                    {"slicer", planner.slicerBuildMs()}});
  return r;
}

}  // namespace ropecage::grasp
