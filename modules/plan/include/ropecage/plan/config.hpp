// ropecage/plan/config.hpp — the planner's options (configs/rings.yaml:
// loading, repair, field, rings, stretching, caging) and the gripper, as one
// struct read from YAML, shared by rc-plan and the rc-rings / rc-grasp stages.
#pragma once

#include <string>

#include "ropecage/core/io.hpp"
#include "ropecage/core/repair.hpp"
#include "ropecage/grasp/planner.hpp"
#include "ropecage/rings/planner.hpp"

namespace ropecage::plan {

struct PlanConfig {
  core::LoadOptions load;
  core::RepairOptions repair;
  rings::PlannerOptions planner;
  bool grasps = true;           ///< plan grasps (rc-plan --no-grasps turns it off)
  grasp::GripperModel gripper;  ///< rc-plan --gripper FILE / rc-grasp's gripper; default: the soft two-finger gripper
  grasp::GraspOptions grasp;
};

/// Reads a YAML config (sections load, repair, field, rings, stretch,
/// caging). Missing keys keep their defaults; unknown sections or keys,
/// wrong types and invalid values throw core::InputError naming the key.
PlanConfig loadPlanConfig(const std::string& path);

}  // namespace ropecage::plan
