// ropecage/pipeline/plan_io.hpp — configuration and result files of the
// offline planner rc-plan: YAML options in, result.json and PLY out.
// (Algorithms stay free of I/O; this is the one place that maps them to files.)
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ropecage/core/io.hpp"
#include "ropecage/core/repair.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/grasp/planner.hpp"
#include "ropecage/cloud/io.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/rings/planner.hpp"

namespace ropecage::pipeline {

struct PlanConfig {
  core::LoadOptions load;
  core::RepairOptions repair;
  rings::PlannerOptions planner;
  bool grasps = true;             ///< plan grasps (rc-plan --no-grasps turns it off)
  grasp::GripperModel gripper;    ///< rc-plan --gripper FILE; default: the built-in soft two-finger gripper
  grasp::GraspOptions grasp;
  reconstruct::ReconstructOptions reconstruct;  ///< rc-plan --reconstruct-config FILE (clouds in)
};

/// Reads a YAML config (sections load, repair, field, rings, stretch,
/// caging). Missing keys keep their defaults; unknown sections or keys,
/// wrong types and invalid values throw InputError naming the key.
PlanConfig loadPlanConfig(const std::string& path);

/// Parses --up: x, y, z, -x, -y, -z, or "a,b,c". Throws InputError.
core::Vec3 parseUp(const std::string& text);

/// One planned connected component.
struct ComponentPlan {
  core::Component component;      ///< its soup and its indices in the planned mesh
  bool flipped = false;           ///< faces were reoriented outward
  core::SurfaceMesh mesh;
  rings::PlanResult plan;
  grasp::GraspResult grasps;      ///< every grasp candidate, best first (when grasps were planned)
  std::string error;              ///< non-empty when planning this component failed
};

struct PlanReport {
  std::string input_path;
  core::LoadedMesh loaded;
  core::ValidationReport validation;
  bool repaired = false;
  core::RepairReport repair;
  core::TriangleSoup planned;     ///< the mesh whose indices the output uses
  core::Vec3 up = core::Vec3::UnitZ();
  bool from_views = false;                          ///< planned on a mesh reconstructed from clouds
  std::vector<std::string> view_paths;
  reconstruct::ReconstructionResult reconstruction;  ///< when from_views
  std::vector<ComponentPlan> components;
  core::Timings timings;
};

/// The whole offline job for one mesh file: load, weld, validate (repair
/// when `repair`), split components, plan each. Throws InputError for bad
/// input (including a defective mesh without `repair`).
PlanReport planMeshFile(const std::string& path, const core::Vec3& up, bool repair, const PlanConfig& config);

/// The offline chain for clouds: views (PCD with VIEWPOINT, PLY/PNG with
/// poses in `views_yaml`) → reconstruction (support plane gives up and
/// ground; `up` is the fallback) → the same planning as for a mesh. Throws
/// InputError naming what failed.
PlanReport planViewFiles(const std::vector<std::string>& paths, const std::string& views_yaml, const core::Vec3& up,
                         const PlanConfig& config);

/// The same for views already in memory (`names` label them in the output).
PlanReport planViews(const std::vector<cloud::View>& views, const std::vector<std::string>& names,
                     const core::Vec3& up, const PlanConfig& config);

/// Splits `report.planned` into components and plans each (rings, grasps).
void planComponents(PlanReport& report, const PlanConfig& config);

/// result.json (format in docs/output-format.md).
nlohmann::json toJson(const PlanReport& report, const PlanConfig& config);

/// Rings as PLY polylines (vertices + edges), coloured by caging kind.
void writeRingsPly(const std::string& path, const PlanReport& report);

/// Grasp candidates as PLY line sets: hand position to each fingertip and
/// the ring point, green when accepted, red when rejected (like the paper's Fig. 8).
void writeGraspsPly(const std::string& path, const PlanReport& report);

}  // namespace ropecage::pipeline
