// rc-bench-classes — is each linked ring the shortest of its class? An
// independent reference beside the planner's own starts: the shortest loops
// of every linked class through many roots (shortest-path trees of every
// vertex, or of every k-th on large meshes; Erickson–Whittlesey's loops
// through each non-tree edge), the shortest few of each class stretched and
// stability-tested with the same operators. Prints per class the planner's
// shortest ring (ring or alternate) against the reference, and the gap.
// For BENCHMARKS.md; the planner's tests hold the 0.1 % bound on small meshes.
#include <algorithm>
#include <cstdio>
#include <map>

#include <CLI/CLI.hpp>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/rings/planner.hpp"
#include "ropecage/rings/stability.hpp"
#include "ropecage/topology/homology.hpp"

using namespace ropecage;

int main(int argc, char** argv) {
  CLI::App app{"rc-bench-classes: the planner's linked rings against the shortest stretched loops of every class"};
  std::string path, up = "z";
  int roots = 4000, per_class = 3, subdivisions = 0, coarse_above = -1, coarse_faces = -1, explore_rows = -1;
  app.add_option("MESH", path, "closed mesh file")->required();
  app.add_option("--up", up, "x, y, z, -x, -y or -z");
  app.add_option("--roots", roots, "reference: trees from at most this many vertices, evenly spread (0 = all)");
  app.add_option("--per-class", per_class, "reference: loops stretched per class");
  app.add_option("--subdivide", subdivisions, "midpoint subdivisions (×4 faces each)");
  app.add_option("--coarse-above", coarse_above, "planner: coarse.above_faces (0 = never simplify)");
  app.add_option("--coarse-faces", coarse_faces, "planner: coarse.faces");
  app.add_option("--explore-rows", explore_rows, "planner: homology.explore_rows (0 = off)");
  CLI11_PARSE(app, argc, argv);
  try {
    core::TriangleSoup s = core::loadMesh(path).soup;
    for (int i = 0; i < subdivisions; ++i) s = core::shapes::subdivideMidpoint(s);
    const core::SurfaceMesh m(std::move(s.points), std::move(s.triangles));
    const char axis = up.back();
    core::Vec3 u = axis == 'x' ? core::Vec3::UnitX() : axis == 'y' ? core::Vec3::UnitY() : core::Vec3::UnitZ();
    if (up.front() == '-') u = -u;
    rings::PlannerOptions o;
    if (coarse_above >= 0) o.coarse.above_faces = coarse_above;
    if (coarse_faces >= 0) o.coarse.faces = coarse_faces;
    if (explore_rows >= 0) o.homology.explore_rows = explore_rows;
    core::Stopwatch sw;
    const auto res = rings::planRings(m, u, o);
    const double plan_ms = sw.elapsedMs();
    std::map<std::vector<int>, double> planned;
    auto note = [&](const rings::PlannedRing& r) {
      if (r.cage != rings::CageKind::Linked) return;
      const auto k = rings::canonicalSign(r.linking);
      if (!planned.count(k) || r.length < planned[k]) planned[k] = r.length;
    };
    for (const auto& r : res.rings) {
      note(r);
      for (const auto& a : r.alternates) note(a);
    }
    sw.reset();
    topology::LoopSearchOptions lo;
    lo.max_classes = 1000;
    lo.per_class = per_class;
    lo.max_linking = o.homology.max_linking;
    const int nv = m.numVertices();
    const int stride = roots > 0 && roots < nv ? (nv + roots - 1) / roots : 1;
    for (int v = 0; v < nv; v += stride) lo.roots.push_back(v);
    const double diag = m.bbox().diagonal();
    std::map<std::vector<int>, double> shortest;
    int stretched = 0;
    for (const auto& l : topology::shortLinkedLoops(m, res.homology, lo)) {
      const auto st = rings::stretchRing(m, rings::pushedSleeve(m, l.loop.vertices, true), diag, o.stretch);
      if (st.collapsed) continue;
      const auto settled = rings::settleRing(m, st, diag, o.stretch, o.stability);
      if (settled.collapsed) continue;
      ++stretched;
      const auto k = rings::canonicalSign(rings::classifyRing(m, res.homology, settled.ring.sleeve).linking);
      if (!shortest.count(k) || settled.ring.length < shortest[k]) shortest[k] = settled.ring.length;
    }
    std::printf("%s: %d faces, genus %d, planned in %.0f ms (%s, %d classes shortened by displacement); reference: %zu roots, %d loops, %.0f ms\n",
                path.c_str(), m.numFaces(), m.genus(), plan_ms, res.coarse_faces > 0 ? "simplified" : "direct", res.explored,
                lo.roots.size(), stretched, sw.elapsedMs());
    std::vector<std::pair<double, std::vector<int>>> order;
    for (const auto& [k, len] : shortest) order.push_back({len, k});
    for (const auto& [k, len] : planned)
      if (!shortest.count(k)) order.push_back({len, k});
    std::sort(order.begin(), order.end());
    double worst = 0;
    for (const auto& [len, k] : order) {
      std::string lk;
      for (int x : k) lk += (lk.empty() ? "" : " ") + std::to_string(x);
      const bool p = planned.count(k) != 0, r = shortest.count(k) != 0;
      const double gap = p && r ? (planned[k] - shortest[k]) / shortest[k] : 0;
      if (p && r) worst = std::max(worst, gap);
      std::printf("  class [%s]  planned %-10s reference %-10s gap %s\n", lk.c_str(),
                  p ? std::to_string(planned[k]).c_str() : "-", r ? std::to_string(shortest[k]).c_str() : "-",
                  p && r ? (std::to_string(100 * gap) + " %").c_str() : "-");
    }
    // The greedy basis of the reference's classes (shortest first, each
    // independent of the shorter ones): the rings the planner promises shortest.
    std::vector<std::vector<int>> ref;
    for (const auto& [len, k] : order)
      if (shortest.count(k)) ref.push_back(k);
    double basis_worst = 0;
    int basis_missing = 0, basis_size = 0;
    for (int i : topology::independentVectors(ref)) {
      const auto& k = ref[i];
      ++basis_size;
      if (!planned.count(k)) ++basis_missing;
      else basis_worst = std::max(basis_worst, (planned[k] - shortest[k]) / shortest[k]);
    }
    std::printf("greedy basis (%d classes, %d missing): worst gap %.4f %%; all classes: worst gap %.4f %%\n",
                basis_size, basis_missing, 100 * basis_worst, 100 * worst);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
