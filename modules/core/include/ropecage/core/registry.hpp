// ropecage/core/registry.hpp — one registry of named back-end factories per
// swappable family ("field_solver", "reconstructor", …), filled by plugins.
//
// A stage interface owns one Registry<Interface>; plugins (shared libraries
// loaded with dlopen, ropecage/core/plugin.hpp) register factories into it
// under a name; configuration picks one by name and hands the factory the
// back-end's own YAML options node, which the factory validates (OptionReader:
// unknown keys rejected with the key's name). No central enum: a new back-end
// is a new plugin, nothing else changes (docs/plugins.md).
//
// Lookup of a name that is not registered yet (create(), contains() do not
// load anything for names that are):
//   1. the family's in-tree plugin that provides it (the `in_tree` map given
//      to the constructor: name → plugin file in <dir of libropecage_core.so>/
//      ropecage/plugins/), loaded on first use only, so a process that never
//      asks for a Poisson back-end never opens the Poisson plugins;
//   2. the extra plugins: files given by a config's `plugins:` list and by
//      ROPECAGE_PLUGIN_PATH (core::addPluginPath, plugin.hpp);
//   3. every in-tree plugin of the family — then, still unknown, InputError
//      "<family>: unknown back-end 'x' (known: a (from /…/file.so), b (…))".
// Every entry records where it came from: the plugin file, or "built in" for
// a factory added by the process itself. Thread-safe: lookups, additions and
// plugin loading may run from several threads.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

class PluginRegistrar;

/// One registered back-end: its name and where it came from.
struct RegistryEntry {
  std::string name;
  std::string origin;  ///< absolute path of the plugin file, or "built in"
};

/// The part of a registry that does not depend on the interface: its family
/// name, its in-tree plugins, the entries and the lookup protocol above.
class RegistryBase {
 public:
  /// `family` names the registry in messages ("reconstructor"); `in_tree`
  /// maps each in-tree back-end name to the file name of its plugin in the
  /// in-tree plugin directory (e.g. {"pcl_poisson", "ropecage_pcl_poisson.so"}).
  RegistryBase(std::string family, std::map<std::string, std::string> in_tree);
  virtual ~RegistryBase();
  RegistryBase(const RegistryBase&) = delete;
  RegistryBase& operator=(const RegistryBase&) = delete;

  const std::string& family() const { return family_; }
  /// True when `name` is registered, after trying the lookup steps 1–2.
  bool contains(const std::string& name) const;
  /// Names registered so far (no loading), sorted.
  std::vector<std::string> names() const;
  /// Every entry after loading all in-tree and extra plugins of the family, sorted by name.
  std::vector<RegistryEntry> entries() const;
  /// The in-tree back-ends of this family and their plugin files.
  const std::map<std::string, std::string>& inTreePlugins() const { return in_tree_; }

 protected:
  /// The factory registered as `name` (type-erased), after the lookup steps;
  /// throws InputError listing the known names and their origins.
  std::shared_ptr<const void> find(const std::string& name) const;
  /// Adds an entry; throws std::logic_error on a duplicate name, naming both origins.
  void insert(const std::string& name, const std::string& origin, std::shared_ptr<const void> factory);

 private:
  friend class PluginRegistrar;
  struct Slot {
    std::string origin;
    std::shared_ptr<const void> factory;
  };
  std::shared_ptr<const void> lookup(const std::string& name) const;
  std::string originOf(const std::string& name) const;  ///< "" when not registered
  std::string knownList() const;

  std::string family_;
  std::map<std::string, std::string> in_tree_;
  mutable std::mutex mutex_;
  std::map<std::string, Slot> slots_;
};

/// The registry of one family of back-ends implementing `Interface`.
/// A factory gets the back-end's own options (a YAML mapping, or a null node
/// for "all defaults"), validates them and returns the back-end; it throws
/// InputError naming the key on a bad option.
template <class Interface>
class Registry : public RegistryBase {
 public:
  using Factory = std::function<std::unique_ptr<Interface>(const YAML::Node& options)>;
  using RegistryBase::RegistryBase;

  /// Registers `factory` under `name` from the process itself (origin
  /// "built in"; plugins register through PluginRegistrar instead). Throws
  /// std::logic_error when the name is taken.
  void add(const std::string& name, Factory factory, const std::string& origin = "built in") {
    insert(name, origin, std::make_shared<const Factory>(std::move(factory)));
  }

  /// Creates the back-end `name` with `options` (lookup steps above). Throws
  /// InputError for an unknown name (listing the known ones) and for bad
  /// options: "<context>: <family> '<name>': <the factory's message>"
  /// (`context`, e.g. "config: poisson", is left out when empty).
  std::unique_ptr<Interface> create(const std::string& name, const YAML::Node& options = YAML::Node(),
                                    const std::string& context = "") const {
    const auto factory = std::static_pointer_cast<const Factory>(find(name));
    std::unique_ptr<Interface> made;
    try {
      made = (*factory)(options);
    } catch (const InputError& e) {
      throw InputError((context.empty() ? "" : context + ": ") + family() + " '" + name + "': " + e.what());
    }
    if (!made) throw std::logic_error(family() + " '" + name + "': the factory returned no back-end");
    return made;
  }
  /// The same, but the factory's InputError passes through unchanged: for
  /// families whose factories word their messages in the terms of the file
  /// they read (a gripper file's "gripper: 'finger.width' must be > 0").
  std::unique_ptr<Interface> createWithOwnErrors(const std::string& name, const YAML::Node& options) const {
    const auto factory = std::static_pointer_cast<const Factory>(find(name));
    std::unique_ptr<Interface> made = (*factory)(options);
    if (!made) throw std::logic_error(family() + " '" + name + "': the factory returned no back-end");
    return made;
  }
};

/// Strict reader of a back-end's own options, for factories: typed keys;
/// unknown keys, wrong types and bad values rejected with the key's name.
///
///   core::OptionReader r(options);
///   r.get("depth", o.depth);
///   r.finish();                      // "unknown key 'dept' (known: depth, …)"
///   r.check("depth", o.depth >= 1 && o.depth <= 12, "must be in [1, 12]", o.depth);
///
/// A null or absent node means "all defaults". Reads the node once, so
/// factories may run from several threads on the same options node.
class OptionReader {
 public:
  /// Throws InputError "options must be a mapping of keys (got …)" for a
  /// scalar or a sequence.
  explicit OptionReader(const YAML::Node& options) {
    if (!options || options.IsNull()) return;
    if (!options.IsMap()) throw InputError("options must be a mapping of keys");
    for (const auto& kv : options) {
      std::string key;
      try {
        key = kv.first.as<std::string>();
      } catch (const YAML::Exception&) {
        throw InputError("an option key is not a string");
      }
      values_.emplace(key, kv.second);
    }
  }
  /// Reads `key` into `value` when present; keeps `value` (the default) otherwise.
  template <class T>
  OptionReader& get(const std::string& key, T& value) {
    known_.insert(key);
    const auto it = values_.find(key);
    if (it == values_.end() || it->second.IsNull()) return *this;
    try {
      value = it->second.as<T>();
    } catch (const YAML::Exception&) {
      throw InputError("'" + key + "' has the wrong type");
    }
    return *this;
  }
  /// Throws InputError "'key' must be <what> (got value)" unless `ok`.
  template <class T>
  void check(const std::string& key, bool ok, const std::string& what, const T& value) const {
    if (ok) return;
    std::ostringstream got;
    got << value;
    throw InputError("'" + key + "' must be " + what + " (got " + got.str() + ")");
  }
  /// Throws InputError on the first key nobody asked for, listing the known ones.
  void finish() const {
    for (const auto& kv : values_) {
      if (known_.count(kv.first)) continue;
      if (known_.empty()) throw InputError("unknown key '" + kv.first + "' (this back-end takes no options)");
      std::string list;
      for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
      throw InputError("unknown key '" + kv.first + "' (known: " + list + ")");
    }
  }

 private:
  std::map<std::string, YAML::Node> values_;
  std::set<std::string> known_;
};

}  // namespace ropecage::core
