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
    auto resolve = [&](std::string& path) {
      if (!path.empty() && std::filesystem::path(path).is_relative())
        path = (std::filesystem::path(c.base_dir) / path).string();
    };
    if (const auto r = st["rc-rings"]) {
      str(r, "config", c.rings_config);
      resolve(c.rings_config);
    }
    if (const auto g = st["rc-grasp"]) {
      str(g, "gripper", c.gripper);
      resolve(c.gripper);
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

GraspStage::GraspStage(transport::Transport& t, Channels channels, grasp::GripperModel gripper,
                       grasp::GraspOptions options)
    : t_(t), ch_(std::move(channels)), gripper_(std::move(gripper)), options_(options) {
  grasp::validateGripper(gripper_);
  grasp::validateOptions(options_);
  transport::subscribe<ropecage::ring_set_t>(
      t_, ch_.rings, [this](const ropecage::ring_set_t& m, const transport::RawMessage&) { onRings(m); },
      [this](const std::string& e, const transport::RawMessage&) { onError(e); });
}

void GraspStage::onError(const std::string& reason) {
  ++handled_;
  spdlog::warn("{}", reason);
  transport::publish(t_, ch_.status, transport::makeStatus("rc-grasp", transport::makeHeader(-1, ""), false, reason, 0));
}

void GraspStage::onRings(const ropecage::ring_set_t& msg) {
  ++handled_;
  core::Stopwatch sw;
  try {
    const transport::MeshInput in = transport::fromMeshMessage(msg.mesh);
    const auto planned = transport::ringsFromMessage(msg);
    const core::SurfaceMesh mesh(in.soup.points, in.soup.triangles);
    const grasp::GraspResult r = grasp::planGrasps(mesh, planned, in.up, in.ground_height, gripper_, options_);
    transport::publish(t_, ch_.grasps, transport::toGraspSetMessage(msg.header, r));
    const double ms = sw.elapsedMs();
    transport::publish(t_, ch_.status, transport::makeStatus("rc-grasp", msg.header, true, r.status, ms));
    spdlog::info("seq {}: {} ({} candidates) in {:.1f} ms", msg.header.seq, r.status, r.grasps.size(), ms);
  } catch (const InputError& e) {
    spdlog::warn("seq {}: {}", msg.header.seq, e.what());
    transport::publish(t_, ch_.status, transport::makeStatus("rc-grasp", msg.header, false, e.what(), sw.elapsedMs()));
  }
}

}  // namespace ropecage::pipeline
