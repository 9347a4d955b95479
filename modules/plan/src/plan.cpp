#include "ropecage/plan/plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <spdlog/spdlog.h>

namespace ropecage::plan {

using core::InputError;

int MeshPlan::rings() const {
  int n = 0;
  for (const auto& c : components) n += static_cast<int>(c.plan.rings.size());
  return n;
}
int MeshPlan::grasps() const {
  int n = 0;
  for (const auto& c : components) n += static_cast<int>(c.grasps.grasps.size());
  return n;
}
int MeshPlan::accepted() const {
  int n = 0;
  for (const auto& c : components) n += c.grasps.accepted;
  return n;
}
int MeshPlan::failed() const {
  int n = 0;
  for (const auto& c : components) n += !c.error.empty();
  return n;
}

MeshPlan planRingsOnMesh(const core::TriangleSoup& soup, const core::Vec3& up, double ground_height,
                         const PlanConfig& config) {
  MeshPlan r;
  r.up = up.normalized();
  r.ground_height = ground_height;
  auto comps = core::splitComponents(soup);
  if (comps.size() > 1) spdlog::info("{} connected components: each is planned on its own", comps.size());
  core::Stopwatch sw;
  for (size_t i = 0; i < comps.size(); ++i) {
    ComponentPlan cp;
    cp.component = std::move(comps[i]);
    try {
      cp.flipped = core::orientOutward(cp.component.soup);
      cp.mesh = core::SurfaceMesh(cp.component.soup.points, cp.component.soup.triangles);
      sw.reset();
      cp.plan = rings::planRings(cp.mesh, r.up, config.planner);
      spdlog::info("component {}: {} faces, genus {}: {} rings from {} initial ({} collapsed, {} merged) in {:.1f} ms",
                   i, cp.mesh.numFaces(), cp.mesh.genus(), cp.plan.rings.size(), cp.plan.initial_rings,
                   cp.plan.collapsed, cp.plan.merged, sw.elapsedMs());
      if (!cp.plan.flood.eulerHolds())
        spdlog::warn("component {}: Euler's relation does not hold ({} vs {})", i, cp.plan.flood.flood_euler,
                     cp.plan.flood.mesh_euler);
    } catch (const InputError& e) {
      cp.error = e.what();
      spdlog::error("component {}: {}", i, cp.error);
    }
    r.components.push_back(std::move(cp));
  }
  return r;
}

void planGraspsOnRings(MeshPlan& plan, const core::TriangleSoup& soup, const PlanConfig& config) {
  const core::SurfaceMesh world(soup.points, soup.triangles);  // every component is an obstacle
  core::Stopwatch sw;
  for (size_t i = 0; i < plan.components.size(); ++i) {
    ComponentPlan& cp = plan.components[i];
    if (!cp.error.empty()) continue;
    try {
      sw.reset();
      cp.grasps = grasp::planGrasps(world, cp.plan.rings, plan.up, plan.ground_height, config.gripper, config.grasp);
      cp.grasps_planned = true;
      spdlog::info("component {}: grasps: {} ({} candidates) in {:.1f} ms", i, cp.grasps.status,
                   cp.grasps.grasps.size(), sw.elapsedMs());
    } catch (const InputError& e) {
      cp.error = e.what();
      spdlog::error("component {}: {}", i, cp.error);
    }
  }
}

double lowestHeight(const core::TriangleSoup& soup, const core::Vec3& up) {
  const core::Vec3 u = up.normalized();
  double lo = std::numeric_limits<double>::infinity();
  for (const auto& p : soup.points) lo = std::min(lo, p.dot(u));
  return lo;
}

namespace {

/// Rings and grasps of `r.planned`, known to be a closed manifold.
void planValidated(PlanReport& r, const core::Vec3& up, double ground_height, const PlanConfig& config) {
  core::Stopwatch sw;
  r.plan = planRingsOnMesh(r.planned, up, ground_height, config);
  r.timings.add("rings", sw.elapsedMs());
  if (config.grasps) {
    sw.reset();
    planGraspsOnRings(r.plan, r.planned, config);
    r.timings.add("grasps", sw.elapsedMs());
  }
}

}  // namespace

void planReport(PlanReport& r, const core::Vec3& up, double ground_height, const PlanConfig& config) {
  core::Stopwatch sw;
  r.validation = core::validate(r.planned);
  r.timings.add("validate", sw.elapsedMs());
  if (!r.validation.ok())
    throw InputError((r.input_path.empty() ? std::string("mesh") : r.input_path) +
                     ": not a closed, orientable 2-manifold: " + r.validation.summary());
  planValidated(r, up, ground_height, config);
}

PlanReport planMeshFile(const std::string& path, const core::Vec3& up, bool repair, const PlanConfig& config) {
  rings::startPlannerThreads(config.planner.threads);  // while the mesh loads (planner.hpp says why)
  PlanReport r;
  r.input_path = path;
  core::Stopwatch sw;
  r.loaded = core::loadMesh(path, config.load);
  r.timings.add("load", sw.elapsedMs());
  spdlog::info("loaded {}: {} vertices, {} triangles ({} welded)", path, r.loaded.soup.points.size(),
               r.loaded.soup.triangles.size(), r.loaded.welded_vertices);
  sw.reset();
  r.validation = core::validate(r.loaded.soup);  // the input's own report (what the file was)
  r.timings.add("validate", sw.elapsedMs());
  r.planned = r.loaded.soup;
  if (!r.validation.ok()) {
    if (!repair)
      throw InputError(path + ": not a closed, orientable 2-manifold: " + r.validation.summary() +
                       " (pass --repair to fix it with CGAL Polygon Mesh Processing)");
    spdlog::info("repairing: {}", r.validation.summary());
    sw.reset();
    r.planned = core::repairMesh(r.loaded.soup, config.repair, &r.repair);
    r.repaired = true;
    r.timings.add("repair", sw.elapsedMs());
    spdlog::info("repaired in {:.0f} ms: {} holes filled, {} faces added", r.timings.steps.back().second,
                 r.repair.holes_filled, r.repair.faces_added);
  }
  // core::repairMesh returns a valid mesh or throws: no second validation.
  planValidated(r, up, lowestHeight(r.planned, up), config);
  return r;
}

}  // namespace ropecage::plan
