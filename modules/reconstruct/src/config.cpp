// ropecage/reconstruct/config.cpp — configs/reconstruct.yaml.
#include <set>
#include <tuple>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/plugin.hpp"
#include "ropecage/core/yaml.hpp"

#include "ropecage/reconstruct/reconstruct.hpp"

namespace ropecage::reconstruct {

using core::InputError;

namespace {

using Section = core::YamlSection;

ReconstructOptions readReconstructOptions(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path);
  ReconstructOptions o;
  if (!root || root.IsNull()) return o;
  if (!root.IsMap()) throw InputError("config: '" + path + "' must be a mapping of sections");
  const std::set<std::string> sections{"cloud",   "crop",     "voxel",    "outliers",  "plane",  "workspace",
                                       "cluster", "target",   "normals",  "complete",  "poisson", "trim",
                                       "component", "repair", "cut",      "wrap",      "plugins"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!sections.count(k)) {
      std::string list;
      for (const auto& s : sections) list += (list.empty() ? "" : ", ") + s;
      throw InputError("config: unknown section '" + k + "' (known: " + list + ")");
    }
  }
  core::addConfigPlugins(root["plugins"], path);  // extra plugin files, before the back-end is looked up
  auto& cl = o.cloud;
  Section s_cloud(root, "cloud");
  if (root["cloud"] && root["cloud"].IsMap() && root["cloud"]["up"]) cl.up_given = true;  // an override
  s_cloud.getVec("up", cl.up);
  s_cloud.get("min_points", cl.min_points);
  s_cloud.get("fill_missing_depth", cl.fill_missing_depth);
  s_cloud.finish();
  Section crop(root, "crop");
  crop.get("enabled", cl.crop.enabled);
  crop.getVec("min", cl.crop.min);
  crop.getVec("max", cl.crop.max);
  crop.finish();
  Section voxel(root, "voxel");
  voxel.get("leaf_size", cl.voxel_leaf);
  voxel.finish();
  Section outliers(root, "outliers");
  outliers.get("mean_k", cl.outlier_mean_k);
  outliers.get("std_mul", cl.outlier_std_mul);
  outliers.finish();
  Section plane(root, "plane");
  plane.get("enabled", cl.plane.enabled);
  plane.get("distance_threshold", cl.plane.distance_threshold);
  plane.get("max_iterations", cl.plane.max_iterations);
  plane.get("max_angle_deg", cl.plane.max_angle_deg);
  plane.get("min_inliers", cl.plane.min_inliers);
  plane.get("min_inlier_fraction", cl.plane.min_inlier_fraction);
  plane.get("max_planes", cl.plane.max_planes);
  plane.get("search_leaf", cl.plane.search_leaf);
  plane.get("contact_height", cl.plane.contact_height);
  plane.get("max_below_fraction", cl.plane.max_below_fraction);
  plane.get("min_support_ratio", cl.plane.min_support_ratio);
  plane.finish();
  Section ws(root, "workspace");
  ws.get("footprint", cl.workspace.footprint);
  ws.get("max_height", cl.workspace.max_height);
  ws.finish();
  Section cluster(root, "cluster");
  cluster.get("tolerance", cl.cluster.tolerance);
  cluster.get("min_size", cl.cluster.min_size);
  cluster.get("max_size", cl.cluster.max_size);
  cluster.get("min_extent", cl.cluster.min_extent);
  cluster.get("max_extent", cl.cluster.max_extent);
  cluster.finish();
  Section target(root, "target");
  target.get("choice", cl.target);
  target.get("index", cl.target_index);
  target.finish();
  Section normals(root, "normals");
  normals.get("k", cl.normals.k);
  normals.get("threads", cl.normals.threads);
  normals.finish();
  // `backend` names the back-end; its factory validates the other keys.
  std::tie(o.backend, o.backend_options) = readBackendSection(root["poisson"], "poisson");
  Section complete(root, "complete");
  complete.get("mode", o.complete.mode);
  complete.get("silhouette_fraction", o.complete.silhouette_fraction);
  complete.get("min_half_depth", o.complete.min_half_depth);
  complete.finish();
  Section trim(root, "trim");
  trim.get("density_quantile", o.trim.density_quantile);
  trim.get("max_distance_spacing", o.trim.max_distance_spacing);
  trim.finish();
  Section component(root, "component");
  component.get("keep_object", o.keep_object_component);
  component.get("topology_retries", o.topology_retries);
  component.get("poisson_cell_spacing", o.poisson_cell_spacing);
  component.finish();
  Section repair(root, "repair");
  repair.get("fill_holes", o.repair.fill_holes);
  repair.get("fair_holes", o.repair.fair_holes);
  repair.get("max_hole_edges", o.repair.max_hole_edges);
  repair.finish();
  Section cut(root, "cut");
  cut.get("enabled", o.cut.enabled);
  cut.get("offset", o.cut.offset);
  cut.finish();
  Section wrap(root, "wrap");
  wrap.get("mode", o.wrap.mode);
  wrap.get("alpha_spacing", o.wrap.alpha_spacing);
  wrap.get("offset_spacing", o.wrap.offset_spacing);
  wrap.get("on_self_intersection", o.wrap.on_self_intersection);
  wrap.get("below_points", o.wrap.below_points);
  wrap.finish();
  validateOptions(o);
  return o;
}

}  // namespace

ReconstructOptions loadReconstructOptions(const std::string& path) {
  return core::wrongKindIsInputError("config: '" + path + "'", [&] { return readReconstructOptions(path); });
}

}  // namespace ropecage::reconstruct
