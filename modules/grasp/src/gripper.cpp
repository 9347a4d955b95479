#include "ropecage/grasp/gripper.hpp"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace ropecage::grasp {

using core::InputError;

namespace {

std::string num(double x) {
  std::ostringstream o;
  o << std::setprecision(6) << x;
  return o.str();
}

void requirePositive(double x, const std::string& key) {
  if (!std::isfinite(x)) throw InputError("gripper: '" + key + "' must be finite (got " + num(x) + ")");
  if (!(x > 0)) throw InputError("gripper: '" + key + "' must be > 0 (got " + num(x) + ")");
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  return "null";
}

/// One mapping of the file: every key required, unknown keys rejected.
class Section {
 public:
  /// Unknown keys are rejected first (a misspelt key is reported as unknown, not as the key it misses).
  Section(const YAML::Node& root, const std::string& name, const std::set<std::string>& keys) : name_(name) {
    const YAML::Node n = root[name];
    if (!n) throw InputError("gripper: missing key '" + name + "'");
    if (!n.IsMap()) throw InputError("gripper: '" + name + "' must be a mapping (got " + describe(n) + ")");
    node_ = n;
    rejectUnknown(node_, keys, name_ + ".");
  }
  double number(const std::string& key) {
    const YAML::Node n = at(key);
    try {
      if (n.IsScalar()) return n.as<double>();
    } catch (const YAML::Exception&) {
    }
    throw InputError("gripper: '" + name_ + "." + key + "' must be a number (got " + describe(n) + ")");
  }
  int integer(const std::string& key) {
    const YAML::Node n = at(key);
    try {
      if (n.IsScalar()) return n.as<int>();
    } catch (const YAML::Exception&) {
    }
    throw InputError("gripper: '" + name_ + "." + key + "' must be an integer (got " + describe(n) + ")");
  }
  static void rejectUnknown(const YAML::Node& node, const std::set<std::string>& known, const std::string& prefix) {
    for (const auto& kv : node) {
      const std::string k = kv.first.as<std::string>();
      if (known.count(k)) continue;
      std::string list;
      for (const auto& x : known) list += (list.empty() ? "" : ", ") + x;
      throw InputError("gripper: unknown key '" + prefix + k + "' (known: " + list + ")");
    }
  }

 private:
  YAML::Node at(const std::string& key) {
    const YAML::Node n = node_[key];
    if (!n) throw InputError("gripper: missing key '" + name_ + "." + key + "'");
    return n;
  }
  std::string name_;
  YAML::Node node_;
};

GripperModel fromNode(const YAML::Node& root, const std::string& source) {
  if (!root || root.IsNull()) throw InputError("gripper: '" + source + "' is empty");
  if (!root.IsMap()) throw InputError("gripper: '" + source + "' must be a mapping (name, palm, finger, thresholds)");
  Section::rejectUnknown(root, {"name", "palm", "finger", "thresholds"}, "");
  GripperModel g;
  const YAML::Node name = root["name"];
  if (!name) throw InputError("gripper: missing key 'name'");
  if (!name.IsScalar()) throw InputError("gripper: 'name' must be a string (got " + describe(name) + ")");
  g.name = name.Scalar();
  Section palm(root, "palm", {"x", "y", "z"});
  g.palm.x = palm.number("x");
  g.palm.y = palm.number("y");
  g.palm.z = palm.number("z");
  Section finger(root, "finger", {"length", "width", "thickness", "max_opening", "curl"});
  g.finger.length = finger.number("length");
  g.finger.width = finger.number("width");
  g.finger.thickness = finger.number("thickness");
  g.finger.max_opening = finger.number("max_opening");
  g.finger.curl = finger.number("curl");
  Section th(root, "thresholds", {"tau_g", "tau_f", "tau_tip", "samples_per_ring"});
  g.thresholds.tau_g = th.number("tau_g");
  g.thresholds.tau_f = th.number("tau_f");
  g.thresholds.tau_tip = th.number("tau_tip");
  g.thresholds.samples_per_ring = th.integer("samples_per_ring");
  validateGripper(g);
  return g;
}

}  // namespace

void validateGripper(const GripperModel& g) {
  if (g.name.empty()) throw InputError("gripper: 'name' must not be empty");
  requirePositive(g.palm.x, "palm.x");
  requirePositive(g.palm.y, "palm.y");
  requirePositive(g.palm.z, "palm.z");
  requirePositive(g.finger.length, "finger.length");
  requirePositive(g.finger.width, "finger.width");
  requirePositive(g.finger.thickness, "finger.thickness");
  requirePositive(g.finger.max_opening, "finger.max_opening");
  requirePositive(g.finger.curl, "finger.curl");
  requirePositive(g.thresholds.tau_g, "thresholds.tau_g");
  requirePositive(g.thresholds.tau_f, "thresholds.tau_f");
  requirePositive(g.thresholds.tau_tip, "thresholds.tau_tip");
  if (!(g.thresholds.tau_f < g.finger.length))
    throw InputError("gripper: 'thresholds.tau_f' (" + num(g.thresholds.tau_f) + ") must be smaller than 'finger.length' (" +
                     num(g.finger.length) + ")");
  if (g.thresholds.samples_per_ring < 3)
    throw InputError("gripper: 'thresholds.samples_per_ring' must be >= 3 (got " +
                     std::to_string(g.thresholds.samples_per_ring) + ")");
}

GripperModel gripperFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError("gripper: '" + source + "' is not valid YAML: " + e.what());
  }
  return fromNode(root, source);
}

GripperModel loadGripper(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError("gripper: cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw InputError("gripper: '" + path + "' is not valid YAML: " + e.what());
  }
  return fromNode(root, path);
}

}  // namespace ropecage::grasp
