// Google Benchmark of the ring planner (paper: 62 s for all rings of a
// 5k-face model, i7-4700MQ). Single-threaded. Run:
//   build/bench/bench_rings --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <map>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/planner.hpp"

using namespace ropecage;

namespace {

const core::SurfaceMesh& meshFor(const std::string& name, int subdivisions) {
  static std::map<std::pair<std::string, int>, core::SurfaceMesh> cache;
  auto key = std::make_pair(name, subdivisions);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  core::TriangleSoup s = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/" + name + ".off").soup;
  for (int i = 0; i < subdivisions; ++i) s = core::shapes::subdivideMidpoint(s);
  return cache.emplace(key, core::SurfaceMesh(s.points, s.triangles)).first->second;
}

void planAll(benchmark::State& state, const std::string& name, int subdivisions) {
  const auto& m = meshFor(name, subdivisions);
  rings::PlanResult r;
  std::map<std::string, double> step;
  for (auto _ : state) {
    r = rings::planRings(m, core::Vec3::UnitZ());
    for (const auto& s : r.timings.steps) step[s.first] += s.second;
  }
  state.counters["faces"] = m.numFaces();
  state.counters["rings"] = r.rings.size();
  state.counters["initial"] = r.initial_rings;
  for (const auto& [k, v] : step) state.counters[k + "_ms"] = v / state.iterations();
}

void field(benchmark::State& state, const std::string& method, int steiner) {
  const auto& m = meshFor("elephant", 2);
  topology::FieldOptions o;
  o.method = method;
  if (method == "steiner") o.solver_options["steiner_points"] = std::max(1, steiner);
  for (auto _ : state) benchmark::DoNotOptimize(topology::computeField(m, core::Vec3::UnitZ(), o));
  state.counters["faces"] = m.numFaces();
}

}  // namespace

BENCHMARK_CAPTURE(field, edge_graph_89k, std::string("edge_graph"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(field, steiner1_89k, std::string("steiner"), 1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(field, steiner2_89k, std::string("steiner"), 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(field, steiner3_89k, std::string("steiner"), 3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planAll, elephant_5k, std::string("elephant"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planAll, knot1_6k, std::string("knot1"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planAll, femur_8k, std::string("femur"), 0)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(planAll, elephant_89k, std::string("elephant"), 2)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(planAll, femur_125k, std::string("femur"), 2)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
