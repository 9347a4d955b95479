// YAML sidecars: intrinsics, poses, frame metadata (yaml-cpp).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>

#include "files_internal.hpp"
#include "ropecage/dataset/files.hpp"

namespace ropecage::dataset {

using core::InputError;

namespace {

template <typename T>
T scalar(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (!node.IsScalar()) throw InputError(path + ": key '" + key + "' must be a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(path + ": key '" + key + "' has the wrong type ('" + node.Scalar() + "')");
  }
}

std::vector<double> numbers(const YAML::Node& node, const std::string& path, const std::string& key, size_t n) {
  if (!node.IsSequence() || node.size() != n)
    throw InputError(path + ": key '" + key + "' must be a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    const double v = scalar<double>(node[i], path, key);
    if (!std::isfinite(v)) throw InputError(path + ": key '" + key + "' has a non-finite value");
    out.push_back(v);
  }
  return out;
}

Pose parsePose(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (!node.IsMap()) throw InputError(path + ": key '" + key + "' must be a map with position and orientation");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (k != "position" && k != "orientation")
      throw InputError(path + ": unknown key '" + key + "." + k + "' (known: position, orientation)");
  }
  if (!node["position"] || !node["orientation"])
    throw InputError(path + ": key '" + key + "' needs position [x, y, z] and orientation [w, x, y, z]");
  const auto p = numbers(node["position"], path, key + ".position", 3);
  const auto q = numbers(node["orientation"], path, key + ".orientation", 4);
  Pose pose;
  pose.position = Vec3(p[0], p[1], p[2]);
  pose.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  const double norm = pose.orientation.norm();
  if (!(std::abs(norm - 1.0) < 1e-3))
    throw InputError(path + ": key '" + key + ".orientation' is not a unit quaternion [w, x, y, z] (norm " +
                     std::to_string(norm) + ")");
  if (std::abs(norm - 1.0) > 1e-12) pose.orientation.normalize();
  return pose;
}

void emitPose(YAML::Emitter& out, const char* key, const Pose& p) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.position.x() << p.position.y()
      << p.position.z() << YAML::EndSeq;
  out << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.orientation.w()
      << p.orientation.x() << p.orientation.y() << p.orientation.z() << YAML::EndSeq;
  out << YAML::EndMap;
}

void emitIntrinsics(YAML::Emitter& out, const Intrinsics& k, double depth_scale) {
  out << YAML::Key << "width" << YAML::Value << k.width;
  out << YAML::Key << "height" << YAML::Value << k.height;
  out << YAML::Key << "fx" << YAML::Value << k.fx;
  out << YAML::Key << "fy" << YAML::Value << k.fy;
  out << YAML::Key << "cx" << YAML::Value << k.cx;
  out << YAML::Key << "cy" << YAML::Value << k.cy;
  out << YAML::Key << "depth_scale" << YAML::Value << depth_scale;
}

}  // namespace

FrameMeta loadFrameMeta(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not valid YAML (" + e.msg + ", line " + std::to_string(e.mark.line + 1) + ")");
  }
  if (!root.IsMap()) throw InputError(path + ": expected a YAML map of keys (utime, seq, frame_name, camera_pose, width, ...)");
  static const std::set<std::string> known = {"utime", "seq", "frame_name", "camera_pose", "sensor_pose", "width",
                                              "height", "fx", "fy", "cx", "cy", "depth_scale"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k))
      throw InputError(path + ": unknown key '" + k +
                       "' (known: utime, seq, frame_name, camera_pose, sensor_pose, width, height, fx, fy, cx, cy, "
                       "depth_scale)");
  }
  FrameMeta m;
  if (root["utime"]) m.utime = scalar<std::int64_t>(root["utime"], path, "utime");
  if (root["seq"]) m.seq = scalar<std::int64_t>(root["seq"], path, "seq");
  if (root["frame_name"]) m.frame_name = scalar<std::string>(root["frame_name"], path, "frame_name");
  if (root["camera_pose"] && root["sensor_pose"])
    throw InputError(path + ": give camera_pose or sensor_pose, not both");
  if (root["camera_pose"]) m.pose = parsePose(root["camera_pose"], path, "camera_pose");
  if (root["sensor_pose"]) m.pose = parsePose(root["sensor_pose"], path, "sensor_pose");
  const char* intrinsic_keys[] = {"width", "height", "fx", "fy", "cx", "cy"};
  int present = 0;
  for (const char* k : intrinsic_keys) present += root[k] ? 1 : 0;
  if (present != 0 && present != 6) throw InputError(path + ": intrinsics need all of width, height, fx, fy, cx, cy");
  if (present == 6) {
    Intrinsics k;
    k.width = scalar<int>(root["width"], path, "width");
    k.height = scalar<int>(root["height"], path, "height");
    k.fx = scalar<double>(root["fx"], path, "fx");
    k.fy = scalar<double>(root["fy"], path, "fy");
    k.cx = scalar<double>(root["cx"], path, "cx");
    k.cy = scalar<double>(root["cy"], path, "cy");
    k.validate(path);
    m.intrinsics = k;
  }
  if (root["depth_scale"]) {
    const double s = scalar<double>(root["depth_scale"], path, "depth_scale");
    if (!(std::isfinite(s) && s > 0)) throw InputError(path + ": depth_scale must be positive");
    m.depth_scale = s;
  }
  return m;
}

namespace detail {

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path + ": write failed");
}

std::string frameYaml(const DepthFrame& f) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "utime" << YAML::Value << f.utime;
  out << YAML::Key << "seq" << YAML::Value << f.seq;
  out << YAML::Key << "frame_name" << YAML::Value << f.frame_name;
  emitPose(out, "camera_pose", f.camera_pose);
  emitIntrinsics(out, f.intrinsics, f.depth_scale);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace detail

void writeIntrinsicsYaml(const std::string& path, const Intrinsics& k, double depth_scale) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  emitIntrinsics(out, k, depth_scale);
  out << YAML::EndMap;
  detail::writeText(path, std::string(out.c_str()) + "\n");
}

}  // namespace ropecage::dataset
