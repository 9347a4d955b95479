// rc-bench-report — what rc-plan's --html and --png cost on a (subdivided,
// scaled) mesh: plans it once like rc-plan (rings and grasps), then times
// the page (report::writePage, per step) and the PNG (report::screenshot,
// headless Chromium) `--repeat` times. For BENCHMARKS.md; asserts nothing.
//   rc-bench-report datasets/meshes/elephant.off --subdivide 2 --out-dir /tmp/bench
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/direction.hpp"
#include "ropecage/plan/plan.hpp"
#include "ropecage/plan/result_json.hpp"
#include "ropecage/report/browser.hpp"
#include "ropecage/report/page.hpp"

using namespace ropecage;

int main(int argc, char** argv) {
  CLI::App app{"rc-bench-report: time the result page (--html) and its PNG (--png) on a planned mesh"};
  std::string path, up = "z", out_dir = "/tmp/rc-bench-report";
  int subdivisions = 0, repeat = 3;
  double scale = 1.0;
  app.add_option("MESH", path, "closed mesh file")->required();
  app.add_option("--up", up, "up direction (as rc-plan --up)");
  app.add_option("--subdivide", subdivisions, "midpoint subdivisions (×4 faces each)");
  app.add_option("--scale", scale, "scale the mesh by this factor before planning");
  app.add_option("--out-dir", out_dir, "where the page and PNG go");
  app.add_option("--repeat", repeat, "page + PNG runs");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    plan::PlanReport r;
    r.input_path = path;
    const core::Vec3 up_dir = core::parseDirection(up);
    r.loaded = core::loadMesh(path);
    core::TriangleSoup s = r.loaded.soup;
    for (auto& p : s.points) p *= scale;
    for (int i = 0; i < subdivisions; ++i) s = core::shapes::subdivideMidpoint(s);
    r.planned = s;
    const plan::PlanConfig config;
    core::Stopwatch plan_clock;
    plan::planReport(r, up_dir, plan::lowestHeight(s, up_dir), config);
    const auto j = plan::resultJson(r, config);
    std::printf("%s ×%d (scale %g): %zu faces, planned in %.0f ms\n", path.c_str(), 1 << (2 * subdivisions), scale,
                s.triangles.size(), plan_clock.elapsedMs());
    std::filesystem::create_directories(out_dir);
    const std::string html = out_dir + "/page.html", png = out_dir + "/page.png";
    std::vector<double> page_ms, png_ms;
    for (int k = 0; k < repeat; ++k) {
      core::Stopwatch sw;
      const auto p = report::writePage(html, j, {r.planned});
      page_ms.push_back(sw.elapsedMs());
      if (k == 0) {
        std::printf("page: %d rings, %d grasps (%d accepted), %ld of %ld triangles drawn, %.2f MB\n", p.rings, p.grasps,
                    p.grasps_accepted, p.display_triangles, p.mesh_triangles, p.html.size() / 1e6);
        for (const auto& st : p.timings.steps) std::printf("  %-10s %8.1f ms\n", st.first.c_str(), st.second);
      }
      report::BrowserOptions b;
      if (p.grasps_accepted == 0) b.width = 900;
      // CPU time of the browser's processes (those it waited for), less sensitive to other load than wall time.
      rusage before{}, after{};
      getrusage(RUSAGE_CHILDREN, &before);
      png_ms.push_back(report::screenshot(html, png, b).elapsed_ms);
      getrusage(RUSAGE_CHILDREN, &after);
      auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
      const double cpu = ms(after.ru_utime) - ms(before.ru_utime) + ms(after.ru_stime) - ms(before.ru_stime);
      std::printf("run %d: page %.0f ms + png %.0f ms = %.0f ms (browser CPU %.0f ms)\n", k + 1, page_ms.back(),
                  png_ms.back(), page_ms.back() + png_ms.back(), cpu);
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("median: page %.0f ms + png %.0f ms = %.0f ms; %s, %s\n", median(page_ms), median(png_ms),
                median(page_ms) + median(png_ms), html.c_str(), png.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rc-bench-report: %s\n", e.what());
    return 2;
  }
}
