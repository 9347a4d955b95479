// Private: strict reading of gripper YAML mappings (every key required,
// unknown keys rejected with the known ones, wrong types named) and the
// value checks shared by the gripper kinds. Messages start with "gripper: "
// and name the key as written in the file ("finger.curl").
#pragma once

#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/mesh.hpp"

namespace ropecage::grasp::detail {

/// Six significant digits, for messages about configuration values.
std::string num(double x);
/// Three significant digits, for rejection reasons ("needs opening 0.05 m").
std::string num3(double x);
/// "'3'", "a sequence", "a mapping", "null".
std::string describe(const YAML::Node& node);
/// Throws unless some key of `node` is not in `known`: "gripper: unknown key 'prefix' + k (known: …)".
void rejectUnknown(const YAML::Node& node, const std::set<std::string>& known, const std::string& prefix);

/// One mapping of the file, `root[name]`: required, a mapping, only `keys`.
class Keys {
 public:
  Keys(const YAML::Node& root, const std::string& name, const std::set<std::string>& keys);
  double number(const std::string& key) const;
  int integer(const std::string& key) const;

 private:
  YAML::Node at(const std::string& key) const;
  std::string name_;
  YAML::Node node_;
};

/// Throws "gripper: 'key' must be finite (got inf)" / "… must be > 0 (got 0)".
void requirePositive(double x, const std::string& key);
/// Throws "gripper: 'key' must be finite and >= 0 (got -1)".
void requireNonNegative(double x, const std::string& key);
/// Throws "gripper: 'key' must be in [lo, hi] (got x)".
void requireRange(double x, double lo, double hi, const std::string& key);

}  // namespace ropecage::grasp::detail
