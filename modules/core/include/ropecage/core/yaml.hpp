// ropecage/core/yaml.hpp — strict reading of YAML configuration files:
// typed keys per section, unknown keys and wrong types rejected with the
// key's name. Header-only; users link yaml-cpp.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

/// Loads a YAML file; InputError "<what>: cannot read 'path'" or
/// "<what>: 'path' is not valid YAML: …".
inline YAML::Node loadYamlFile(const std::string& path, const std::string& what = "config") {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(what + ": cannot read '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw InputError(what + ": '" + path + "' is not valid YAML: " + e.what());
  }
}

/// read() with a last net under it: a yaml-cpp error that escapes every
/// reader's own checks (a node of the wrong kind nobody names, e.g. a key
/// that is not a scalar) is the file's fault, so it becomes an InputError
/// "<what> has a value of the wrong kind: <yaml-cpp's message>" (the YAML
/// readers' fuzz findings, fuzz/regress/yaml/found_*).
template <class Read>
auto wrongKindIsInputError(const std::string& what, Read&& read) -> decltype(read()) {
  try {
    return read();
  } catch (const YAML::Exception& e) {
    throw InputError(what + " has a value of the wrong kind: " + e.what());
  }
}

/// Typed keys of one YAML section (`root[name]`, a mapping or absent/empty);
/// finish() rejects keys nobody asked for, listing the known ones.
class YamlSection {
 public:
  YamlSection(const YAML::Node& root, const std::string& name) : name_(name) {
    if (root && root[name] && !root[name].IsNull()) {
      node_ = root[name];
      if (!node_.IsMap()) throw InputError("config: '" + name + "' must be a mapping");
    }
  }
  /// Reads `key` into `value` when present; keeps `value` otherwise.
  template <class T>
  void get(const std::string& key, T& value) {
    known_.insert(key);
    if (!node_ || !node_[key]) return;
    try {
      value = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw InputError("config: '" + name_ + "." + key + "' has the wrong type");
    }
  }
  /// Reads a 3-vector written as [x, y, z].
  void getVec(const std::string& key, Vec3& value) {
    known_.insert(key);
    if (!node_ || !node_[key]) return;
    std::vector<double> v;
    try {
      v = node_[key].as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      throw InputError("config: '" + name_ + "." + key + "' has the wrong type (expected [x, y, z])");
    }
    if (v.size() != 3) throw InputError("config: '" + name_ + "." + key + "' must have 3 numbers");
    value = Vec3(v[0], v[1], v[2]);
  }
  void finish() const {
    if (!node_) return;
    for (const auto& kv : node_) {
      const std::string k = kv.first.as<std::string>();
      if (!known_.count(k)) {
        std::string list;
        for (const auto& x : known_) list += (list.empty() ? "" : ", ") + x;
        throw InputError("config: unknown key '" + name_ + "." + k + "' (known: " + list + ")");
      }
    }
  }

 private:
  std::string name_;
  YAML::Node node_;
  std::set<std::string> known_;
};

}  // namespace ropecage::core
