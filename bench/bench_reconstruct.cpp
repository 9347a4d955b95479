// Google Benchmark of the reconstruction stage (issue 4): every Poisson
// back-end side by side on the same clouds — three simulated QVGA depth
// views (~30k points with the table; Kinect axial noise) of a sphere, a
// bottle and a mug with a handle — from the raw views to the repaired,
// validated mesh. Counters: points in, final faces, genus, Chamfer distance
// to the ground truth in % of its bounding-box diagonal (the quality bar is
// 1 %), whether the alpha wrap was needed, and the per-step times.
// Run:
//   build/bench/bench_reconstruct --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <map>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/reconstruct/surface.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/testing/scenes.hpp"

using namespace ropecage;

namespace {

/// The same sensors as the tests (test::qvgaSensors).
sensing::TabletopViews sensors() { return test::qvgaSensors(); }

struct Scene {
  core::TriangleSoup truth;
  std::vector<sensing::View> views;
  int points = 0;
};

const Scene& scene(const std::string& object) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(object);
  if (it != cache.end()) return it->second;
  Scene s;
  s.truth = core::shapes::testObject(object);
  s.views = sensing::simulateTabletop(s.truth, sensors());
  for (const auto& v : s.views) s.points += v.finitePoints();
  return cache.emplace(object, std::move(s)).first->second;
}

void report(benchmark::State& state, const Scene& s, const reconstruct::ReconstructionResult& r,
            const std::map<std::string, double>& step) {
  state.counters["points"] = s.points;
  state.counters["object_pts"] = static_cast<double>(r.cloud.points.size());
  state.counters["ok"] = r.ok;
  if (!r.ok) {
    state.SetLabel(r.error);
    return;
  }
  state.counters["faces"] = r.quality.faces;
  state.counters["genus"] = r.quality.genus;
  state.counters["wrapped"] = r.quality.wrapped;
  const double diag = core::boundingBox(s.truth.points).diagonal();
  state.counters["chamfer_pct"] = 100.0 * reconstruct::chamferDistance(r.mesh, s.truth, 20000) / diag;
  for (const auto& [k, v] : step) state.counters[k + "_ms"] = v / static_cast<double>(state.iterations());
}

/// The whole stage: views → repaired mesh.
void stage(benchmark::State& state, const std::string& backend, const std::string& object, int depth, double leaf,
           const std::string& wrap) {
  const Scene& s = scene(object);
  reconstruct::ReconstructOptions o;
  o.backend = backend;
  if (depth > 0) o.backend_options["depth"] = depth;
  if (leaf >= 0) o.cloud.voxel_leaf = leaf;
  o.wrap.mode = wrap;
  reconstruct::ReconstructionResult r;
  std::map<std::string, double> step;
  for (auto _ : state) {
    r = reconstruct::reconstructFromViews(s.views, o);
    for (const auto& [k, v] : r.timings.steps) step[k] += v;
  }
  report(state, s, r, step);
}

/// The back-end alone on the processed cloud.
void poissonOnly(benchmark::State& state, const std::string& backend, const std::string& object, int depth) {
  const Scene& s = scene(object);
  const auto c = sensing::processViews(s.views, {});
  YAML::Node o;
  o["depth"] = depth;
  const auto b = reconstruct::makeReconstructor(backend, o);
  reconstruct::SurfaceResult out;
  for (auto _ : state) out = b->reconstruct(reconstruct::OrientedPoints{c.points, c.normals});
  state.counters["object_pts"] = static_cast<double>(c.points.size());
  state.counters["raw_faces"] = static_cast<double>(out.mesh.triangles.size());
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> backends{"pcl_poisson", "open3d_poisson"};
  const std::vector<std::string> objects{"sphere", "bottle", "mug"};
  // Defaults, every back-end on every object.
  for (const auto& b : backends)
    for (const auto& obj : objects)
      benchmark::RegisterBenchmark(("stage/" + b + "/" + obj).c_str(), stage, b, obj, 0, -1.0, std::string("fallback"))
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
  // The alpha wrap on its own (wrap.mode: always), pcl_poisson underneath.
  for (const auto& obj : objects)
    benchmark::RegisterBenchmark(("stage_wrap_always/" + obj).c_str(), stage, std::string("pcl_poisson"), obj, 0, -1.0,
                                 std::string("always"))
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
  // Depth and voxel-leaf sweeps on the mug (the genus-1 case).
  for (const auto& b : backends) {
    for (int depth : {5, 6, 7, 8})
      benchmark::RegisterBenchmark(("depth/" + b + "/mug/" + std::to_string(depth)).c_str(), stage, b,
                                   std::string("mug"), depth, -1.0, std::string("fallback"))
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
    for (double leaf : {0.0, 0.002, 0.004})
      benchmark::RegisterBenchmark(("leaf/" + b + "/mug/" + std::to_string(static_cast<int>(leaf * 1000)) + "mm").c_str(),
                                   stage, b, std::string("mug"), 0, leaf, std::string("fallback"))
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
    for (int depth : {6, 7, 8})
      benchmark::RegisterBenchmark(("poisson_only/" + b + "/mug/" + std::to_string(depth)).c_str(), poissonOnly, b,
                                   std::string("mug"), depth)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(3);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
