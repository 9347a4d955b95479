// Step 7b of planRings: the shortest ring of each class of the greedy basis
// of linked classes, looked for beyond the stability test's reach
// (planner_steps.hpp).
#include <algorithm>
#include <map>

#include "parallel.hpp"
#include "planner_steps.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/topology/homology.hpp"

namespace ropecage::rings::detail {

namespace {

constexpr int kMaxSteps = 4;  // replacements per class
// A side stops once its displaced copies come back this much longer: they
// have left the class's band of near-shortest rings for another part of the
// surface (a longer ring round the same handle).
constexpr double kLonger = 1.1;

/// Rows that keep a displacement within half the ring's length: its length
/// over twice the mean length of the edges it crosses.
int rowCap(const core::SurfaceMesh& m, const StretchResult& ring, int max_rows) {
  double sum = 0;
  for (int h : ring.sleeve.portals) sum += (m.position(m.head(h)) - m.position(m.tail(h))).norm();
  const double mean = ring.sleeve.portals.empty() ? 0 : sum / ring.sleeve.portals.size();
  if (!(mean > 0)) return 0;
  return static_cast<int>(std::min<double>(max_rows, 0.5 * ring.length / mean));
}

struct Found {
  StabilityResult best;  // the shortest stable ring found (best.ring), when `improved`
  bool improved = false;
};

Found explore(const core::SurfaceMesh& m, const StretchResult& start, const PlannerOptions& o, double diag) {
  Found f;
  StretchResult cur = start;
  for (int step = 0; step < kMaxSteps; ++step) {
    const int cap = rowCap(m, cur, o.homology.explore_rows);
    StretchResult shortest;
    bool have = false;
    for (int side = 0; side < 2; ++side) {
      for (int rows = 2; rows <= cap; rows *= 2) {
        const Sleeve s = displacedSleeve(m, cur.sleeve, side == 0, rows);
        if (s.portals.size() < 3) break;
        StretchResult r = stretchRing(m, s, diag, o.stretch);
        if (r.collapsed || !r.converged || r.length > kLonger * cur.length) break;
        if (r.length < cur.length * (1 - o.stability.length_tolerance) && (!have || r.length < shortest.length)) {
          shortest = std::move(r);
          have = true;
        }
      }
    }
    if (!have) break;
    StabilityResult settled = settleRing(m, shortest, diag, o.stretch, o.stability);
    if (settled.collapsed || !settled.stable) break;  // a flat band: not a ring to output
    cur = settled.ring;
    f.best = std::move(settled);
    f.improved = true;
  }
  return f;
}

}  // namespace

void exploreLinkedClasses(const core::SurfaceMesh& mesh, const topology::HomologyBasis& homology,
                          std::vector<Candidate>& rings, std::vector<int>& descents, std::vector<char>& stable,
                          const PlannerOptions& o, double diag, int threads, StepStats& st) {
  if (o.homology.explore_rows < 2 || homology.genus == 0) return;
  const int n = static_cast<int>(rings.size());
  // The shortest stable, simple, linked ring of each class (first of equals).
  std::vector<RingClass> cls(n);
  parallelFor(n, threads, [&](int i, int) {
    if (stable[i] && rings[i].ring.converged) cls[i] = classifyRing(mesh, homology, rings[i].ring.sleeve);
  });
  std::map<std::vector<int>, int> head;
  for (int i = 0; i < n; ++i) {
    if (!stable[i] || !rings[i].ring.converged || !cls[i].simple || !cls[i].linked()) continue;
    auto [it, fresh] = head.emplace(canonicalSign(cls[i].linking), i);
    if (!fresh && rings[i].ring.length < rings[it->second].ring.length) it->second = i;
  }
  // Only the classes of the greedy basis (shortest first, each independent of
  // the shorter ones): the g rings the method promises shortest; longer
  // classes (sums of those) are left as found.
  std::vector<int> byLength;
  for (const auto& kv : head) byLength.push_back(kv.second);
  std::stable_sort(byLength.begin(), byLength.end(),
                   [&](int a, int b) { return rings[a].ring.length < rings[b].ring.length; });
  std::vector<std::vector<int>> linking;
  for (int i : byLength) linking.push_back(cls[i].linking);
  std::vector<int> heads;
  for (int k : topology::independentVectors(linking)) heads.push_back(byLength[k]);
  std::sort(heads.begin(), heads.end());
  std::vector<Found> found(heads.size());
  parallelFor(static_cast<int>(heads.size()), threads, [&](int k, int) {
    found[k] = explore(mesh, rings[heads[k]].ring, o, diag);
    // A displacement is a homotopy: the class cannot change. Checked, as a
    // strip that folds over itself on the way could break that.
    if (found[k].improved && canonicalSign(classifyRing(mesh, homology, found[k].best.ring.sleeve).linking) !=
                                 canonicalSign(cls[heads[k]].linking))
      found[k].improved = false;
  });
  for (size_t k = 0; k < heads.size(); ++k) {
    if (!found[k].improved) continue;
    Candidate c;  // where it came from: the class's ring it was displaced from
    c.initial_length = rings[heads[k]].initial_length;
    c.isovalue = rings[heads[k]].isovalue;
    c.homology = rings[heads[k]].homology;
    c.ring = std::move(found[k].best.ring);
    c.box = RingMatcher::boxOf(c.ring.points);
    rings.push_back(std::move(c));
    descents.push_back(found[k].best.descents);
    stable.push_back(1);
    ++st.explored;
  }
}

}  // namespace ropecage::rings::detail
