// rc-bench-plan — one planner run on a mesh, optionally subdivided (1 → 4
// faces per level, CGAL-free midpoint split), printing per-step times, what
// became of the rings and the process' peak resident memory. For BENCHMARKS.md.
#include <sys/resource.h>

#include <cstdio>

#include <CLI/CLI.hpp>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/planner.hpp"

using namespace ropecage;

int main(int argc, char** argv) {
  CLI::App app{"rc-bench-plan: time the ring planner on a (subdivided) mesh and report peak memory"};
  std::string path;
  int subdivisions = 0, threads = 0;
  std::string up = "z";
  bool verbose = false;
  std::string shape, save;
  int cells = 0;
  auto* mesh_opt = app.add_option("MESH", path, "closed mesh file");
  app.add_option("--shape", shape, "an analytic shape instead: pretzel1..pretzel9 (with --cells), plate, vase")
      ->excludes(mesh_opt);
  app.add_option("--cells", cells, "grid cells per axis for --shape pretzelN (default 16·N + 32)");
  app.add_option("--save", save, "write the (subdivided) mesh to this .off/.ply file and stop");
  app.add_option("--subdivide", subdivisions, "midpoint subdivisions (×4 faces each)");
  app.add_option("--up", up, "x, y, z, -x, -y or -z");
  app.add_option("--threads", threads, "planner threads (0 = hardware)");
  app.add_flag("--rings", verbose, "list the rings");
  bool no_sweep = false, no_merge = false, no_stability = false, no_homology = false;
  app.add_flag("--no-early-sweep", no_sweep, "rings.early_sweep: false");
  app.add_flag("--no-early-merge", no_merge, "rings.early_merge: false");
  app.add_flag("--no-stability", no_stability, "stability.enabled: false");
  app.add_flag("--no-homology-rings", no_homology, "homology.enabled: false");
  int coarse_above = -1, coarse_faces = -1;
  app.add_option("--coarse-above", coarse_above, "coarse.above_faces (0 = never simplify)");
  app.add_option("--coarse-faces", coarse_faces, "coarse.faces");
  CLI11_PARSE(app, argc, argv);
  try {
    core::Stopwatch total;
    core::TriangleSoup s;
    if (shape.rfind("pretzel", 0) == 0 && shape.size() > 7) {
      const int holes = std::stoi(shape.substr(7));
      s = core::shapes::pretzel(holes, cells > 0 ? cells : 16 * holes + 32);
    } else if (shape == "plate") {
      s = core::shapes::plateWithHole(1.0, 0.2, 0.4, 64, 6, 3);
    } else if (shape == "vase") {
      s = core::shapes::vase(96, 64);
    } else if (!shape.empty()) {
      throw core::InputError("unknown --shape '" + shape + "'");
    } else if (path.empty()) {
      throw core::InputError("give a MESH or --shape");
    } else {
      s = core::loadMesh(path).soup;
    }
    const double load = total.elapsedMs();
    for (int i = 0; i < subdivisions; ++i) s = core::shapes::subdivideMidpoint(s);
    if (!save.empty()) {
      core::saveMesh(save, s);
      std::printf("wrote %s: %zu vertices, %zu faces\n", save.c_str(), s.points.size(), s.triangles.size());
      return 0;
    }
    core::Stopwatch sw;
    const core::SurfaceMesh m(std::move(s.points), std::move(s.triangles));
    const double build = sw.elapsedMs();
    core::Vec3 u = core::Vec3::UnitZ();
    const char axis = up.back();
    u = axis == 'x' ? core::Vec3::UnitX() : axis == 'y' ? core::Vec3::UnitY() : core::Vec3::UnitZ();
    if (up.front() == '-') u = -u;
    rings::PlannerOptions o;
    o.threads = threads;
    o.early_sweep = !no_sweep;
    o.early_merge = !no_merge;
    o.stability.enabled = !no_stability;
    o.homology.enabled = !no_homology;
    if (coarse_above >= 0) o.coarse.above_faces = coarse_above;
    if (coarse_faces >= 0) o.coarse.faces = coarse_faces;
    const auto r = rings::planRings(m, u, o);
    int linked = 0, waists = 0, none = 0, alternates = 0;
    for (const auto& ring : r.rings) {
      linked += ring.cage == rings::CageKind::Linked;
      waists += ring.cage == rings::CageKind::Waist;
      none += ring.cage == rings::CageKind::None;
      alternates += static_cast<int>(ring.alternates.size());
    }
    std::printf("faces %d  genus %d  threads %d\n", m.numFaces(), m.genus(), r.threads);
    std::printf("rings %zu: %d linked, %d waists, %d none (+%d alternates)\n", r.rings.size(), linked, waists, none,
                alternates);
    std::printf("initial %d isocurve + %d homology: collapsed %d, merged %d (%d stopped early), unstable %d, "
                "descended %d, low margin %d, unconverged %d\n",
                r.initial_rings, r.homology_rings, r.collapsed, r.merged, r.stopped_early, r.unstable, r.descended,
                r.low_margin, r.unconverged);
    std::printf("  %-12s %10.1f ms\n", "load", load);
    std::printf("  %-12s %10.1f ms\n", "mesh build", build);
    for (const auto& st : r.timings.steps) std::printf("  %-12s %10.1f ms\n", st.first.c_str(), st.second);
    std::printf("  %-12s %10.1f ms\n", "planner", r.timings.total());
    if (verbose)
      for (size_t i = 0; i < r.rings.size(); ++i) {
        const auto& ring = r.rings[i];
        std::string lk;
        for (int x : ring.linking) lk += std::to_string(x) + " ";
        std::printf("  ring %2zu rank %2d %-6s len %.6f margin %.4f alt %zu %s stable %d desc %d res %.1e lk [%s] %s\n", i,
                    ring.rank, rings::toString(ring.cage).c_str(), ring.length, ring.caging.escape_margin,
                    ring.alternates.size(), ring.source.c_str(), ring.stable, ring.descents,
                    ring.certificate.residual(), lk.c_str(), ring.cage_reason.substr(0, 40).c_str());
      }
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("peak RSS %.1f MB\n", ru.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
