// ropecage/cloud/views.cpp — the views YAML and loading a list of view files.
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "ropecage/cloud/io.hpp"

namespace ropecage::cloud {

using core::InputError;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

template <class T>
T scalar(const YAML::Node& n, const std::string& where) {
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(where + " has the wrong type");
  }
}

}  // namespace

std::map<std::string, ViewSpec> loadViewSpecs(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError("views: cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw InputError("views: '" + path + "' is not valid YAML: " + e.what());
  }
  const std::string where = "views '" + path + "': ";
  if (!root.IsMap() || !root["views"]) throw InputError(where + "expected a mapping with a 'views' list");
  for (const auto& kv : root)
    if (kv.first.as<std::string>() != "views")
      throw InputError(where + "unknown key '" + kv.first.as<std::string>() + "' (known: views)");
  const YAML::Node list = root["views"];
  if (!list.IsSequence()) throw InputError(where + "'views' must be a list");
  std::map<std::string, ViewSpec> specs;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string at = where + "views[" + std::to_string(i) + "]";
    if (!e.IsMap()) throw InputError(at + " must be a mapping");
    const std::set<std::string> known{"file", "viewpoint", "intrinsics", "depth_scale"};
    for (const auto& kv : e) {
      const std::string k = kv.first.as<std::string>();
      if (!known.count(k))
        throw InputError(at + ": unknown key '" + k + "' (known: depth_scale, file, intrinsics, viewpoint)");
    }
    if (!e["file"]) throw InputError(at + ": 'file' is missing");
    const std::string file = scalar<std::string>(e["file"], at + ".file");
    ViewSpec spec;
    if (e["viewpoint"]) {
      const auto vp = scalar<std::vector<double>>(e["viewpoint"], at + ".viewpoint");
      if (vp.size() != 7) throw InputError(at + ".viewpoint must have 7 numbers: tx ty tz qw qx qy qz");
      const Eigen::Quaterniond q(vp[3], vp[4], vp[5], vp[6]);
      if (!(q.norm() > 1e-12) || !q.coeffs().allFinite() || !Vec3(vp[0], vp[1], vp[2]).allFinite())
        throw InputError(at + ".viewpoint is not a valid pose (zero or non-finite quaternion)");
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = q.normalized().toRotationMatrix();
      pose.translation() = Vec3(vp[0], vp[1], vp[2]);
      spec.sensor_pose = pose;
    }
    if (e["intrinsics"]) {
      const YAML::Node k = e["intrinsics"];
      if (!k.IsMap()) throw InputError(at + ".intrinsics must be a mapping");
      PinholeIntrinsics K;
      const std::set<std::string> kk{"width", "height", "fx", "fy", "cx", "cy"};
      for (const auto& kv : k) {
        const std::string name = kv.first.as<std::string>();
        if (!kk.count(name)) throw InputError(at + ".intrinsics: unknown key '" + name + "' (known: cx, cy, fx, fy, height, width)");
      }
      for (const char* key : {"width", "height", "fx", "fy", "cx", "cy"})
        if (!k[key]) throw InputError(at + ".intrinsics." + key + " is missing");
      K.width = scalar<int>(k["width"], at + ".intrinsics.width");
      K.height = scalar<int>(k["height"], at + ".intrinsics.height");
      K.fx = scalar<double>(k["fx"], at + ".intrinsics.fx");
      K.fy = scalar<double>(k["fy"], at + ".intrinsics.fy");
      K.cx = scalar<double>(k["cx"], at + ".intrinsics.cx");
      K.cy = scalar<double>(k["cy"], at + ".intrinsics.cy");
      if (K.width <= 0 || K.height <= 0 || !(K.fx > 0) || !(K.fy > 0))
        throw InputError(at + ".intrinsics: width, height, fx, fy must be > 0");
      spec.intrinsics = K;
    }
    if (e["depth_scale"]) {
      spec.depth_scale = scalar<double>(e["depth_scale"], at + ".depth_scale");
      if (!(spec.depth_scale > 0)) throw InputError(at + ".depth_scale must be > 0");
    }
    if (!specs.emplace(file, spec).second) throw InputError(at + ": file '" + file + "' is listed twice");
  }
  return specs;
}

std::vector<View> loadViews(const std::vector<std::string>& paths, const std::string& views_yaml) {
  if (paths.empty()) throw InputError("no view files given");
  std::map<std::string, ViewSpec> specs;
  if (!views_yaml.empty()) specs = loadViewSpecs(views_yaml);
  auto find = [&](const std::string& path) -> const ViewSpec* {
    auto it = specs.find(path);
    if (it == specs.end()) it = specs.find(std::filesystem::path(path).filename().string());
    return it == specs.end() ? nullptr : &it->second;
  };
  std::vector<View> views;
  for (const std::string& path : paths) {
    const std::string ext = lowerExtension(path);
    const ViewSpec* spec = find(path);
    if (ext == ".pcd") {
      View v = loadPcd(path);
      if (spec && spec->sensor_pose) v.sensor_pose = *spec->sensor_pose;
      views.push_back(std::move(v));
    } else if (ext == ".ply") {
      if (!spec || !spec->sensor_pose)
        throw InputError("point cloud '" + path + "': a PLY view needs its viewpoint in the views YAML" +
                         (views_yaml.empty() ? " (none given)" : " '" + views_yaml + "'"));
      views.push_back(loadPly(path, *spec->sensor_pose));
    } else if (ext == ".png") {
      if (!spec || !spec->sensor_pose || !spec->intrinsics)
        throw InputError("depth image '" + path + "': needs its viewpoint and intrinsics in the views YAML" +
                         (views_yaml.empty() ? " (none given)" : " '" + views_yaml + "'"));
      views.push_back(depthToView(loadDepthPng(path, spec->depth_scale), *spec->intrinsics, *spec->sensor_pose, path));
    } else {
      throw InputError("view '" + path + "': unknown extension '" + ext + "' (known: .pcd, .ply, .png)");
    }
  }
  return views;
}

}  // namespace ropecage::cloud
