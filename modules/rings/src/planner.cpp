#include "ropecage/rings/planner.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "parallel.hpp"
#include "planner_steps.hpp"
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
  auto finiteNonNegative = [](double x) { return std::isfinite(x) && x >= 0; };
  if (o.isovalues < 1) throw InputError("rings.isovalues must be >= 1 (got " + std::to_string(o.isovalues) + ")");
  if (o.isovalues > 100000)
    throw InputError("rings.isovalues must be <= 100000 (got " + std::to_string(o.isovalues) + ")");
  if (!finiteNonNegative(o.merge_tolerance)) throw InputError("rings.merge_tolerance must be finite and >= 0");
  if (o.threads < 0 || o.threads > 256)
    throw InputError("rings.threads must be between 0 and 256 (got " + std::to_string(o.threads) + ")");
  if (o.progress_faces < 0) throw InputError("rings.progress_faces must be >= 0");
  if (o.stretch.max_rounds < 0) throw InputError("stretch.max_rounds must be >= 0");
  if (o.stretch.max_rounds > 10000000) throw InputError("stretch.max_rounds must be <= 10000000");
  if (o.stretch.bisection_iterations < 1) throw InputError("stretch.bisection_iterations must be >= 1");
  if (o.stretch.bisection_iterations > 10000) throw InputError("stretch.bisection_iterations must be <= 10000");
  if (!finiteNonNegative(o.stretch.angle_tolerance) || o.stretch.angle_tolerance >= M_PI)
    throw InputError("stretch.angle_tolerance must be finite, >= 0 and < pi");
  if (!finiteNonNegative(o.stretch.collapse_length)) throw InputError("stretch.collapse_length must be finite and >= 0");
  if (o.caging.sweep_levels < 1) throw InputError("caging.sweep_levels must be >= 1");
  if (o.caging.sweep_levels > 100000) throw InputError("caging.sweep_levels must be <= 100000");
  if (!finiteNonNegative(o.caging.min_escape_margin))
    throw InputError("caging.min_escape_margin must be finite and >= 0");
  if (o.field.method == "steiner" && o.field.steiner_points < 1)
    throw InputError("field.steiner_points must be >= 1 for method 'steiner'");
  if (o.field.steiner_points > 64) throw InputError("field.steiner_points must be <= 64");
  if (!finiteNonNegative(o.field.ground_tolerance)) throw InputError("field.ground_tolerance must be finite and >= 0");
  const auto& h = o.homology;
  if (h.classes_per_genus < 0 || h.classes_per_genus > 100)
    throw InputError("homology.classes_per_genus must be between 0 and 100");
  if (h.loops_per_class < 0 || h.loops_per_class > 100)
    throw InputError("homology.loops_per_class must be between 0 and 100");
  if (!(h.push_fraction > 0 && h.push_fraction < 0.5)) throw InputError("homology.push_fraction must be in (0, 0.5)");
  if (h.max_linking < 1 || h.max_linking > 1000) throw InputError("homology.max_linking must be between 1 and 1000");
  if (h.roots < 0 || h.roots > 10000) throw InputError("homology.roots must be between 0 and 10000");
  if (!(h.root_budget >= 0 && h.root_budget <= 1e10)) throw InputError("homology.root_budget must be in [0, 1e10]");
  if (!(h.root_spacing >= 0 && h.root_spacing <= 10)) throw InputError("homology.root_spacing must be in [0, 10]");
  const auto& s = o.stability;
  if (!(s.length_tolerance >= 0 && s.length_tolerance < 1)) throw InputError("stability.length_tolerance must be in [0, 1)");
  if (s.max_descents < 0 || s.max_descents > 1000) throw InputError("stability.max_descents must be between 0 and 1000");
}

namespace {

/// The lowest vertex along `up` (ties: lowest index): the homology root.
int lowestVertex(const SurfaceMesh& m, const Vec3& up) {
  int best = 0;
  double lo = m.position(0).dot(up);
  for (int v = 1; v < m.numVertices(); ++v) {
    const double h = m.position(v).dot(up);
    if (h < lo) {
      lo = h;
      best = v;
    }
  }
  return best;
}

/// Initial rings: every isocurve loop (shortest first), then the shortest
/// loops of the linked classes (shortest first).
std::vector<detail::InitialRing> initialRings(const SurfaceMesh& mesh, const IsoLoopSet& iso,
                                              const std::vector<char>& keep,
                                              const std::vector<topology::LinkedLoop>& linked) {
  std::vector<detail::InitialRing> out;
  std::vector<int> order;
  for (int i = 0; i < static_cast<int>(iso.loops.size()); ++i)
    if (keep[i]) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return iso.loops[a].length < iso.loops[b].length; });
  for (int i : order) {
    detail::InitialRing r;
    r.sleeve = iso.loops[i].sleeve;
    r.length = iso.loops[i].length;
    r.isovalue = iso.loops[i].isovalue;
    r.arc = iso.arc[i];
    out.push_back(std::move(r));
  }
  std::vector<detail::InitialRing> hom;
  for (const auto& l : linked) {
    detail::InitialRing r;
    r.sleeve = pushedSleeve(mesh, l.loop.vertices, true);
    if (r.sleeve.portals.size() < 3) continue;
    r.length = l.loop.length;
    r.homology = true;
    hom.push_back(std::move(r));
  }
  std::stable_sort(hom.begin(), hom.end(),
                   [](const detail::InitialRing& a, const detail::InitialRing& b) { return a.length < b.length; });
  for (auto& r : hom) out.push_back(std::move(r));
  return out;
}

/// The isocurve loops to stretch: every loop of a uniform isovalue, and of
/// the isovalues added for missed branches only those on a branch no uniform
/// isovalue crosses (the shortest one per branch) — the others would start
/// on a branch that already has rings.
std::vector<char> loopsToStretch(const IsoLoopSet& iso, int k, double g_max) {
  const int n = static_cast<int>(iso.loops.size());
  auto uniform = [&](double c) {
    const double i = c / g_max * (k + 1);
    return std::abs(i - std::round(i)) < 1e-9 && std::round(i) >= 1 && std::round(i) <= k &&
           c == std::round(i) / double(k + 1) * g_max;
  };
  std::vector<char> keep(n, 0), arc_uniform(iso.arcs, 0);
  std::vector<int> best(iso.arcs, -1);
  for (int i = 0; i < n; ++i)
    if (uniform(iso.loops[i].isovalue)) {
      keep[i] = 1;
      arc_uniform[iso.arc[i]] = 1;
    }
  for (int i = 0; i < n; ++i) {
    const int a = iso.arc[i];
    if (keep[i] || arc_uniform[a]) continue;
    if (best[a] < 0 || iso.loops[i].length < iso.loops[best[a]].length) best[a] = i;
  }
  for (int a = 0; a < iso.arcs; ++a)
    if (best[a] >= 0) keep[best[a]] = 1;
  return keep;
}

/// A ground vertex first, then every critical vertex: the landmarks whose
/// sides tell separating rings apart.
std::vector<int> landmarks(const topology::FieldResult& field, const topology::FloodResult& flood) {
  std::vector<int> l{field.sources.front()};
  for (const auto& c : flood.points) l.push_back(c.vertex);
  return l;
}

}  // namespace

PlanResult planRings(const SurfaceMesh& mesh, const Vec3& up, const PlannerOptions& o) {
  validateOptions(o);
  PlanResult r;
  const double diag = mesh.bbox().diagonal();
  const int threads = detail::resolveThreads(o.threads);
  r.threads = threads;
  std::unique_ptr<core::Progress> progress;
  if (o.progress_faces > 0 && mesh.numFaces() >= o.progress_faces)
    progress = std::make_unique<core::Progress>("rings (" + std::to_string(mesh.numFaces()) + " faces)", 1.0);
  auto step = [&](const char* name) {
    if (progress) progress->update(0, name);
  };

  core::Stopwatch sw;
  step("field");
  r.field = topology::computeField(mesh, up, o.field);
  r.timings.add("field", sw.elapsedMs());

  sw.reset();
  step("flooding");
  r.flood = topology::floodCriticalPoints(mesh, r.field.values, r.field.sources);
  r.timings.add("flooding", sw.elapsedMs());

  sw.reset();
  step("isocurves");
  std::vector<double> crit;
  for (const auto& c : r.flood.points) crit.push_back(c.value);
  r.isovalues = ringIsovalues(o.isovalues, r.field.max_value, crit, o.missed_branches);
  const IsoLoopSet iso = extractIsoLoopSet(mesh, r.field.values, r.isovalues);
  const std::vector<char> keep = loopsToStretch(iso, o.isovalues, r.field.max_value);
  r.initial_rings = static_cast<int>(std::count(keep.begin(), keep.end(), 1));
  r.timings.add("isocurves", sw.elapsedMs());

  sw.reset();
  step("homology");
  topology::HomologyOptions ho;
  ho.push_fraction = o.homology.push_fraction;
  r.homology = topology::computeHomology(mesh, lowestVertex(mesh, up.normalized()), ho);
  std::vector<topology::LinkedLoop> linked;
  if (o.homology.enabled) {
    topology::LoopSearchOptions lo;
    lo.max_classes = o.homology.classes_per_genus * r.homology.genus;
    lo.per_class = o.homology.loops_per_class;
    lo.max_linking = o.homology.max_linking;
    lo.cover_radius = o.homology.root_spacing * diag;
    lo.max_roots = std::min(o.homology.roots,
                            std::max(2, static_cast<int>(o.homology.root_budget / std::max(1, mesh.numVertices()))));
    for (const auto& c : r.flood.points)
      if (c.kind == topology::CriticalKind::Split || c.kind == topology::CriticalKind::Merge) lo.roots.push_back(c.vertex);
    linked = topology::shortLinkedLoops(mesh, r.homology, lo);
  }
  const std::vector<detail::InitialRing> initial = initialRings(mesh, iso, keep, linked);
  r.homology_rings = static_cast<int>(initial.size()) - r.initial_rings;
  r.timings.add("homology", sw.elapsedMs());

  sw.reset();
  detail::StepStats st;
  std::unique_ptr<core::Progress> stretch_progress;
  if (progress)
    stretch_progress = std::make_unique<core::Progress>("rings: stretching", static_cast<double>(initial.size()));
  std::vector<detail::Candidate> rings =
      detail::stretchAll(mesh, initial, o, diag, threads, st, stretch_progress.get());
  if (stretch_progress) stretch_progress->finish();
  const double stretch_ms = sw.elapsedMs();

  sw.reset();
  step("stability");
  std::vector<int> descents;
  std::vector<char> stable;
  const double merge_before = st.merge_ms;
  rings = detail::settleAll(mesh, std::move(rings), o, diag, threads, st, &descents, &stable);
  const double stability_ms = sw.elapsedMs() - (st.merge_ms - merge_before);
  r.timings.add("stretching", stretch_ms - merge_before);
  r.timings.add("merging", st.merge_ms);
  r.timings.add("stability", stability_ms);
  r.collapsed = st.collapsed;
  r.merged = st.merged;
  r.stopped_early = st.stopped_early;
  r.unstable = st.unstable;
  r.descended = st.descended;

  sw.reset();
  step("caging");
  const CagingAnalyzer analyzer(mesh, r.field.values, o.caging, landmarks(r.field, r.flood));
  r.rings = detail::buildCages({mesh, r.homology, analyzer, o, threads}, std::move(rings), descents, stable, r);
  r.timings.add("caging", sw.elapsedMs());
  if (progress) progress->finish();
  return r;
}

}  // namespace ropecage::rings
