#include "ropecage/rings/planner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>
#include <queue>

#include "parallel.hpp"
#include "planner_steps.hpp"
#include "ropecage/rings/isocurve.hpp"
#include "ropecage/rings/simplify.hpp"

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
  if (!finiteNonNegative(o.field.ground_tolerance)) throw InputError("field.ground_tolerance must be finite and >= 0");
  const auto& h = o.homology;
  if (h.classes_per_genus < 0 || h.classes_per_genus > 100)
    throw InputError("homology.classes_per_genus must be between 0 and 100");
  if (h.loops_per_class < 0 || h.loops_per_class > 100)
    throw InputError("homology.loops_per_class must be between 0 and 100");
  if (!(h.push_fraction > 0 && h.push_fraction < 0.5)) throw InputError("homology.push_fraction must be in (0, 0.5)");
  if (h.max_linking < 1 || h.max_linking > 1000) throw InputError("homology.max_linking must be between 1 and 1000");
  if (h.roots < 0 || h.roots > 10000) throw InputError("homology.roots must be between 0 and 10000");
  if (h.roots_per_genus < 0 || h.roots_per_genus > 100)
    throw InputError("homology.roots_per_genus must be between 0 and 100");
  if (!(h.root_budget >= 0 && h.root_budget <= 1e10)) throw InputError("homology.root_budget must be in [0, 1e10]");
  if (!(h.root_spacing >= 0 && h.root_spacing <= 10)) throw InputError("homology.root_spacing must be in [0, 10]");
  if (h.explore_rows < 0 || h.explore_rows > 10000) throw InputError("homology.explore_rows must be between 0 and 10000");
  if (o.coarse.above_faces < 0) throw InputError("coarse.above_faces must be >= 0");
  if (o.coarse.faces < 1000 || o.coarse.faces > 100000000)
    throw InputError("coarse.faces must be between 1000 and 100000000 (got " + std::to_string(o.coarse.faces) + ")");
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

/// The homology basis (a tree from `root`, the lowest vertex) with the planner's options.
topology::HomologyBasis homologyBasis(const SurfaceMesh& m, int root, const PlannerOptions& o) {
  topology::HomologyOptions ho;
  ho.push_fraction = o.homology.push_fraction;
  return topology::computeHomology(m, root, ho);
}

/// The linked-loop search's options for `m` (its roots are handed one by one).
topology::LoopSearchOptions loopOptions(const SurfaceMesh& m, const topology::HomologyBasis& basis,
                                        const PlannerOptions& o) {
  topology::LoopSearchOptions lo;
  lo.max_classes = o.homology.classes_per_genus * basis.genus;
  lo.per_class = o.homology.loops_per_class;
  lo.max_linking = o.homology.max_linking;
  lo.cover_radius = o.homology.root_spacing * m.bbox().diagonal();
  lo.max_roots = std::min(std::max(o.homology.roots, o.homology.roots_per_genus * basis.genus),
                          std::max(2, static_cast<int>(o.homology.root_budget / std::max(1, m.numVertices()))));
  return lo;
}

/// Initial rings from the isocurves: every loop kept, shortest first.
std::vector<detail::InitialRing> isocurveRings(const IsoLoopSet& iso, const std::vector<char>& keep) {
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
  return out;
}

/// Initial rings from the shortest loops of the linked classes, shortest
/// first; each its own branch (ids from `first_arc` on).
std::vector<detail::InitialRing> homologyRings(const SurfaceMesh& mesh, const std::vector<topology::LinkedLoop>& linked,
                                               int first_arc) {
  std::vector<detail::InitialRing> hom;
  for (const auto& l : linked) {
    detail::InitialRing r;
    r.sleeve = pushedSleeve(mesh, l.loop.vertices, true);
    if (r.sleeve.portals.size() < 3) continue;
    r.length = l.loop.length;
    r.homology = true;
    r.arc = first_arc + static_cast<int>(hom.size());
    hom.push_back(std::move(r));
  }
  std::stable_sort(hom.begin(), hom.end(),
                   [](const detail::InitialRing& a, const detail::InitialRing& b) { return a.length < b.length; });
  return hom;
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

namespace {

/// Steps 3–5 on one mesh (the planned one, or its simplification): isocurve
/// and homology rings, stretched. `field` and `critical` are per vertex of
/// `mesh`; `basis` receives its homology basis.
struct Stage {
  const SurfaceMesh& mesh;
  const std::vector<double>& field;
  const std::vector<int>& critical;  ///< split and merge critical vertices of `mesh`
  int root;                          ///< homology root vertex of `mesh`
  /// More work for the homology loops' thread once they are found (the
  /// stretching then often leaves a core idle); may be empty.
  std::function<void()> after_loops = {};
  /// A linked-loop search already given critical[0 .. roots_done) (during
  /// the flood); null: one is made here.
  topology::LinkedLoopSearch* search = nullptr;
  size_t roots_done = 0;
  /// Tests the rings as they are kept, on the homology loops' thread once it
  /// has nothing else to do (only with threads > 1); may be null.
  detail::EarlySettler* settler = nullptr;
};

std::vector<detail::Candidate> initialAndStretched(const Stage& in, const PlannerOptions& o,
                                                   const std::vector<double>& isovalues, double g_max, int threads,
                                                   const topology::HomologyBasis& basis, int* iso_rings,
                                                   int* homology_rings, detail::StepStats& st, core::Timings& t,
                                                   core::Progress* progress) {
  const double diag = in.mesh.bbox().diagonal();
  // The homology loops (thread b) and the isocurves and their rings' stretching
  // (thread a) are independent: the homology rings are stretched after every
  // isocurve ring (they see them all, as a later wave would). Thread a runs
  // its waves on one core while b works, then on all of them; with an early
  // settler, b then tests the rings a keeps (each as it is kept or replaced)
  // and a's waves take the second core only while b waits for one.
  detail::EarlySettler* const settler = threads > 1 ? in.settler : nullptr;  // it runs on b
  std::vector<topology::LinkedLoop> linked;
  double homology_ms = 0;
  auto loops = [&] {
    core::Stopwatch sw;
    if (o.homology.enabled) {
      std::unique_ptr<topology::LinkedLoopSearch> own;
      topology::LinkedLoopSearch* search = in.search;
      size_t k = in.roots_done;
      if (!search) {
        own = std::make_unique<topology::LinkedLoopSearch>(in.mesh, basis, loopOptions(in.mesh, basis, o));
        search = own.get();
        k = 0;
      }
      for (; k < in.critical.size() && !search->done(); ++k) search->addRoot(in.critical[k]);
      linked = search->result();
    }
    homology_ms = sw.elapsedMs();
    if (in.after_loops) in.after_loops();
    if (settler) settler->work();  // until the isocurve rings are stretched
  };
  detail::Background b(threads > 1 ? std::function<void()>(loops) : std::function<void()>());
  struct StopSettler {  // before b joins, whatever happens here
    detail::EarlySettler* s;
    ~StopSettler() {
      if (s) s->stop();
    }
  } stop_settler{settler};

  core::Stopwatch sw;
  const IsoLoopSet iso = extractIsoLoopSet(in.mesh, in.field, isovalues);
  const std::vector<char> keep = loopsToStretch(iso, o.isovalues, g_max);
  const std::vector<detail::InitialRing> iso_initial = isocurveRings(iso, keep);
  *iso_rings = static_cast<int>(iso_initial.size());
  t.add("isocurves", sw.elapsedMs());

  sw.reset();
  std::unique_ptr<core::Progress> stretch_progress;
  if (progress) {
    const int most = iso_initial.size() + o.homology.classes_per_genus * basis.genus * o.homology.loops_per_class;
    stretch_progress = std::make_unique<core::Progress>("rings: stretching", static_cast<double>(most));
  }
  const double merge_before = st.merge_ms;
  detail::Stretcher stretcher(in.mesh, o, diag, threads, st, &basis);
  if (settler) stretcher.onKept([&](int k, const detail::Candidate& c) { settler->offer(k, c.ring); });
  // One core while b searches the loops or tests the rings kept so far.
  stretcher.run(iso_initial, threads, stretch_progress.get(),
                [&] { return b.done() || (settler && settler->idle()); });
  double stretch_ms = sw.elapsedMs();
  if (settler) settler->stop();  // before b joins

  if (threads > 1)
    b.join();  // rethrows b's error
  else
    loops();
  sw.reset();
  const std::vector<detail::InitialRing> hom_initial = homologyRings(in.mesh, linked, iso.arcs);
  *homology_rings = static_cast<int>(hom_initial.size());
  t.add("homology", homology_ms + sw.elapsedMs());

  sw.reset();
  stretcher.run(hom_initial, threads, stretch_progress.get());
  if (stretch_progress) stretch_progress->finish();
  stretch_ms += sw.elapsedMs();
  t.add("stretching", stretch_ms - (st.merge_ms - merge_before));
  return stretcher.take();
}

/// The rings found on the simplification, carried to the fine mesh: each
/// coarse ring's left chain lifted through the collapse regions, pushed off
/// its vertices and stretched on the fine mesh (a few rounds: it starts
/// within about a coarse edge of where it ends).
std::vector<detail::Candidate> refine(const SurfaceMesh& fine, const SimplifiedMesh& s,
                                      std::vector<detail::Candidate> coarse, const PlannerOptions& o, int threads,
                                      detail::StepStats& st) {
  const double diag = fine.bbox().diagonal();
  const int n = static_cast<int>(coarse.size());
  std::vector<StretchResult> res(n);
  std::vector<char> ok(n, 0);
  detail::parallelFor(n, threads, [&](int i, int) {
    const std::vector<int> walk = liftWalk(fine, s, leftChain(s.mesh, coarse[i].ring.sleeve));
    const Sleeve sleeve = pushedSleeve(fine, walk, true);
    if (sleeve.portals.size() < 3) return;
    res[i] = stretchRing(fine, sleeve, diag, o.stretch);
    ok[i] = 1;
  });
  const detail::RingMatcher matcher(o.merge_tolerance * diag);
  std::vector<detail::Candidate> out;
  core::Stopwatch msw;
  for (int i = 0; i < n; ++i) {
    if (!ok[i] || res[i].collapsed) {
      ++st.collapsed;
      continue;
    }
    detail::Candidate c = std::move(coarse[i]);
    c.ring = std::move(res[i]);
    c.box = detail::RingMatcher::boxOf(c.ring.points);
    const int k = matcher.find(c.ring.points, c.ring.length, out, out.size());
    if (k >= 0) {
      ++st.merged;
      detail::Candidate& t = out[k];
      t.merged_isovalues.insert(t.merged_isovalues.end(), c.merged_isovalues.begin(), c.merged_isovalues.end());
      if (c.ring.length < t.ring.length) {
        std::swap(t.ring, c.ring);
        t.box = c.box;
      }
      continue;
    }
    out.push_back(std::move(c));
  }
  st.merge_ms += msw.elapsedMs();
  return out;
}

std::vector<int> splitsAndMerges(const topology::FloodResult& flood) {
  std::vector<int> v;
  for (const auto& c : flood.points)
    if (c.kind == topology::CriticalKind::Split || c.kind == topology::CriticalKind::Merge) v.push_back(c.vertex);
  return v;
}

}  // namespace

namespace {

/// The coarse field carried to the fine mesh: exact at the coarse vertices
/// (fine vertices themselves) and at the ground, elsewhere extended along
/// fine edges (multi-source Dijkstra) — within about a coarse edge of the
/// field a fine computation would give.
std::vector<double> liftField(const SurfaceMesh& fine, const SimplifiedMesh& s, const std::vector<double>& coarse,
                              const std::vector<int>& ground) {
  const int nv = fine.numVertices();
  std::vector<double> d(nv, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  for (int c = 0; c < s.mesh.numVertices(); ++c) d[s.fine_of[c]] = coarse[c];
  for (int g : ground) d[g] = 0;
  for (int v = 0; v < nv; ++v)
    if (std::isfinite(d[v])) heap.emplace(d[v], v);
  while (!heap.empty()) {
    const auto [dv, u] = heap.top();
    heap.pop();
    if (dv > d[u]) continue;
    const int h0 = fine.vertexHalfedge(u);
    int h = h0;
    do {
      const int w = fine.head(h);
      const double nd = dv + (fine.position(w) - fine.position(u)).norm();
      if (nd < d[w]) {
        d[w] = nd;
        heap.emplace(nd, w);
      }
      h = fine.rotateCCW(h);
    } while (h != h0);
  }
  return d;
}

}  // namespace

/// What thread b does beside the field (planRings without simplification).
struct BesideTheField {
  std::unique_ptr<topology::LinkedLoopSearch> search;  ///< on the basis given; null when homology is disabled
  size_t roots = 0;                                    ///< splits and merges handed to `search`
  double basis_ms = 0, search_ms = 0;
  topology::FloodResult flood;
  bool flooded = false;  ///< false: the stream was not a solver's order, flood the whole field again
};

/// The homology basis (a tree from the lowest vertex) into `basis`, which the
/// loop search keeps referring to, then the flood of the
/// vertices as the field's solver settles them (`settled`). While the solver
/// is well short of the end, a wait for its next vertex is spent on the loop
/// search's tree of the next split or merge instead: the same roots in the
/// same order as afterwards, so the loops do not depend on the timing.
void floodBesideTheField(const SurfaceMesh& mesh, const Vec3& up_unit, int root, const PlannerOptions& o,
                         const detail::SettledQueue& settled, topology::HomologyBasis& basis, BesideTheField& out) {
  core::Stopwatch w;
  basis = homologyBasis(mesh, root, o);
  if (o.homology.enabled)
    out.search = std::make_unique<topology::LinkedLoopSearch>(mesh, basis, loopOptions(mesh, basis, o));
  out.basis_ms = w.elapsedMs();
  const int nv = mesh.numVertices();
  topology::Flooder flooder(mesh, topology::groundVertices(mesh, up_unit, o.field.ground_tolerance));
  size_t examined = 0;  // flood points looked at for roots
  auto treeWhileWaiting = [&] {
    if (!out.search || out.search->done() || settled.available() >= nv - nv / 8) return false;
    const auto& pts = flooder.points();
    while (examined < pts.size()) {
      const auto& c = pts[examined++];
      if (c.kind != topology::CriticalKind::Split && c.kind != topology::CriticalKind::Merge) continue;
      ++out.roots;
      core::Stopwatch tw;
      const bool grown = out.search->addRoot(c.vertex);
      out.search_ms += tw.elapsedMs();
      if (grown) return true;
    }
    return false;
  };
  int v = 0;
  double value = 0;
  for (int i = 0; i < nv; ++i) {
    while (!settled.ready(i) && treeWhileWaiting()) {
    }
    if (!settled.get(i, &v, &value)) break;
    if (!flooder.accepts(v)) break;  // out of range or a repeat: not a solver's order
    flooder.add(v, value);
  }
  if (flooder.added() == nv && flooder.ordered()) {
    out.flood = flooder.finish();
    out.flooded = true;
  }
}

void startPlannerThreads(int threads) {
  if (threads < 0 || threads > 256) return;  // planRings rejects it
  detail::startThreads(detail::resolveThreads(threads));
}

PlanResult planRings(const SurfaceMesh& mesh, const Vec3& up, const PlannerOptions& o) {
  validateOptions(o);
  const core::Stopwatch wall;
  PlanResult r;
  const double diag = mesh.bbox().diagonal();
  const int threads = detail::resolveThreads(o.threads);
  r.threads = threads;
  std::unique_ptr<core::Progress> progress;
  if (o.progress_faces > 0 && mesh.numFaces() >= o.progress_faces)
    progress = std::make_unique<core::Progress>("rings (" + std::to_string(mesh.numFaces()) + " faces)", 6.0, 0.0);
  int steps_done = 0;
  auto step = [&](const char* name) {  // field, flooding, stretching, homology / refining, stability, caging
    if (progress) progress->update(std::min(steps_done++, 5), name);
  };
  const Vec3 up_unit = up.normalized();
  const bool coarse = o.coarse.above_faces > 0 && mesh.numFaces() >= o.coarse.above_faces &&
                      o.coarse.faces < mesh.numFaces();
  detail::StepStats st;
  std::vector<detail::Candidate> rings;
  std::unique_ptr<CagingAnalyzer> analyzer;
  std::unique_ptr<detail::EarlySettler> settler;
  core::Stopwatch sw;
  if (coarse) {
    // Steps 1–6 on a simplification (its vertices are fine vertices; the
    // ground is kept), then every ring carried back and finished here.
    step("simplifying");
    const std::vector<int> ground = topology::groundVertices(mesh, up_unit, o.field.ground_tolerance, nullptr);
    std::vector<char> is_ground(mesh.numVertices(), 0);
    for (int g : ground) is_ground[g] = 1;
    SimplifyOptions so;
    so.target_faces = o.coarse.faces;
    so.keep = &is_ground;
    const SimplifiedMesh s = simplifyMesh(mesh, so);
    r.coarse_faces = s.mesh.numFaces();
    r.timings.add("simplify", sw.elapsedMs());

    sw.reset();
    step("field and homology basis");
    if (!(up.norm() > 0) || !up.allFinite()) throw InputError("up direction must be a finite non-zero vector");
    const int root = lowestVertex(s.mesh, up_unit);
    topology::FieldResult fc;
    topology::HomologyBasis coarse_basis;
    double basis_ms = 0;
    detail::concurrently(
        threads,
        [&] {
          fc.method = o.field.method;
          for (int c = 0; c < s.mesh.numVertices(); ++c)
            if (is_ground[s.fine_of[c]]) fc.sources.push_back(c);
          fc.values = topology::makeFieldSolver(o.field)->distances(s.mesh, fc.sources, &fc.graph_nodes);
          for (double v : fc.values) {
            if (!std::isfinite(v)) throw InputError("field: a vertex is unreachable from the ground (disconnected mesh)");
            fc.max_value = std::max(fc.max_value, v);
          }
        },
        [&] {
          core::Stopwatch w;
          coarse_basis = homologyBasis(s.mesh, root, o);
          basis_ms = w.elapsedMs();
        });
    r.field = fc;
    r.field.sources = ground;
    topology::groundVertices(mesh, up_unit, o.field.ground_tolerance, &r.field.ground_height);
    r.field.values = liftField(mesh, s, fc.values, ground);
    r.field.max_value = *std::max_element(r.field.values.begin(), r.field.values.end());
    r.timings.add("field", sw.elapsedMs());

    sw.reset();
    step("flooding");
    topology::FloodResult flood = topology::floodCriticalPoints(s.mesh, fc.values, fc.sources);
    std::vector<double> crit;
    for (const auto& c : flood.points) crit.push_back(c.value);
    r.isovalues = ringIsovalues(o.isovalues, fc.max_value, crit, o.missed_branches);
    const std::vector<int> critical = splitsAndMerges(flood);
    r.flood = flood;
    for (auto& c : r.flood.points) {
      c.vertex = s.fine_of[c.vertex];
      c.face = -1;
    }
    r.timings.add("flooding", sw.elapsedMs());

    step("stretching on the simplification");
    core::Timings inner;
    rings = initialAndStretched({s.mesh, fc.values, critical, root}, o, r.isovalues, fc.max_value, threads,
                                coarse_basis, &r.initial_rings, &r.homology_rings, st, inner, progress.get());
    for (const auto& [name, ms] : inner.steps) r.timings.add(name, name == "homology" ? ms + basis_ms : ms);
    sw.reset();
    std::vector<int> descents;
    std::vector<char> stable;
    rings = detail::settleAll(s.mesh, std::move(rings), o, s.mesh.bbox().diagonal(), threads, st, &descents, &stable);
    step("refining on the full mesh");
    rings = refine(mesh, s, std::move(rings), o, threads, st);
    r.timings.add("refine", sw.elapsedMs());
    sw.reset();
    r.homology = homologyBasis(mesh, lowestVertex(mesh, up_unit), o);
    r.timings.add("homology", sw.elapsedMs());
  } else {
    // The field (thread a) and the homology basis (thread b, a tree from the
    // lowest vertex) do not depend on each other; b then floods the vertices
    // as a's solver settles them (the flood's order is the solver's).
    step("field, flooding and homology basis");
    const int root = lowestVertex(mesh, up_unit);
    double field_ms = 0, flood_end_ms = 0;
    detail::SettledQueue settled(mesh.numVertices());
    BesideTheField beside;
    const core::Stopwatch phase;
    detail::concurrently(
        threads,
        [&] {
          struct Close {
            detail::SettledQueue& q;
            ~Close() { q.close(); }
          } close{settled};
          r.field = topology::computeField(mesh, up, o.field, &settled);
          field_ms = phase.elapsedMs();
        },
        [&] {
          floodBesideTheField(mesh, up_unit, root, o, settled, r.homology, beside);
          flood_end_ms = phase.elapsedMs();
        });
    if (beside.flooded) {
      r.flood = std::move(beside.flood);
    } else {  // the solver does not tell its order, or ties came out of index order
      r.flood = topology::floodCriticalPoints(mesh, r.field.values, r.field.sources);
      flood_end_ms = phase.elapsedMs();
      beside.search.reset();  // its roots came from the partial flood: the loop search starts again
      beside.roots = 0;
      beside.search_ms = 0;
    }
    r.timings.add("field", field_ms);
    r.timings.add("flooding", std::max(0.0, flood_end_ms - field_ms));  // beyond the field, beside which it ran
    std::vector<double> crit;
    for (const auto& c : r.flood.points) crit.push_back(c.value);
    r.isovalues = ringIsovalues(o.isovalues, r.field.max_value, crit, o.missed_branches);
    step("isocurves, homology and stretching");
    core::Timings inner;
    // The caging analyzer's sweep needs only the field: built beside the stretching.
    analyzer = std::make_unique<CagingAnalyzer>(mesh, r.field.values, o.caging, landmarks(r.field, r.flood));
    if (threads > 1) settler = std::make_unique<detail::EarlySettler>(mesh, o, diag);
    rings = initialAndStretched({mesh, r.field.values, splitsAndMerges(r.flood), root, [&] { analyzer->prepare(); },
                                 beside.search.get(), beside.roots, settler.get()}, o,
                                r.isovalues, r.field.max_value, threads, r.homology, &r.initial_rings,
                                &r.homology_rings, st, inner, progress.get());
    for (const auto& [name, ms] : inner.steps)
      r.timings.add(name, name == "homology" ? ms + beside.basis_ms + beside.search_ms : ms);
  }

  sw.reset();
  step("stability");
  std::vector<int> descents;
  std::vector<char> stable;
  const double merge_before = st.merge_ms;
  std::vector<std::optional<StabilityResult>> early;
  if (settler) early = settler->results(rings.size());
  rings = detail::settleAll(mesh, std::move(rings), o, diag, threads, st, &descents, &stable, settler ? &early : nullptr);
  r.timings.add("stability", sw.elapsedMs() - (st.merge_ms - merge_before));
  r.timings.add("merging", st.merge_ms);
  sw.reset();
  detail::exploreLinkedClasses(mesh, r.homology, rings, descents, stable, o, diag, threads, st);
  r.timings.add("exploring", sw.elapsedMs());
  r.explored = st.explored;
  r.collapsed = st.collapsed;
  r.merged = st.merged;
  r.stopped_early = st.stopped_early;
  r.unstable = st.unstable;
  r.descended = st.descended;

  sw.reset();
  step("caging");
  if (!analyzer) analyzer = std::make_unique<CagingAnalyzer>(mesh, r.field.values, o.caging, landmarks(r.field, r.flood));
  r.rings = detail::buildCages({mesh, r.homology, *analyzer, o, threads}, std::move(rings), descents, stable, r);
  r.timings.add("caging", sw.elapsedMs());
  if (progress) progress->finish();
  r.wall_ms = wall.elapsedMs();
  return r;
}

}  // namespace ropecage::rings
