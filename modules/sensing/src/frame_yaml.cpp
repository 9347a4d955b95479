// The frame YAML format (yaml-cpp).
#include "ropecage/sensing/frame_yaml.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <yaml-cpp/yaml.h>
#include "ropecage/core/yaml.hpp"

namespace ropecage::sensing {

using core::InputError;

namespace {

template <typename T>
T scalar(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node.IsScalar()) throw InputError(where + ": key '" + key + "' must be a scalar");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": key '" + key + "' has the wrong type ('" + node.Scalar() + "')");
  }
}

std::vector<double> numbers(const YAML::Node& node, const std::string& where, const std::string& key, size_t n) {
  if (!node.IsSequence() || node.size() != n)
    throw InputError(where + ": key '" + key + "' must be a list of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    const double v = scalar<double>(node[i], where, key);
    if (!std::isfinite(v)) throw InputError(where + ": key '" + key + "' has a non-finite value");
    out.push_back(v);
  }
  return out;
}

Eigen::Isometry3d parsePose(const YAML::Node& node, const std::string& where, const std::string& key) {
  if (!node.IsMap()) throw InputError(where + ": key '" + key + "' must be a map with position and orientation");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (k != "position" && k != "orientation")
      throw InputError(where + ": unknown key '" + key + "." + k + "' (known: orientation, position)");
  }
  if (!node["position"] || !node["orientation"])
    throw InputError(where + ": key '" + key + "' needs position [x, y, z] and orientation [w, x, y, z]");
  const auto p = numbers(node["position"], where, key + ".position", 3);
  const auto q = numbers(node["orientation"], where, key + ".orientation", 4);
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  const double norm = quat.norm();
  if (!(std::abs(norm - 1.0) < 1e-3))
    throw InputError(where + ": key '" + key + ".orientation' is not a unit quaternion [w, x, y, z] (norm " +
                     std::to_string(norm) + ")");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.normalized().toRotationMatrix();
  pose.translation() = Vec3(p[0], p[1], p[2]);
  return pose;
}

FrameMeta readFrameMeta(const YAML::Node& root, const std::string& where,
                        const std::initializer_list<const char*>& extra_keys) {
  if (!root.IsMap()) throw InputError(where + ": expected a YAML map of keys (utime, seq, frame_name, sensor_pose, ...)");
  std::set<std::string> known = {"utime", "seq", "frame_name", "sensor_pose", "width", "height",
                                 "fx",    "fy",  "cx",         "cy",          "depth_scale"};
  for (const char* k : extra_keys) known.insert(k);
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!known.count(k)) {
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      throw InputError(where + ": unknown key '" + k + "' (known: " + list + ")");
    }
  }
  FrameMeta m;
  if (root["utime"]) m.utime = scalar<std::int64_t>(root["utime"], where, "utime");
  if (root["seq"]) m.seq = scalar<std::int64_t>(root["seq"], where, "seq");
  if (root["frame_name"]) m.frame_name = scalar<std::string>(root["frame_name"], where, "frame_name");
  if (root["sensor_pose"]) m.sensor_pose = parsePose(root["sensor_pose"], where, "sensor_pose");
  const char* intrinsic_keys[] = {"width", "height", "fx", "fy", "cx", "cy"};
  int present = 0;
  for (const char* k : intrinsic_keys) present += root[k] ? 1 : 0;
  if (present != 0 && present != 6) throw InputError(where + ": intrinsics need all of width, height, fx, fy, cx, cy");
  if (present == 6) {
    Intrinsics k;
    k.width = scalar<int>(root["width"], where, "width");
    k.height = scalar<int>(root["height"], where, "height");
    k.fx = scalar<double>(root["fx"], where, "fx");
    k.fy = scalar<double>(root["fy"], where, "fy");
    k.cx = scalar<double>(root["cx"], where, "cx");
    k.cy = scalar<double>(root["cy"], where, "cy");
    k.validate(where);
    m.intrinsics = k;
  }
  if (root["depth_scale"]) {
    const double s = scalar<double>(root["depth_scale"], where, "depth_scale");
    if (!(std::isfinite(s) && s > 0)) throw InputError(where + ": depth_scale must be positive");
    m.depth_scale = s;
  }
  return m;
}

}  // namespace

// fuzz/regress/yaml/found_key_not_scalar_frame.yaml: a key that is not a scalar.
FrameMeta frameMetaFromYaml(const YAML::Node& root, const std::string& where,
                            const std::initializer_list<const char*>& extra_keys) {
  return core::wrongKindIsInputError(where, [&] { return readFrameMeta(root, where, extra_keys); });
}

FrameMeta loadFrameMeta(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": not valid YAML (" + e.msg + ", line " + std::to_string(e.mark.line + 1) + ")");
  }
  return frameMetaFromYaml(root, path);
}

std::string frameMetaYaml(const FrameMeta& m) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  if (m.utime) out << YAML::Key << "utime" << YAML::Value << *m.utime;
  if (m.seq) out << YAML::Key << "seq" << YAML::Value << *m.seq;
  if (m.frame_name) out << YAML::Key << "frame_name" << YAML::Value << *m.frame_name;
  if (m.sensor_pose) {
    const Eigen::Quaterniond q(m.sensor_pose->rotation());
    const Vec3 t = m.sensor_pose->translation();
    out << YAML::Key << "sensor_pose" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.x() << t.y() << t.z()
        << YAML::EndSeq;
    out << YAML::Key << "orientation" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.w() << q.x() << q.y()
        << q.z() << YAML::EndSeq;
    out << YAML::EndMap;
  }
  if (m.intrinsics) {
    const Intrinsics& k = *m.intrinsics;
    out << YAML::Key << "width" << YAML::Value << k.width << YAML::Key << "height" << YAML::Value << k.height;
    out << YAML::Key << "fx" << YAML::Value << k.fx << YAML::Key << "fy" << YAML::Value << k.fy;
    out << YAML::Key << "cx" << YAML::Value << k.cx << YAML::Key << "cy" << YAML::Value << k.cy;
  }
  if (m.depth_scale) out << YAML::Key << "depth_scale" << YAML::Value << *m.depth_scale;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

FrameMeta frameMetaOf(const DepthFrame& f) {
  FrameMeta m;
  m.utime = f.utime;
  m.seq = f.seq;
  m.frame_name = f.frame_name;
  m.sensor_pose = f.sensor_pose;
  m.intrinsics = f.intrinsics;
  m.depth_scale = f.depth_scale;
  return m;
}

void writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path + ": write failed");
}

namespace {

std::map<std::string, FrameMeta> readViewSpecs(const YAML::Node& root, const std::string& path) {
  const std::string where = "views '" + path + "'";
  if (!root.IsMap() || !root["views"]) throw InputError(where + ": expected a mapping with a 'views' list");
  for (const auto& kv : root)
    if (kv.first.as<std::string>() != "views")
      throw InputError(where + ": unknown key '" + kv.first.as<std::string>() + "' (known: views)");
  const YAML::Node list = root["views"];
  if (!list.IsSequence()) throw InputError(where + ": 'views' must be a list");
  std::map<std::string, FrameMeta> specs;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string at = where + ": views[" + std::to_string(i) + "]";
    if (!e.IsMap()) throw InputError(at + " must be a mapping");
    if (!e["file"]) throw InputError(at + ": 'file' is missing");
    const std::string file = scalar<std::string>(e["file"], at, "file");
    if (!specs.emplace(file, frameMetaFromYaml(e, at, {"file"})).second)
      throw InputError(at + ": file '" + file + "' is listed twice");
  }
  return specs;
}

}  // namespace

std::map<std::string, FrameMeta> loadViewSpecs(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path, "views");
  return core::wrongKindIsInputError("views '" + path + "'", [&] { return readViewSpecs(root, path); });
}

}  // namespace ropecage::sensing
