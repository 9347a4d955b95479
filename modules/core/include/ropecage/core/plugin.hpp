// ropecage/core/plugin.hpp — plugins: shared libraries that fill the
// back-end registries (registry.hpp) when loaded with dlopen.
//
// A plugin exports exactly two C functions, both written by ROPECAGE_PLUGIN:
//
//   #include "ropecage/core/plugin.hpp"
//   #include "ropecage/reconstruct/reconstructor.hpp"
//   ROPECAGE_PLUGIN(registrar) {
//     registrar.add(ropecage::reconstruct::reconstructors(), "ball_pivoting",
//                   [](const YAML::Node& options) { return makeBallPivoting(options); });
//   }
//
//   int  ropecage_plugin_api_version();                                  // ROPECAGE_PLUGIN_API_VERSION it was built with
//   void ropecage_register_plugin(ropecage::core::PluginRegistrar&);    // adds its factories
//
// The loader (loadPlugin) opens the file (RTLD_NOW | RTLD_LOCAL), checks the
// API version before calling anything else, then calls the registration
// function and commits what it added all at once: a plugin whose names clash
// with registered ones adds nothing. Loading is thread-safe and idempotent
// (the same file, by canonical path, is loaded once); plugins are never
// unloaded. Errors are InputError naming the file: cannot be opened (with
// dlerror()), lacks a symbol (with dlerror()), was built for another plugin
// API version (naming both versions), or registers a name twice.
//
// Where plugins come from: the in-tree ones (ropecage_field_solvers,
// ropecage_pcl_poisson, ropecage_open3d_poisson) live in inTreePluginDir(),
// <directory of libropecage_core.so>/ropecage/plugins, in the build tree and
// after install alike; extra ones are named by a config's `plugins:` list
// (addConfigPlugins, relative to the config file) and by ROPECAGE_PLUGIN_PATH
// (colon-separated files or directories; a directory stands for every *.so
// in it). Extra plugins are loaded when a registry is asked for a name it does
// not know (registry.hpp), not at start-up. docs/plugins.md has the whole story.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/registry.hpp"

/// Version of the plugin interface: PluginRegistrar, Registry, the
/// back-end interfaces and their option conventions. Bumped on every change
/// that breaks plugins built against an older ropecage.
#define ROPECAGE_PLUGIN_API_VERSION 1

#define ROPECAGE_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Defines both entry points of a plugin; the braces that follow are the body
/// of the registration function, `registrar` its PluginRegistrar&.
#define ROPECAGE_PLUGIN(registrar)                                                             \
  ROPECAGE_PLUGIN_EXPORT int ropecage_plugin_api_version() { return ROPECAGE_PLUGIN_API_VERSION; } \
  ROPECAGE_PLUGIN_EXPORT void ropecage_register_plugin(::ropecage::core::PluginRegistrar& registrar)

namespace ropecage::core {

/// What a plugin's registration function adds to. Additions are collected and
/// committed by the loader once the function returns, every entry recording
/// the plugin's file as its origin.
class PluginRegistrar {
 public:
  explicit PluginRegistrar(std::string origin) : origin_(std::move(origin)) {}
  /// The plugin file being loaded (absolute, canonical).
  const std::string& origin() const { return origin_; }

  /// Registers `factory` (callable as std::unique_ptr<Interface>(const YAML::Node&))
  /// as `name` in `registry`.
  template <class Interface, class F>
  void add(Registry<Interface>& registry, const std::string& name, F&& factory) {
    using Factory = typename Registry<Interface>::Factory;
    pending_.push_back({&registry, name, std::make_shared<const Factory>(Factory(std::forward<F>(factory)))});
  }

  /// (family, name) of every pending addition, in order.
  std::vector<std::pair<std::string, std::string>> pending() const;
  /// Inserts every pending addition, after checking that none clashes with a
  /// registered name or another pending one (InputError naming both origins).
  void commit();

 private:
  struct Pending {
    RegistryBase* registry;
    std::string name;
    std::shared_ptr<const void> factory;
  };
  std::string origin_;
  std::vector<Pending> pending_;
};

/// A loaded plugin.
struct PluginInfo {
  std::string path;     ///< canonical path
  int api_version = 0;  ///< what it was built for (== ROPECAGE_PLUGIN_API_VERSION)
  std::vector<std::pair<std::string, std::string>> registered;  ///< (family, name) it added
};

/// Loads the plugin at `path` (relative paths are taken from the current
/// directory) unless it is loaded already; returns what it registered.
/// Throws InputError naming the file (see the top of this header).
PluginInfo loadPlugin(const std::string& path);

/// Every plugin loaded so far, in load order.
std::vector<PluginInfo> loadedPlugins();

/// <directory of libropecage_core.so>/ropecage/plugins (absolute).
std::string inTreePluginDir();

/// Adds a file, or a directory standing for every *.so in it, to the extra
/// plugins (loaded when a registry lacks a name). Throws InputError when it
/// does not exist. Adding the same path twice adds it once.
void addPluginPath(const std::string& file_or_directory);

/// Reads a config's `plugins:` key (`plugins_node`: a sequence of file names,
/// or null/absent): each is resolved relative to the directory of
/// `config_path` and added with addPluginPath. Throws InputError
/// "config: 'plugins' must be a list of plugin files" or naming the entry that
/// does not exist. Returns the resolved paths.
std::vector<std::string> addConfigPlugins(const YAML::Node& plugins_node, const std::string& config_path);

/// The extra plugins: addPluginPath's, then ROPECAGE_PLUGIN_PATH's (read at
/// each call), directories expanded to their *.so files (sorted).
std::vector<std::string> extraPluginFiles();

/// Loads every extra plugin not loaded yet (registry lookup step 2).
void loadExtraPlugins();

}  // namespace ropecage::core
