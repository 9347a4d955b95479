// Loading a list of view files.
#include "ropecage/sensing/views.hpp"

#include <filesystem>

#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/depth_png.hpp"
#include "ropecage/sensing/pcd.hpp"
#include "ropecage/sensing/ply_cloud.hpp"

namespace ropecage::sensing {

using core::InputError;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

void applyFrameMeta(View& view, const FrameMeta& meta) {
  if (meta.sensor_pose) view.sensor_pose = *meta.sensor_pose;
  if (meta.utime) view.utime = *meta.utime;
  if (meta.seq) view.seq = *meta.seq;
  if (meta.frame_name) view.frame_name = *meta.frame_name;
}

std::vector<View> loadViews(const std::vector<std::string>& paths, const std::string& views_yaml) {
  if (paths.empty()) throw InputError("no view files given");
  std::map<std::string, FrameMeta> specs;
  if (!views_yaml.empty()) specs = loadViewSpecs(views_yaml);
  auto find = [&](const std::string& path) -> const FrameMeta* {
    auto it = specs.find(path);
    if (it == specs.end()) it = specs.find(std::filesystem::path(path).filename().string());
    return it == specs.end() ? nullptr : &it->second;
  };
  const std::string in_yaml = views_yaml.empty() ? " (no views file given)" : " '" + views_yaml + "'";
  std::vector<View> views;
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string& path = paths[i];
    const std::string ext = lowerExtension(path);
    const FrameMeta* spec = find(path);
    View v;
    if (ext == ".pcd") {
      v = readPcd(path);
    } else if (ext == ".ply") {
      if (!spec || !spec->sensor_pose)
        throw InputError(path + ": a PLY view needs its sensor_pose in the views file" + in_yaml);
      v = readPlyCloud(path);
    } else if (ext == ".png") {
      if (!spec || !spec->sensor_pose || !spec->intrinsics)
        throw InputError(path + ": a depth PNG needs its sensor_pose and intrinsics in the views file" + in_yaml);
      DepthFrame f = readDepthPng(path, *spec->intrinsics, spec->depth_scale.value_or(0.001));
      f.sensor_pose = *spec->sensor_pose;
      v = backProject(f, path);
    } else {
      throw InputError(path + ": unknown view extension '" + ext + "' (known: .pcd, .ply, .png)");
    }
    v.name = path;
    v.seq = static_cast<std::int64_t>(i);
    if (spec) applyFrameMeta(v, *spec);
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace ropecage::sensing
