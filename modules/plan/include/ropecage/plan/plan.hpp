// ropecage/plan/plan.hpp — the one orchestration of planning, used by
// rc-plan and by the rc-rings / rc-grasp stages alike: a closed mesh is split
// into its connected components, each is planned on its own (its own ground,
// rings::planRings), and grasps are planned on every component's rings with
// the whole mesh as the obstacle (grasp::planGrasps). Failures of one
// component are reported with it; the others are still planned.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ropecage/core/log.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/plan/config.hpp"

namespace ropecage::plan {

/// One planned connected component.
struct ComponentPlan {
  core::Component component;   ///< its soup and its indices in the planned mesh
  bool flipped = false;        ///< faces were reoriented outward
  core::SurfaceMesh mesh;
  rings::PlanResult plan;
  grasp::GraspResult grasps;   ///< every grasp candidate, best first (when grasps were planned)
  bool grasps_planned = false;
  std::string error;           ///< non-empty when planning this component failed
};

/// Rings (and grasps) of every component of one mesh.
struct MeshPlan {
  core::Vec3 up = core::Vec3::UnitZ();
  /// Height of the table along up: the support plane of a reconstruction,
  /// or the lowest point of the whole mesh (every component stands on it).
  double ground_height = 0;
  std::vector<ComponentPlan> components;
  /// Rings, grasps and failures over all components.
  int rings() const;
  int grasps() const;
  int accepted() const;
  int failed() const;
};

/// Splits `soup` (a closed, orientable 2-manifold; throws core::InputError
/// otherwise) into components and plans the rings of each.
MeshPlan planRingsOnMesh(const core::TriangleSoup& soup, const core::Vec3& up, double ground_height,
                         const PlanConfig& config);

/// Plans the grasps of every component that has rings, against the whole
/// mesh `soup` the components came from and the table at the plan's ground.
void planGraspsOnRings(MeshPlan& plan, const core::TriangleSoup& soup, const PlanConfig& config);

/// The whole offline job for one mesh file (or a reconstructed scene).
struct PlanReport {
  std::string input_path;
  core::LoadedMesh loaded;
  core::ValidationReport validation;
  bool repaired = false;
  core::RepairReport repair;
  core::TriangleSoup planned;  ///< the mesh whose indices the output uses
  MeshPlan plan;
  /// Set by the views front end (rc-plan on views): result.json's "input"
  /// and "reconstruction" blocks; null for a mesh file.
  nlohmann::json views_input, reconstruction;
  /// The object's input points in the world frame (views only; for the result page).
  std::vector<core::Vec3> input_points;
  /// Views only: result.json's `objects` entries (one per object of the
  /// scene) and, for each, its vertices [begin, end) in `planned` (−1, −1
  /// when it was not planned); resultJson links each to its component.
  std::vector<nlohmann::json> objects;
  std::vector<std::pair<int, int>> object_vertices;
  core::Timings timings;
};

/// The lowest height of `soup` along `up` (the table under a mesh file).
double lowestHeight(const core::TriangleSoup& soup, const core::Vec3& up);

/// Load, weld, validate (repair when `repair`), split into components, plan
/// each, on a table at the mesh's lowest point. Throws core::InputError for
/// bad input (including a defective mesh without `repair`).
PlanReport planMeshFile(const std::string& path, const core::Vec3& up, bool repair, const PlanConfig& config);

/// The same after loading: validates `report.planned` and plans it (rings,
/// and grasps when config.grasps). For meshes that come from elsewhere (a
/// reconstruction): throws core::InputError when it is not a closed manifold.
void planReport(PlanReport& report, const core::Vec3& up, double ground_height, const PlanConfig& config);

}  // namespace ropecage::plan
