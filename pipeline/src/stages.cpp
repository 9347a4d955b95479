#include "ropecage/pipeline/stages.hpp"

#include <filesystem>

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "ropecage/transport/convert.hpp"

namespace ropecage::pipeline {

using core::InputError;

PipelineConfig loadPipelineConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError("pipeline config: cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw InputError("pipeline config: '" + path + "' is not valid YAML: " + e.what());
  }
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
    if (const auto r = st["rc-rings"]) {
      str(r, "config", c.rings_config);
      if (!c.rings_config.empty() && std::filesystem::path(c.rings_config).is_relative())
        c.rings_config = (std::filesystem::path(c.base_dir) / c.rings_config).string();
    }
  }
  return c;
}

RingsStage::RingsStage(transport::Transport& t, Channels channels, PlanConfig config)
    : t_(t), ch_(std::move(channels)), config_(std::move(config)) {
  transport::subscribe<ropecage::mesh_t>(
      t_, ch_.mesh, [this](const ropecage::mesh_t& m, const transport::RawMessage&) { onMesh(m); },
      [this](const std::string& e, const transport::RawMessage&) { onError(e); });
}

void RingsStage::onError(const std::string& reason) {
  ++handled_;
  spdlog::warn("{}", reason);
  transport::publish(t_, ch_.status, transport::makeStatus("rc-rings", transport::makeHeader(-1, ""), false, reason, 0));
}

void RingsStage::onMesh(const ropecage::mesh_t& msg) {
  ++handled_;
  core::Stopwatch sw;
  try {
    transport::MeshInput in = transport::fromMeshMessage(msg);
    const core::ValidationReport v = core::validate(in.soup);
    if (!v.ok()) throw InputError("mesh is not a closed, orientable 2-manifold: " + v.summary());
    auto comps = core::splitComponents(in.soup);  // largest first
    core::orientOutward(comps.front().soup);
    const core::SurfaceMesh mesh(comps.front().soup.points, comps.front().soup.triangles);
    const rings::PlanResult plan = rings::planRings(mesh, in.up, config_.planner);
    // The ring set carries the mesh the rings lie on (the component planned).
    const ropecage::mesh_t planned = transport::toMeshMessage(msg.header, comps.front().soup, in.up, in.ground_height,
                                                              true, v.summary(), mesh.genus());
    transport::publish(t_, ch_.rings, transport::toRingSetMessage(msg.header, planned, plan));
    const double ms = sw.elapsedMs();
    transport::publish(t_, ch_.status, transport::makeStatus("rc-rings", msg.header, true, "", ms));
    spdlog::info("seq {}: {} rings ({} faces) in {:.1f} ms", msg.header.seq, plan.rings.size(), mesh.numFaces(), ms);
  } catch (const InputError& e) {
    spdlog::warn("seq {}: {}", msg.header.seq, e.what());
    transport::publish(t_, ch_.status, transport::makeStatus("rc-rings", msg.header, false, e.what(), sw.elapsedMs()));
  }
}

}  // namespace ropecage::pipeline
