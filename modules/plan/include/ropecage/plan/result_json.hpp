// ropecage/plan/result_json.hpp — result.json (format in
// docs/output-format.md): one writer for rings and grasps, used by rc-plan,
// and by rc-collect for what the pipeline's stages publish.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "ropecage/plan/plan.hpp"

namespace ropecage::plan {

/// A ring, with its alternates nested under it; `vertex_ids` maps its mesh's
/// vertex indices to the indices the output uses (a component's to the
/// planned mesh's; empty = identity).
nlohmann::json ringJson(const rings::PlannedRing& ring, const std::vector<int>& vertex_ids = {});
/// The same, the alternates left out when `with_alternates` is false.
nlohmann::json ringJson(const rings::PlannedRing& ring, const std::vector<int>& vertex_ids, bool with_alternates);

/// A grasp candidate.
nlohmann::json graspJson(const grasp::Grasp& grasp);

/// One ring's line of the grasp summary ("grasp_rings": why it got its grasps, or none).
nlohmann::json graspRingJson(const grasp::RingSummary& summary);

/// The gripper model (and the grasp options that shape it) as result.json's "gripper".
nlohmann::json gripperJson(const grasp::GripperModel& gripper, const grasp::GraspOptions& options);

/// The whole result.json.
nlohmann::json resultJson(const PlanReport& report, const PlanConfig& config);

/// A JSON number, or null for inf/NaN (JSON has neither).
nlohmann::json number(double x);

}  // namespace ropecage::plan
