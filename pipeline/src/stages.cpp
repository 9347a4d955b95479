#include "ropecage/pipeline/stages.hpp"

#include <cmath>
#include <filesystem>
#include <limits>

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "ropecage/dataset/lcm_log.hpp"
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
    if (const auto rc = st["rc-reconstruct"]) {
      str(rc, "config", c.reconstruct_config);
      resolve(c.reconstruct_config);
      if (rc["views_per_mesh"]) {
        try {
          c.views_per_mesh = rc["views_per_mesh"].as<int>();
        } catch (const YAML::Exception&) {
          throw InputError("pipeline config: 'stages.rc-reconstruct.views_per_mesh' must be an integer");
        }
        if (c.views_per_mesh < 1) throw InputError("pipeline config: 'stages.rc-reconstruct.views_per_mesh' must be >= 1");
      }
      std::string up;
      str(rc, "up", up);
      if (!up.empty()) c.up = parseUp(up);
    }
    if (const auto g = st["rc-grasp"]) {
      str(g, "gripper", c.gripper);
      resolve(c.gripper);
    }
  }
  return c;
}

void StageBase::status(const ropecage::header_t& input, bool ok, const std::string& reason, double latency_ms) {
  ++handled_;
  transport::publish(t_, ch_.status, transport::makeStatus(name_, input, ok, reason, latency_ms));
}

void StageBase::undecodable(const std::string& reason) {
  spdlog::warn("{}", reason);
  status(transport::makeHeader(-1, ""), false, reason, 0);
}

RingsStage::RingsStage(transport::Transport& t, Channels channels, PlanConfig config)
    : StageBase(t, std::move(channels), "rc-rings"), config_(std::move(config)) {
  transport::subscribe<ropecage::mesh_t>(
      t_, ch_.mesh, [this](const ropecage::mesh_t& m, const transport::RawMessage&) { onMesh(m); },
      [this](const std::string& e, const transport::RawMessage&) { undecodable(e); });
}

void RingsStage::onMesh(const ropecage::mesh_t& msg) {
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
    status(msg.header, true, "", ms);
    spdlog::info("seq {}: {} rings ({} faces) in {:.1f} ms", msg.header.seq, plan.rings.size(), mesh.numFaces(), ms);
  } catch (const InputError& e) {
    spdlog::warn("seq {}: {}", msg.header.seq, e.what());
    status(msg.header, false, e.what(), sw.elapsedMs());
  }
}

namespace {

Eigen::Isometry3d poseFromMessage(const ropecage::pose_t& p, const std::string& what) {
  const Eigen::Vector3d t(p.position[0], p.position[1], p.position[2]);
  Eigen::Quaterniond q(p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]);
  if (!t.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-9) throw InputError(what + ": invalid sensor pose");
  q.normalize();
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = q.toRotationMatrix();
  iso.translation() = t;
  return iso;
}

}  // namespace

cloud::View viewFromMessage(const ropecage::point_cloud_t& m) {
  const size_t n = static_cast<size_t>(std::max(0, m.num_points));
  if (m.num_points < 0 || m.x.size() != n || m.y.size() != n || m.z.size() != n)
    throw InputError("point_cloud_t: array sizes do not match num_points");
  if (m.width < 0 || m.height < 0 || (m.height > 1 && static_cast<size_t>(m.width) * m.height != n))
    throw InputError("point_cloud_t: width x height does not match num_points");
  cloud::View v;
  v.name = "seq " + std::to_string(m.header.seq);
  v.sensor_pose = poseFromMessage(m.sensor_pose, "point_cloud_t");
  v.width = m.height > 1 ? m.width : static_cast<int>(n);
  v.height = m.height > 1 ? m.height : 1;
  v.points.reserve(n);
  for (size_t i = 0; i < n; ++i) v.points.emplace_back(m.x[i], m.y[i], m.z[i]);  // NaN = no return: kept
  return v;
}

cloud::View viewFromMessage(const ropecage::depth_frame_t& m) {
  if (m.width <= 0 || m.height <= 0 || m.num_pixels != m.width * m.height ||
      m.depth.size() != static_cast<size_t>(m.num_pixels))
    throw InputError("depth_frame_t: width x height does not match num_pixels");
  if (!(m.fx > 0) || !(m.fy > 0) || !std::isfinite(m.cx) || !std::isfinite(m.cy) || !(m.depth_scale > 0))
    throw InputError("depth_frame_t: invalid intrinsics or depth_scale");
  const Eigen::Isometry3d pose = poseFromMessage(m.camera_pose, "depth_frame_t");
  cloud::View v;
  v.name = "seq " + std::to_string(m.header.seq);
  v.sensor_pose = pose;
  v.width = m.width;
  v.height = m.height;
  v.points.reserve(m.depth.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int r = 0; r < m.height; ++r)
    for (int c = 0; c < m.width; ++c) {
      const int16_t d = m.depth[static_cast<size_t>(r) * m.width + c];
      if (d <= 0) {
        v.points.emplace_back(nan, nan, nan);
        continue;
      }
      const double z = d * m.depth_scale;
      v.points.push_back(pose * Eigen::Vector3d((c - m.cx) * z / m.fx, (r - m.cy) * z / m.fy, z));
    }
  return v;
}

std::vector<cloud::View> viewsFromLog(const std::string& path, std::vector<std::string>* names) {
  std::vector<cloud::View> views;
  for (const auto& e : dataset::readLog(path)) {
    transport::RawMessage raw{e.channel, e.data, e.timestamp};
    const std::string what = path + " event " + std::to_string(e.eventnum);
    std::string error;
    if (e.type() == "depth_frame_t") {
      ropecage::depth_frame_t m;
      if (!transport::decode(raw, &m, &error)) throw InputError(what + ": " + error);
      views.push_back(viewFromMessage(m));
    } else if (e.type() == "point_cloud_t") {
      ropecage::point_cloud_t m;
      if (!transport::decode(raw, &m, &error)) throw InputError(what + ": " + error);
      views.push_back(viewFromMessage(m));
    } else {
      continue;  // other channels (e.g. results) are not views
    }
    if (names) names->push_back(path + "#" + std::to_string(e.eventnum));
  }
  if (views.empty()) throw InputError(path + ": the log holds no depth_frame_t or point_cloud_t event");
  return views;
}

ReconstructStage::ReconstructStage(transport::Transport& t, Channels channels, reconstruct::ReconstructOptions options,
                                   int views_per_mesh)
    : StageBase(t, std::move(channels), "rc-reconstruct"), options_(std::move(options)), views_per_mesh_(views_per_mesh) {
  reconstruct::validateOptions(options_);
  if (views_per_mesh_ < 1) throw InputError("rc-reconstruct: views_per_mesh must be >= 1");
  auto err = [this](const std::string& e, const transport::RawMessage&) { undecodable(e); };
  transport::subscribe<ropecage::point_cloud_t>(
      t_, ch_.cloud, [this](const ropecage::point_cloud_t& m, const transport::RawMessage&) { onMessage(m); }, err);
  transport::subscribe<ropecage::depth_frame_t>(
      t_, ch_.depth, [this](const ropecage::depth_frame_t& m, const transport::RawMessage&) { onMessage(m); }, err);
}

template <class Message>
void ReconstructStage::onMessage(const Message& m) {
  cloud::View view;
  try {
    view = viewFromMessage(m);
  } catch (const InputError& e) {
    status(m.header, false, e.what(), 0);
    return;
  }
  onView(m.header, std::move(view));
}

void ReconstructStage::onView(const ropecage::header_t& header, cloud::View view) {
  core::Stopwatch sw;
  buffer_.push_back(std::move(view));
  if (static_cast<int>(buffer_.size()) < views_per_mesh_) {
    status(header, true,
           "view " + std::to_string(buffer_.size()) + " of " + std::to_string(views_per_mesh_) + " buffered",
           sw.elapsedMs());
    return;
  }
  std::vector<cloud::View> views;
  views.swap(buffer_);
  const reconstruct::ReconstructionResult r = reconstruct::reconstructFromViews(views, options_);
  const double ms = sw.elapsedMs();
  if (!r.ok) {
    spdlog::warn("seq {}: {}", header.seq, r.error);
    status(header, false, r.error, ms);
    return;
  }
  const core::SurfaceMesh mesh(r.mesh.points, r.mesh.triangles);
  transport::publish(t_, ch_.mesh,
                     transport::toMeshMessage(header, r.mesh, r.up, r.ground_height, true, r.status, mesh.genus()));
  status(header, true, r.status, ms);
  spdlog::info("seq {}: {} views -> {} faces, genus {} ({}) in {:.0f} ms", header.seq, views.size(), mesh.numFaces(),
               mesh.genus(), r.status, ms);
}

GraspStage::GraspStage(transport::Transport& t, Channels channels, grasp::GripperModel gripper,
                       grasp::GraspOptions options)
    : StageBase(t, std::move(channels), "rc-grasp"), gripper_(std::move(gripper)), options_(options) {
  grasp::validateGripper(gripper_);
  grasp::validateOptions(options_);
  transport::subscribe<ropecage::ring_set_t>(
      t_, ch_.rings, [this](const ropecage::ring_set_t& m, const transport::RawMessage&) { onRings(m); },
      [this](const std::string& e, const transport::RawMessage&) { undecodable(e); });
}

void GraspStage::onRings(const ropecage::ring_set_t& msg) {
  core::Stopwatch sw;
  try {
    const transport::MeshInput in = transport::fromMeshMessage(msg.mesh);
    const auto planned = transport::ringsFromMessage(msg);
    const core::SurfaceMesh mesh(in.soup.points, in.soup.triangles);
    const grasp::GraspResult r = grasp::planGrasps(mesh, planned, in.up, in.ground_height, gripper_, options_);
    transport::publish(t_, ch_.grasps, transport::toGraspSetMessage(msg.header, r));
    const double ms = sw.elapsedMs();
    status(msg.header, true, r.status, ms);
    spdlog::info("seq {}: {} ({} candidates) in {:.1f} ms", msg.header.seq, r.status, r.grasps.size(), ms);
  } catch (const InputError& e) {
    spdlog::warn("seq {}: {}", msg.header.seq, e.what());
    status(msg.header, false, e.what(), sw.elapsedMs());
  }
}

}  // namespace ropecage::pipeline
