#include "ropecage/grasp/gripper.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/yaml.hpp"
#include "ropecage/grasp/rope.hpp"
#include "ropecage/grasp/soft_two_finger.hpp"
#include "yaml_keys.hpp"

namespace ropecage::grasp {

using core::InputError;

namespace detail {

std::string num(double x) {
  std::ostringstream o;
  o << std::setprecision(6) << x;
  return o.str();
}

std::string num3(double x) {
  std::ostringstream o;
  o << std::setprecision(3) << x;
  return o.str();
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "null";
}

void rejectUnknown(const YAML::Node& node, const std::set<std::string>& known, const std::string& prefix) {
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    if (known.count(k)) continue;
    std::string list;
    for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
    throw InputError("gripper: unknown key '" + prefix + k + "' (known: " + list + ")");
  }
}

// Unknown keys are rejected first (a misspelt key is reported as unknown, not as the key it misses).
Keys::Keys(const YAML::Node& root, const std::string& name, const std::set<std::string>& keys) : name_(name) {
  const YAML::Node n = root[name];
  if (!n) throw InputError("gripper: missing key '" + name + "'");
  if (!n.IsMap()) throw InputError("gripper: '" + name + "' must be a mapping (got " + describe(n) + ")");
  node_ = n;
  rejectUnknown(node_, keys, name_ + ".");
}

YAML::Node Keys::at(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n) throw InputError("gripper: missing key '" + name_ + "." + key + "'");
  return n;
}

double Keys::number(const std::string& key) const {
  const YAML::Node n = at(key);
  try {
    if (n.IsScalar()) return n.as<double>();
  } catch (const YAML::Exception&) {
  }
  throw InputError("gripper: '" + name_ + "." + key + "' must be a number (got " + describe(n) + ")");
}

int Keys::integer(const std::string& key) const {
  const YAML::Node n = at(key);
  try {
    if (n.IsScalar()) return n.as<int>();
  } catch (const YAML::Exception&) {
  }
  throw InputError("gripper: '" + name_ + "." + key + "' must be an integer (got " + describe(n) + ")");
}

void requirePositive(double x, const std::string& key) {
  if (!std::isfinite(x)) throw InputError("gripper: '" + key + "' must be finite (got " + num(x) + ")");
  if (!(x > 0)) throw InputError("gripper: '" + key + "' must be > 0 (got " + num(x) + ")");
}

void requireNonNegative(double x, const std::string& key) {
  if (!std::isfinite(x) || x < 0) throw InputError("gripper: '" + key + "' must be finite and >= 0 (got " + num(x) + ")");
}

void requireRange(double x, double lo, double hi, const std::string& key) {
  if (!(x >= lo && x <= hi))
    throw InputError("gripper: '" + key + "' must be in [" + num(lo) + ", " + num(hi) + "] (got " + num(x) + ")");
}

}  // namespace detail

GripperModel::GripperModel()
    : hand(gripperModels().createWithOwnErrors("soft_two_finger", detail::softTwoFingerYaml(SoftTwoFingerParams{}))) {}

void validateGripper(const GripperModel& g) {
  using namespace detail;
  if (g.name.empty()) throw InputError("gripper: 'name' must not be empty");
  if (!g.hand) throw InputError("gripper: no hand model");
  const auto& p = g.placement;
  if (p.samples_per_ring < 3 || p.samples_per_ring > 1024)
    throw InputError("gripper: 'placement.samples_per_ring' must be in [3, 1024] (got " +
                     std::to_string(p.samples_per_ring) + ")");
  requireNonNegative(p.min_standoff, "placement.min_standoff");
  requirePositive(p.standoff_step, "placement.standoff_step");
  requireNonNegative(p.max_standoff, "placement.max_standoff");
  if (p.max_standoff < p.min_standoff)
    throw InputError("gripper: 'placement.max_standoff' (" + num(p.max_standoff) +
                     ") must be >= 'placement.min_standoff' (" + num(p.min_standoff) + ")");
  if ((p.max_standoff - p.min_standoff) / p.standoff_step > 256)
    throw InputError("gripper: 'placement.max_standoff' − 'placement.min_standoff' must be at most 256 × "
                     "'placement.standoff_step' (got " +
                     num((p.max_standoff - p.min_standoff) / p.standoff_step) + " steps)");
  requireRange(g.reach.max_approach_up_deg, -90, 90, "reach.max_approach_up_deg");
  requirePositive(g.reach.wrist_radius, "reach.wrist_radius");
  requirePositive(g.reach.wrist_length, "reach.wrist_length");
  requireNonNegative(g.ranking.nms_distance, "ranking.nms_distance");
  requireRange(g.ranking.nms_angle_deg, 0, 180, "ranking.nms_angle_deg");
}

core::Registry<Gripper>& gripperModels() {
  // Never destroyed: plugins' factories live in it until the process ends.
  static auto* registry = new core::Registry<Gripper>(
      "gripper_model", {{"soft_two_finger", "ropecage_grippers.so"}, {"rope", "ropecage_grippers.so"}});
  return *registry;
}

const std::set<std::string>& gripperCommonKeys() {
  static const std::set<std::string> keys{"type", "name", "placement", "reach", "ranking"};
  return keys;
}

namespace {

GripperModel fromNode(const YAML::Node& root, const std::string& source) {
  using namespace detail;
  if (!root || root.IsNull()) throw InputError("gripper: '" + source + "' is empty");
  if (!root.IsMap())
    throw InputError("gripper: '" + source + "' must be a mapping (type, name, placement, reach, ranking, …)");
  auto kinds = [] {
    std::string list;
    for (const auto& e : gripperModels().entries()) list += (list.empty() ? "" : ", ") + e.name;
    return list;
  };
  const YAML::Node type = root["type"];
  if (!type) throw InputError("gripper: missing key 'type' (one of: " + kinds() + ")");
  if (!type.IsScalar()) throw InputError("gripper: 'type' must be a string (got " + describe(type) + ")");
  if (!gripperModels().contains(type.Scalar()))
    throw InputError("gripper: unknown type '" + type.Scalar() + "' (known: " + kinds() + ")");
  // The kind's own keys (it rejects the ones it does not know).
  YAML::Node own(YAML::NodeType::Map);
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (!gripperCommonKeys().count(k)) own[k] = kv.second;
  }
  GripperModel g;
  const YAML::Node name = root["name"];
  if (!name) throw InputError("gripper: missing key 'name'");
  if (!name.IsScalar()) throw InputError("gripper: 'name' must be a string (got " + describe(name) + ")");
  g.name = name.Scalar();
  const Keys placement(root, "placement", {"samples_per_ring", "min_standoff", "standoff_step", "max_standoff"});
  g.placement.samples_per_ring = placement.integer("samples_per_ring");
  g.placement.min_standoff = placement.number("min_standoff");
  g.placement.standoff_step = placement.number("standoff_step");
  g.placement.max_standoff = placement.number("max_standoff");
  const Keys reach(root, "reach", {"max_approach_up_deg", "wrist_radius", "wrist_length"});
  g.reach.max_approach_up_deg = reach.number("max_approach_up_deg");
  g.reach.wrist_radius = reach.number("wrist_radius");
  g.reach.wrist_length = reach.number("wrist_length");
  const Keys ranking(root, "ranking", {"nms_distance", "nms_angle_deg"});
  g.ranking.nms_distance = ranking.number("nms_distance");
  g.ranking.nms_angle_deg = ranking.number("nms_angle_deg");
  g.hand = gripperModels().createWithOwnErrors(type.Scalar(), own);
  validateGripper(g);
  return g;
}

}  // namespace

GripperModel gripperFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("gripper: '" + source + "' is not valid YAML: " + e.what());
  }
  return core::wrongKindIsInputError("gripper: '" + source + "'", [&] { return fromNode(root, source); });
}

GripperModel loadGripper(const std::string& path) {
  const YAML::Node root = core::loadYamlFile(path, "gripper");
  return core::wrongKindIsInputError("gripper: '" + path + "'", [&] { return fromNode(root, path); });
}

}  // namespace ropecage::grasp
