// ropecage/pipeline/config.hpp — the pipeline file (configs/pipeline.yaml):
// LCM URL, channel names and per-stage settings, read by rc-launch and by
// every stage (--config).
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::pipeline {

/// Channel names (configurable in configs/pipeline.yaml).
struct Channels {
  std::string cloud = "ROPECAGE_CLOUD";
  std::string depth = "ROPECAGE_DEPTH";
  std::string mesh = "ROPECAGE_MESH";
  std::string rings = "ROPECAGE_RINGS";
  std::string grasps = "ROPECAGE_GRASPS";
  std::string status = "ROPECAGE_STATUS";
};

/// The pipeline file: LCM URL, channels, and per-stage settings.
struct PipelineConfig {
  std::string lcm_url;            ///< "" = LCM_DEFAULT_URL (or LCM's default)
  Channels channels;
  std::string rings_config;       ///< rc-rings / rc-grasp: planner YAML (configs/rings.yaml); "" = defaults
  std::string gripper;            ///< rc-grasp: gripper YAML (configs/gripper/*.yaml); "" = built-in soft gripper
  std::string reconstruct_config; ///< rc-reconstruct: reconstruction YAML (configs/reconstruct.yaml); "" = defaults
  int views_per_mesh = 1;         ///< rc-reconstruct: views fused into one mesh (1 = every view on its own)
  core::Vec3 up = core::Vec3::UnitZ();  ///< rc-reconstruct: the up override (CloudOptions::up), when up_given
  bool up_given = false;                ///< `up:` was given in stages.rc-reconstruct
  std::string base_dir;           ///< directory the file was read from (relative paths resolve here)
};

/// Reads configs/pipeline.yaml-style files; throws InputError naming the key.
PipelineConfig loadPipelineConfig(const std::string& path);

}  // namespace ropecage::pipeline
