#include "ropecage/pipeline/config.hpp"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/direction.hpp"
#include "ropecage/core/yaml.hpp"

namespace ropecage::pipeline {

using core::InputError;

namespace {

PipelineConfig readPipelineConfig(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path, "pipeline config");
  if (root && !root.IsNull() && !root.IsMap())
    throw InputError("pipeline config: '" + path + "' must be a mapping (lcm_url, channels, stages)");
  for (const char* section : {"channels", "stages"})
    if (root && root.IsMap() && root[section] && !root[section].IsMap())
      throw InputError(std::string("pipeline config: '") + section + "' must be a mapping");
  PipelineConfig c;
  c.base_dir = std::filesystem::absolute(path).parent_path().string();
  auto str = [&](const YAML::Node& n, const std::string& key, std::string& out) {
    if (!n[key]) return;
    try {
      out = n[key].as<std::string>();
    } catch (const YAML::Exception&) {
      throw InputError("pipeline config: '" + key + "' must be a string");
    }
  };
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "lcm_url" && k != "channels" && k != "stages")
      throw InputError("pipeline config: unknown key '" + k + "' (known: channels, lcm_url, stages)");
  }
  str(root, "lcm_url", c.lcm_url);
  if (const auto ch = root["channels"]) {
    for (const auto& kv : ch) {
      const std::string k = kv.first.as<std::string>();
      std::string* target = k == "cloud"    ? &c.channels.cloud
                            : k == "depth"  ? &c.channels.depth
                            : k == "mesh"   ? &c.channels.mesh
                            : k == "rings"  ? &c.channels.rings
                            : k == "grasps" ? &c.channels.grasps
                            : k == "status" ? &c.channels.status
                                            : nullptr;
      if (!target)
        throw InputError("pipeline config: unknown channel 'channels." + k +
                         "' (known: cloud, depth, grasps, mesh, rings, status)");
      str(ch, k, *target);
    }
  }
  if (const auto st = root["stages"]) {
    auto resolve = [&](std::string& path) {
      if (!path.empty() && std::filesystem::path(path).is_relative())
        path = (std::filesystem::path(c.base_dir) / path).string();
    };
    if (const auto r = st["rc-rings"]) {
      str(r, "config", c.rings_config);
      resolve(c.rings_config);
    }
    if (const auto rc = st["rc-reconstruct"]) {
      str(rc, "config", c.reconstruct_config);
      resolve(c.reconstruct_config);
      if (rc["views_per_mesh"]) {
        try {
          c.views_per_mesh = rc["views_per_mesh"].as<int>();
        } catch (const YAML::Exception&) {
          throw InputError("pipeline config: 'stages.rc-reconstruct.views_per_mesh' must be an integer");
        }
        if (c.views_per_mesh < 1 || c.views_per_mesh > 1000)  // the stage buffers that many views
          throw InputError("pipeline config: 'stages.rc-reconstruct.views_per_mesh' must be in [1, 1000] (got " +
                           std::to_string(c.views_per_mesh) + ")");
      }
      std::string up;
      str(rc, "up", up);
      if (!up.empty()) {
        c.up = core::parseDirection(up, "stages.rc-reconstruct.up");
        c.up_given = true;
      }
    }
    if (const auto g = st["rc-grasp"]) {
      str(g, "gripper", c.gripper);
      resolve(c.gripper);
    }
  }
  return c;
}

}  // namespace

// fuzz/regress/yaml/found_scalar_root_pipeline.yaml: a scalar root (checked
// below); any other node of the wrong kind is caught by the net.
PipelineConfig loadPipelineConfig(const std::string& path) {
  return core::wrongKindIsInputError("pipeline config: '" + path + "'", [&] { return readPipelineConfig(path); });
}

}  // namespace ropecage::pipeline
