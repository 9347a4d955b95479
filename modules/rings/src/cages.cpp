// Steps 8 and 9 of planRings: what each ring cages, one ring per cage, ranks.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "parallel.hpp"
#include "planner_steps.hpp"
#include "ropecage/rings/linking.hpp"

namespace ropecage::rings::detail {

namespace {

std::string key(char kind, const std::vector<int>& v) {
  std::string k(1, kind);
  for (int x : v) k += ":" + std::to_string(x);
  return k;
}

/// The landmark sides with landmark 0 (a ground vertex) on side 0.
std::vector<int> canonicalSides(const std::vector<signed char>& sides) {
  std::vector<int> s(sides.begin(), sides.end());
  if (!s.empty() && s[0] == 1)
    for (int& x : s) x = x < 0 ? x : 1 - x;
  return s;
}

}  // namespace

std::vector<PlannedRing> buildCages(const CageInput& in, std::vector<Candidate> rings, const std::vector<int>& descents,
                                    const std::vector<char>& stable, PlanResult& result) {
  const core::SurfaceMesh& mesh = in.mesh;
  const int n = static_cast<int>(rings.size());
  const std::vector<Vec3> vn = mesh.vertexNormals();
  std::vector<PlannedRing> planned(n);
  std::vector<RingClass> classes(n);
  parallelFor(n, in.threads, [&](int i, int) {
    Candidate& c = rings[i];
    PlannedRing& pr = planned[i];
    const RingClass cls = classifyRing(mesh, in.homology, c.ring.sleeve);
    pr.homology = cls.homology;
    pr.linking = cls.linking;
    if (cls.simple && cls.separating()) {
      pr.caging = in.analyzer.analyze(c.ring.sleeve, c.ring.points);
    } else {
      pr.caging.simple = cls.simple;
      pr.caging.separating = cls.simple ? false : cls.separating();
      pr.caging.escape_margin =
          cls.simple ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
    }
    pr.certificate = certify(mesh, c.ring.points);
    pr.normals.reserve(c.ring.points.size());
    for (const SurfacePoint& q : c.ring.points) {
      const Vec3 nrm = q.onVertex() ? vn[q.vertex] : Vec3((1 - q.t) * vn[q.a] + q.t * vn[q.b]);
      pr.normals.push_back(-nrm.normalized());
    }
    pr.length = c.ring.length;
    pr.centroid = closedCentroid(c.ring.points);
    pr.initial_length = c.initial_length;
    pr.source = c.homology ? "homology" : "isocurve";
    pr.isovalue = c.isovalue;
    pr.merged_isovalues = c.merged_isovalues;
    std::sort(pr.merged_isovalues.begin(), pr.merged_isovalues.end());
    pr.converged = c.ring.converged;
    pr.stable = stable[i] != 0;
    pr.descents = descents[i];
    pr.rounds = c.ring.rounds;
    pr.pushes = c.ring.pushes;
    pr.points = std::move(c.ring.points);
    pr.sleeve = std::move(c.ring.sleeve);
    classes[i] = cls;
  });

  // Cage kind and the key of the cage each ring belongs to.
  const double min_margin = in.options.caging.min_escape_margin;
  std::vector<std::string> keys(n);
  std::vector<char> dropped(n, 0);
  for (int i = 0; i < n; ++i) {
    PlannedRing& pr = planned[i];
    const RingClass& cls = classes[i];
    if (!pr.converged) ++result.unconverged;
    if (cls.linked()) {
      pr.cage = CageKind::Linked;
      keys[i] = key('L', canonicalSign(cls.linking));
    } else if (cls.simple && cls.separating()) {
      const double m = pr.caging.escape_margin;
      if (!(m >= min_margin * pr.length)) {
        dropped[i] = 1;
        ++result.low_margin;
        continue;
      }
      pr.cage = CageKind::Waist;
      keys[i] = key('W', canonicalSides(pr.caging.landmark_sides));
    } else {
      pr.cage = CageKind::None;
      if (!cls.simple) {
        pr.cage_reason = "not simple (crosses a face twice) and not linked with the solid";
        keys[i] = key('S', {i});
      } else {
        pr.cage_reason =
            "not linked with the solid: non-separating, but its linking numbers with the solid's cycles are all 0 "
            "(it bounds a surface around the object), so a rope on it slides off";
        keys[i] = key('N', canonicalSign(cls.homology));
      }
    }
  }
  // Group: the shortest ring of each cage is the ring, the others its alternates.
  std::map<std::string, std::vector<int>> groups;
  std::vector<std::string> order;
  for (int i = 0; i < n; ++i) {
    if (dropped[i]) continue;
    auto& g = groups[keys[i]];
    if (g.empty()) order.push_back(keys[i]);
    g.push_back(i);
  }
  std::vector<PlannedRing> heads;
  for (const std::string& k : order) {
    std::vector<int>& g = groups[k];
    std::stable_sort(g.begin(), g.end(), [&](int a, int b) { return planned[a].length < planned[b].length; });
    PlannedRing head = std::move(planned[g[0]]);
    for (size_t j = 1; j < g.size(); ++j) {
      PlannedRing alt = std::move(planned[g[j]]);
      alt.rank = -1;
      head.alternates.push_back(std::move(alt));
      ++result.alternates;
    }
    heads.push_back(std::move(head));
  }
  // Rank: linked (shortest first), then waists (largest margin / length first).
  auto cls = [](const PlannedRing& r) { return r.cage == CageKind::Linked ? 0 : r.cage == CageKind::Waist ? 1 : 2; };
  std::stable_sort(heads.begin(), heads.end(), [&](const PlannedRing& a, const PlannedRing& b) {
    const int ca = cls(a), cb = cls(b);
    if (ca != cb) return ca < cb;
    if (ca == 1) {
      const double ra = a.caging.escape_margin / a.length, rb = b.caging.escape_margin / b.length;
      if (ra != rb) return ra > rb;
    }
    return a.length < b.length;
  });
  int rank = 0;
  for (PlannedRing& h : heads) h.rank = h.cage == CageKind::None ? -1 : rank++;
  return heads;
}

}  // namespace ropecage::rings::detail
