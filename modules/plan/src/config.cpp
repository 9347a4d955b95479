#include "ropecage/plan/config.hpp"

#include <set>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/plugin.hpp"
#include "ropecage/core/yaml.hpp"

namespace ropecage::plan {

using core::InputError;
using Section = core::YamlSection;

namespace {

PlanConfig readPlanConfig(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path);
  PlanConfig c;
  if (!root || root.IsNull()) return c;
  if (!root.IsMap()) throw InputError("config: '" + path + "' must be a mapping of sections");
  const std::set<std::string> sections{"load",   "repair",   "field",     "rings",  "stretch",
                                       "caging", "homology", "stability", "plugins"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!sections.count(k))
      throw InputError("config: unknown section '" + k + "' (known: caging, field, homology, load, plugins, repair, rings, stability, stretch)");
  }
  core::addConfigPlugins(root["plugins"], path);  // extra plugin files, relative to the config
  Section load(root, "load");
  load.get("weld", c.load.weld);
  load.get("weld_tolerance", c.load.weld_tolerance);
  load.finish();
  Section repair(root, "repair");
  repair.get("fill_holes", c.repair.fill_holes);
  repair.get("fair_holes", c.repair.fair_holes);
  repair.get("max_hole_edges", c.repair.max_hole_edges);
  repair.get("keep_largest_component_only", c.repair.keep_largest_component_only);
  repair.finish();
  auto& p = c.planner;
  p.field = topology::readFieldOptions(root["field"]);  // method, ground_tolerance, the solver's own keys
  Section rings(root, "rings");
  rings.get("isovalues", p.isovalues);
  rings.get("missed_branches", p.missed_branches);
  rings.get("merge_tolerance", p.merge_tolerance);
  rings.get("early_merge", p.early_merge);
  rings.get("early_sweep", p.early_sweep);
  rings.get("threads", p.threads);
  rings.get("progress_faces", p.progress_faces);
  rings.get("coarse_above_faces", p.coarse.above_faces);
  rings.get("coarse_faces", p.coarse.faces);
  rings.finish();
  Section homology(root, "homology");
  homology.get("enabled", p.homology.enabled);
  homology.get("classes_per_genus", p.homology.classes_per_genus);
  homology.get("loops_per_class", p.homology.loops_per_class);
  homology.get("max_linking", p.homology.max_linking);
  homology.get("roots", p.homology.roots);
  homology.get("roots_per_genus", p.homology.roots_per_genus);
  homology.get("root_budget", p.homology.root_budget);
  homology.get("root_spacing", p.homology.root_spacing);
  homology.get("explore_rows", p.homology.explore_rows);
  homology.get("push_fraction", p.homology.push_fraction);
  homology.finish();
  Section stability(root, "stability");
  stability.get("enabled", p.stability.enabled);
  stability.get("length_tolerance", p.stability.length_tolerance);
  stability.get("max_descents", p.stability.max_descents);
  stability.finish();
  Section stretch(root, "stretch");
  stretch.get("angle_tolerance", p.stretch.angle_tolerance);
  stretch.get("max_rounds", p.stretch.max_rounds);
  stretch.get("bisection_iterations", p.stretch.bisection_iterations);
  stretch.get("collapse_length", p.stretch.collapse_length);
  stretch.finish();
  Section caging(root, "caging");
  caging.get("sweep_levels", p.caging.sweep_levels);
  caging.get("min_escape_margin", p.caging.min_escape_margin);
  caging.finish();
  if (!(c.load.weld_tolerance >= 0)) throw InputError("config: 'load.weld_tolerance' must be >= 0");
  if (c.repair.max_hole_edges < 3 || c.repair.max_hole_edges > 1000000)
    throw InputError("config: 'repair.max_hole_edges' must be in [3, 1000000] (got " +
                     std::to_string(c.repair.max_hole_edges) + ")");
  rings::validateOptions(p);
  return c;
}

}  // namespace

// fuzz/regress/yaml/found_key_not_scalar_plan.yaml: a section key that is not a scalar.
PlanConfig loadPlanConfig(const std::string& path) {
  return core::wrongKindIsInputError("config: '" + path + "'", [&] { return readPlanConfig(path); });
}

}  // namespace ropecage::plan
