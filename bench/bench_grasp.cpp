// Google Benchmark of the grasp planner (frames from the rings, approach
// cone, closing the hand, stand-off search with FCL, the section tests of
// every candidate and the waists' section sweeps, clearance, ranking): 20
// rings × 32 samples on the elephant subdivided twice (88 928 faces).
// Single-threaded. Run:
//   build/bench/bench_grasp --benchmark_counters_tabular=true
//
// The rings come from rings::planRings on the same mesh (set-up, not timed).
// The object is scaled to the size of a toy (longest side 0.25 m) so that
// the default soft gripper fits around its legs, trunk and ears: many
// candidates then reach the section tests and the collision checks, which
// are what this measures.
#include <benchmark/benchmark.h>

#include <map>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/grasp/planner.hpp"

using namespace ropecage;

namespace {

constexpr int kRings = 20;

struct Scene {
  core::SurfaceMesh mesh;
  std::vector<rings::PlannedRing> rings;
  double ground = 0;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene r;
    core::TriangleSoup soup = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/elephant.off").soup;
    for (int i = 0; i < 2; ++i) soup = core::shapes::subdivideMidpoint(soup);
    const core::BoundingBox box = core::boundingBox(soup.points);
    const double scale = 0.25 / (box.max - box.min).maxCoeff();
    for (auto& p : soup.points) p = (p - box.min) * scale;  // standing on z = 0
    r.mesh = core::SurfaceMesh(soup.points, soup.triangles);
    auto plan = rings::planRings(r.mesh, core::Vec3::UnitZ());
    // 20 rings: the planner's, repeated in order if it found fewer.
    for (int i = 0; i < kRings && !plan.rings.empty(); ++i) r.rings.push_back(plan.rings[i % plan.rings.size()]);
    r.ground = std::numeric_limits<double>::infinity();
    for (const auto& p : r.mesh.positions()) r.ground = std::min(r.ground, p.z());
    return r;
  }();
  return s;
}

void report(benchmark::State& state, const grasp::GraspResult& res, const std::map<std::string, double>& step) {
  const Scene& s = scene();
  std::map<std::string, int> why;
  int sectioned = 0;
  for (const auto& g : res.grasps) {
    ++why[g.accepted ? "accepted" : g.reason.substr(0, g.reason.find(':'))];
    sectioned += g.enclosed_pieces >= 0;
  }
  state.counters["faces"] = s.mesh.numFaces();
  state.counters["rings"] = s.rings.size();
  state.counters["candidates"] = res.grasps.size();
  state.counters["sectioned"] = sectioned;  // candidates that reached the section test
  state.counters["accepted"] = why["accepted"];
  state.counters["distinct"] = res.distinct;
  state.counters["below"] = why["approach from below"];
  state.counters["no_close"] = why["gripper cannot close"];
  state.counters["object_coll"] = why["object collision"];
  state.counters["table_coll"] = why["table collision"];
  state.counters["not_caging"] = why["not caging"];
  state.counters["too_long"] = why["loop too long"];
  state.counters["hole"] = why["hole too small"];
  for (const auto& [k, v] : step) state.counters[k + "_ms"] = v / state.iterations();
}

/// One-shot planGrasps: checker and slicer builds included. `fcl_fit`: FCL's default BVH fitter instead of the fast one.
void oneShot(benchmark::State& state, const std::string& gripper_file, bool fcl_fit) {
  const Scene& s = scene();
  const auto gripper = gripper_file.empty() ? grasp::GripperModel{}
                                            : grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + gripper_file);
  grasp::GraspOptions options;
  options.collision.fast_bvh_fit = !fcl_fit;
  grasp::GraspResult res;
  std::map<std::string, double> step;
  for (auto _ : state) {
    res = grasp::planGrasps(s.mesh, s.rings, core::Vec3::UnitZ(), s.ground, gripper, options);
    for (const auto& st : res.timings.steps) step[st.first] += st.second;
  }
  report(state, res, step);
}

/// Stateful GraspPlanner: checker and slicer built once outside the loop (the LCM stage's case).
void stateful(benchmark::State& state) {
  const Scene& s = scene();
  const grasp::GraspPlanner planner(s.mesh, core::Vec3::UnitZ(), s.ground, grasp::GripperModel{});
  grasp::GraspResult res;
  std::map<std::string, double> step;
  for (auto _ : state) {
    res = planner.plan(s.rings);
    for (const auto& st : res.timings.steps) step[st.first] += st.second;
  }
  report(state, res, step);
  state.counters["checker_once_ms"] = planner.checkerBuildMs();
  state.counters["slicer_once_ms"] = planner.slicerBuildMs();
}

}  // namespace

BENCHMARK_CAPTURE(oneShot, elephant_89k_soft, std::string(), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(oneShot, elephant_89k_rope, std::string("/gripper/rope.yaml"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(oneShot, elephant_89k_soft_fcl_fit, std::string(), true)->Unit(benchmark::kMillisecond);
BENCHMARK(stateful)->Name("stateful/elephant_89k_soft")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
