#include "ropecage/rings/planner.hpp"

#include <algorithm>
#include <cmath>

#include "ropecage/rings/isocurve.hpp"

namespace ropecage::rings {

using core::InputError;
using core::SurfaceMesh;

std::string toString(CageKind kind) {
  switch (kind) {
    case CageKind::Linked: return "linked";
    case CageKind::Waist: return "waist";
    case CageKind::None: return "none";
  }
  return "none";
}

void validateOptions(const PlannerOptions& o) {
  if (o.isovalues < 1) throw InputError("rings.isovalues must be >= 1 (got " + std::to_string(o.isovalues) + ")");
  auto finiteNonNegative = [](double x) { return std::isfinite(x) && x >= 0; };
  if (!finiteNonNegative(o.merge_tolerance)) throw InputError("rings.merge_tolerance must be finite and >= 0");
  if (o.stretch.max_rounds < 0) throw InputError("stretch.max_rounds must be >= 0");
  if (o.stretch.bisection_iterations < 1) throw InputError("stretch.bisection_iterations must be >= 1");
  if (!finiteNonNegative(o.stretch.angle_tolerance) || o.stretch.angle_tolerance >= M_PI)
    throw InputError("stretch.angle_tolerance must be finite, >= 0 and < pi");
  if (!finiteNonNegative(o.stretch.collapse_length)) throw InputError("stretch.collapse_length must be finite and >= 0");
  if (o.caging.sweep_levels < 1) throw InputError("caging.sweep_levels must be >= 1");
  if (!finiteNonNegative(o.field.ground_tolerance)) throw InputError("field.ground_tolerance must be finite and >= 0");
}

namespace {

double pointSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

/// One-sided Hausdorff distance from A's points to B's closed polyline,
/// stopping early once it exceeds `limit`.
double directedHausdorff(const std::vector<SurfacePoint>& A, const std::vector<SurfacePoint>& B, double limit,
                         size_t stride = 1) {
  double worst = 0;
  for (size_t i = 0; i < A.size(); i += stride) {
    const SurfacePoint& p = A[i];
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < B.size() && best > worst; ++j)
      best = std::min(best, pointSegment(p.position, B[j].position, B[(j + 1) % B.size()].position));
    worst = std::max(worst, best);
    if (worst > limit) return worst;
  }
  return worst;
}

}  // namespace

PlanResult planRings(const SurfaceMesh& mesh, const Vec3& up, const PlannerOptions& o) {
  validateOptions(o);
  PlanResult r;
  const double diag = mesh.bbox().diagonal();
  core::Stopwatch sw;
  r.field = topology::computeField(mesh, up, o.field);
  r.timings.add("field", sw.elapsedMs());

  sw.reset();
  r.flood = topology::floodCriticalPoints(mesh, r.field.values, r.field.sources);
  r.timings.add("flooding", sw.elapsedMs());

  sw.reset();
  std::vector<double> crit;
  for (const auto& c : r.flood.points) crit.push_back(c.value);
  r.isovalues = ringIsovalues(o.isovalues, r.field.max_value, crit, o.missed_branches);
  std::vector<IsoLoop> loops;
  for (double c : r.isovalues) {
    auto l = extractIsoLoops(mesh, r.field.values, c);
    for (auto& x : l) loops.push_back(std::move(x));
  }
  r.initial_rings = static_cast<int>(loops.size());
  r.timings.add("isocurves", sw.elapsedMs());

  sw.reset();
  // Stretch every initial ring. Rings that converge to the same place are
  // merged (Hausdorff distance and length difference within merge_tolerance
  // of the diagonal), keeping the one that changed most; with early_merge a
  // ring is stopped as soon as it is that close to a ring already converged.
  const double tol = o.merge_tolerance * diag;
  std::vector<PlannedRing> kept;
  std::vector<core::BoundingBox> kept_box;
  auto boxOf = [](const std::vector<SurfacePoint>& pts) {
    core::BoundingBox b{pts.front().position, pts.front().position};
    for (const SurfacePoint& q : pts) {
      b.min = b.min.cwiseMin(q.position);
      b.max = b.max.cwiseMax(q.position);
    }
    return b;
  };
  // Hausdorff distance ≤ tol needs each box inside the other grown by tol.
  auto boxesClose = [&](const core::BoundingBox& a, const core::BoundingBox& b) {
    return (a.min - b.min).cwiseAbs().maxCoeff() <= tol && (a.max - b.max).cwiseAbs().maxCoeff() <= tol;
  };
  double merge_ms = 0;
  auto sameAs = [&](const std::vector<SurfacePoint>& pts, double len) -> int {
    core::Stopwatch msw;
    int found = -1;
    const core::BoundingBox box = boxOf(pts);
    for (size_t k = 0; k < kept.size() && found < 0; ++k) {
      if (std::abs(kept[k].length - len) > tol) continue;
      if (!boxesClose(box, kept_box[k])) continue;
      // A few points first: most candidates are rejected there.
      if (directedHausdorff(pts, kept[k].points, tol, std::max<size_t>(1, pts.size() / 8)) > tol) continue;
      if (directedHausdorff(pts, kept[k].points, tol) > tol) continue;
      if (directedHausdorff(kept[k].points, pts, tol) > tol) continue;
      found = static_cast<int>(k);
    }
    merge_ms += msw.elapsedMs();
    return found;
  };
  for (const IsoLoop& loop : loops) {
    int target = -1;
    auto stop = [&](const StretchResult& s) {
      // Every fourth round is often enough: a ring moves little per round.
      target = o.early_merge && s.rounds % 4 == 0 ? sameAs(s.points, s.length) : -1;
      return target >= 0;
    };
    StretchResult s = stretchRing(mesh, loop.sleeve, diag, o.stretch, stop);
    if (s.collapsed) {
      ++r.collapsed;
      continue;
    }
    if (!s.stopped) target = sameAs(s.points, s.length);
    if (target >= 0) {
      ++r.merged;
      PlannedRing& k = kept[target];
      k.merged_isovalues.push_back(loop.isovalue);
      if (s.stopped || loop.length - s.length <= k.initial_length - k.length) continue;
      // The new one changed more: it represents the pair.
      k.points = std::move(s.points);
      k.length = s.length;
      k.initial_length = loop.length;
      k.isovalue = loop.isovalue;
      k.converged = s.converged;
      k.rounds = s.rounds;
      k.pushes = s.pushes;
      k.sleeve = std::move(s.sleeve);
      kept_box[target] = boxOf(k.points);
      continue;
    }
    PlannedRing pr;
    pr.points = std::move(s.points);
    pr.length = s.length;
    pr.initial_length = loop.length;
    pr.isovalue = loop.isovalue;
    pr.merged_isovalues = {loop.isovalue};
    pr.converged = s.converged;
    pr.rounds = s.rounds;
    pr.pushes = s.pushes;
    pr.sleeve = std::move(s.sleeve);
    kept_box.push_back(boxOf(pr.points));
    kept.push_back(std::move(pr));
  }
  r.timings.add("stretching", sw.elapsedMs() - merge_ms);
  r.timings.add("merging", merge_ms);
  // The paper's top candidates first: largest change from the initial state.
  std::sort(kept.begin(), kept.end(), [](const PlannedRing& a, const PlannedRing& b) {
    return a.initial_length - a.length > b.initial_length - b.length;
  });

  sw.reset();
  const CagingAnalyzer analyzer(mesh, r.field.values, o.caging);
  const std::vector<Vec3> vn = mesh.vertexNormals();
  for (PlannedRing& ring : kept) {
    std::sort(ring.merged_isovalues.begin(), ring.merged_isovalues.end());
    ring.caging = analyzer.analyze(ring.sleeve, ring.points);
    ring.certificate = certify(mesh, ring.points);
    ring.normals.clear();
    for (const SurfacePoint& q : ring.points) {
      const Vec3 n = q.onVertex() ? vn[q.vertex] : Vec3((1 - q.t) * vn[q.a] + q.t * vn[q.b]);
      ring.normals.push_back(-n.normalized());
    }
    if (!ring.converged) ++r.unconverged;
    // Provisional classification: non-separating counts as linked until
    // the linking-number test replaces it.
    if (!ring.caging.simple) {
      ring.cage = CageKind::None;
      ring.cage_reason = "not simple: crosses a face twice, sides not computed";
    } else if (!ring.caging.separating) {
      ring.cage = CageKind::Linked;
    } else if (ring.caging.escape_margin > 0) {
      ring.cage = CageKind::Waist;
    } else {
      ring.cage = CageKind::None;
      ring.cage_reason = "separating with no escape margin";
    }
  }
  for (size_t i = 0; i < kept.size(); ++i) kept[i].rank = static_cast<int>(i);
  r.rings = std::move(kept);
  r.timings.add("caging", sw.elapsedMs());
  return r;
}

}  // namespace ropecage::rings
