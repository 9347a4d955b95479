// rc-bench-plan — one planner run on a mesh, optionally subdivided (1 → 4
// faces per level, CGAL-free midpoint split), printing per-step times and
// the process' peak resident memory. For BENCHMARKS.md.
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
  int subdivisions = 0;
  std::string up = "z";
  app.add_option("MESH", path, "closed mesh file")->required();
  app.add_option("--subdivide", subdivisions, "midpoint subdivisions (×4 faces each)");
  app.add_option("--up", up, "x, y or z");
  CLI11_PARSE(app, argc, argv);
  try {
    core::TriangleSoup s = core::loadMesh(path).soup;
    for (int i = 0; i < subdivisions; ++i) s = core::shapes::subdivideMidpoint(s);
    core::Stopwatch sw;
    const core::SurfaceMesh m(std::move(s.points), std::move(s.triangles));
    const double build = sw.elapsedMs();
    const core::Vec3 u = up == "x" ? core::Vec3::UnitX() : up == "y" ? core::Vec3::UnitY() : core::Vec3::UnitZ();
    const auto r = rings::planRings(m, u);
    std::printf("faces %d  rings %zu (initial %d, collapsed %d, merged %d)\n", m.numFaces(), r.rings.size(),
                r.initial_rings, r.collapsed, r.merged);
    std::printf("  %-12s %10.1f ms\n", "mesh build", build);
    for (const auto& st : r.timings.steps) std::printf("  %-12s %10.1f ms\n", st.first.c_str(), st.second);
    std::printf("  %-12s %10.1f ms\n", "planner", r.timings.total());
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("peak RSS %.1f MB\n", ru.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
