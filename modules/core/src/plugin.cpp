// ropecage/core/plugin.cpp — the registries' lookup protocol and the plugin
// loader (dlopen). See registry.hpp and plugin.hpp for the contracts.
#include "ropecage/core/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>

#include <spdlog/spdlog.h>

namespace ropecage::core {

namespace fs = std::filesystem;

namespace {

/// Everything the loader knows, behind one recursive mutex: a plugin's
/// registration function runs under it and may itself look names up.
struct LoaderState {
  std::recursive_mutex mutex;
  std::vector<PluginInfo> loaded;     // load order
  std::vector<std::string> extra;     // addPluginPath's, in order
};

LoaderState& state() {
  static LoaderState* s = new LoaderState();  // never destroyed: plugins outlive static destruction
  return *s;
}

std::string canonicalPath(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) p = path;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : c.string();
}

std::string dlError() {
  const char* e = dlerror();
  return e ? e : "unknown dlerror";
}

/// The *.so files of a directory (sorted), or the file itself.
std::vector<std::string> expand(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return {canonicalPath(path)};
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path, ec))
    if (e.is_regular_file(ec) && e.path().extension() == ".so") files.push_back(canonicalPath(e.path().string()));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

// ---------------------------------------------------------------- registries

RegistryBase::RegistryBase(std::string family, std::map<std::string, std::string> in_tree)
    : family_(std::move(family)), in_tree_(std::move(in_tree)) {}

RegistryBase::~RegistryBase() = default;

std::shared_ptr<const void> RegistryBase::lookup(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(name);
  return it == slots_.end() ? nullptr : it->second.factory;
}

std::string RegistryBase::originOf(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(name);
  return it == slots_.end() ? "" : it->second.origin;
}

void RegistryBase::insert(const std::string& name, const std::string& origin, std::shared_ptr<const void> factory) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = slots_.find(name);
  if (it != slots_.end())
    throw std::logic_error(family_ + " '" + name + "' registered twice (by " + it->second.origin + " and by " + origin +
                           ")");
  slots_.emplace(name, Slot{origin, std::move(factory)});
}

std::vector<std::string> RegistryBase::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> n;
  for (const auto& kv : slots_) n.push_back(kv.first);
  return n;
}

std::string RegistryBase::knownList() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string list;
  for (const auto& kv : slots_) list += (list.empty() ? "" : ", ") + kv.first + " (from " + kv.second.origin + ")";
  return list.empty() ? "none" : list;
}

bool RegistryBase::contains(const std::string& name) const {
  if (lookup(name)) return true;
  const auto it = in_tree_.find(name);
  if (it != in_tree_.end()) {
    loadPlugin(inTreePluginDir() + "/" + it->second);
    if (lookup(name)) return true;
  }
  loadExtraPlugins();
  return lookup(name) != nullptr;
}

std::shared_ptr<const void> RegistryBase::find(const std::string& name) const {
  if (auto f = lookup(name)) return f;
  // 1. the in-tree plugin that provides `name`
  const auto it = in_tree_.find(name);
  if (it != in_tree_.end()) {
    loadPlugin(inTreePluginDir() + "/" + it->second);
    if (auto f = lookup(name)) return f;
  }
  // 2. the extra plugins (config `plugins:`, ROPECAGE_PLUGIN_PATH)
  loadExtraPlugins();
  if (auto f = lookup(name)) return f;
  // 3. every in-tree plugin of the family, so the message lists them all
  std::string unloadable;
  for (const auto& kv : in_tree_) {
    try {
      loadPlugin(inTreePluginDir() + "/" + kv.second);
    } catch (const InputError& e) {
      unloadable += std::string("; ") + e.what();
    }
  }
  throw InputError(family_ + ": unknown back-end '" + name + "' (known: " + knownList() + ")" + unloadable);
}

std::vector<RegistryEntry> RegistryBase::entries() const {
  for (const auto& kv : in_tree_) loadPlugin(inTreePluginDir() + "/" + kv.second);
  loadExtraPlugins();
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<RegistryEntry> e;
  for (const auto& kv : slots_) e.push_back({kv.first, kv.second.origin});
  return e;
}

// ---------------------------------------------------------------- registrar

std::vector<std::pair<std::string, std::string>> PluginRegistrar::pending() const {
  std::vector<std::pair<std::string, std::string>> p;
  for (const auto& a : pending_) p.emplace_back(a.registry->family(), a.name);
  return p;
}

void PluginRegistrar::commit() {
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    const Pending& a = pending_[i];
    const std::string other = a.registry->originOf(a.name);
    if (!other.empty())
      throw InputError("plugin '" + origin_ + "': " + a.registry->family() + " '" + a.name +
                       "' is already registered by " + other);
    for (std::size_t j = 0; j < i; ++j)
      if (pending_[j].registry == a.registry && pending_[j].name == a.name)
        throw InputError("plugin '" + origin_ + "': registers " + a.registry->family() + " '" + a.name + "' twice");
  }
  for (auto& a : pending_) a.registry->insert(a.name, origin_, std::move(a.factory));
  pending_.clear();
}

// ---------------------------------------------------------------- loader

std::string inTreePluginDir() {
  static const std::string dir = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&inTreePluginDir), &info) == 0 || !info.dli_fname)
      throw std::runtime_error("plugin loader: dladdr cannot find libropecage_core");
    return (fs::absolute(info.dli_fname).parent_path() / "ropecage" / "plugins").lexically_normal().string();
  }();
  return dir;
}

PluginInfo loadPlugin(const std::string& path_in) {
  const std::string path = canonicalPath(path_in);
  LoaderState& s = state();
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  for (const auto& p : s.loaded)
    if (p.path == path) return p;

  const std::string what = "plugin '" + path + "'";
  dlerror();  // clear
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(what + ": cannot be opened: " + dlError());
  auto fail = [&](const std::string& message) {
    dlclose(handle);
    throw InputError(what + ": " + message);
  };
  dlerror();
  void* version_sym = dlsym(handle, "ropecage_plugin_api_version");
  if (!version_sym) fail("not a ropecage plugin (no ropecage_plugin_api_version: " + dlError() + ")");
  void* register_sym = dlsym(handle, "ropecage_register_plugin");
  if (!register_sym) fail("not a ropecage plugin (no ropecage_register_plugin: " + dlError() + ")");
  const int version = reinterpret_cast<int (*)()>(version_sym)();
  if (version != ROPECAGE_PLUGIN_API_VERSION)
    fail("built for plugin API version " + std::to_string(version) + ", but this ropecage has plugin API version " +
         std::to_string(ROPECAGE_PLUGIN_API_VERSION) + " (rebuild the plugin against this ropecage)");

  PluginRegistrar registrar(path);
  // A plugin that throws or clashes adds nothing; it stays mapped (its code
  // may be shared with others) but is not recorded, so a retry fails the same way.
  try {
    reinterpret_cast<void (*)(PluginRegistrar&)>(register_sym)(registrar);
  } catch (const InputError& e) {
    throw InputError(what + ": registration failed: " + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(what + ": registration failed: " + e.what());
  }
  PluginInfo info{path, version, registrar.pending()};
  registrar.commit();
  s.loaded.push_back(info);
  std::string names;
  for (const auto& [family, name] : info.registered) names += (names.empty() ? "" : ", ") + family + " " + name;
  spdlog::debug("loaded plugin {} ({})", path, names.empty() ? "registers nothing" : names);
  return info;
}

std::vector<PluginInfo> loadedPlugins() {
  LoaderState& s = state();
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  return s.loaded;
}

void addPluginPath(const std::string& file_or_directory) {
  std::error_code ec;
  if (!fs::exists(file_or_directory, ec))
    throw InputError("plugin path '" + file_or_directory + "' does not exist");
  const std::string path = canonicalPath(file_or_directory);
  LoaderState& s = state();
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  if (std::find(s.extra.begin(), s.extra.end(), path) == s.extra.end()) s.extra.push_back(path);
}

std::vector<std::string> addConfigPlugins(const YAML::Node& plugins, const std::string& config_path) {
  std::vector<std::string> added;
  if (!plugins || plugins.IsNull()) return added;
  if (!plugins.IsSequence()) throw InputError("config: 'plugins' must be a list of plugin files");
  const fs::path base = fs::absolute(config_path).parent_path();
  for (std::size_t i = 0; i < plugins.size(); ++i) {
    std::string file;
    try {
      file = plugins[i].as<std::string>();
    } catch (const YAML::Exception&) {
      throw InputError("config: 'plugins[" + std::to_string(i) + "]' must be a file name");
    }
    if (file.empty()) throw InputError("config: 'plugins[" + std::to_string(i) + "]' is empty");
    const fs::path p = fs::path(file).is_absolute() ? fs::path(file) : base / file;
    std::error_code ec;
    if (!fs::exists(p, ec))
      throw InputError("config: 'plugins[" + std::to_string(i) + "]': '" + p.lexically_normal().string() +
                       "' does not exist");
    addPluginPath(p.string());
    added.push_back(canonicalPath(p.string()));
  }
  return added;
}

std::vector<std::string> extraPluginFiles() {
  std::vector<std::string> roots;
  {
    LoaderState& s = state();
    std::lock_guard<std::recursive_mutex> lock(s.mutex);
    roots = s.extra;
  }
  if (const char* env = std::getenv("ROPECAGE_PLUGIN_PATH")) {
    std::stringstream in(env);
    std::string item;
    while (std::getline(in, item, ':')) {
      if (item.empty()) continue;
      std::error_code ec;
      if (!fs::exists(item, ec)) throw InputError("ROPECAGE_PLUGIN_PATH: '" + item + "' does not exist");
      roots.push_back(item);
    }
  }
  std::vector<std::string> files;
  for (const auto& r : roots)
    for (const auto& f : expand(r))
      if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
  return files;
}

void loadExtraPlugins() {
  LoaderState& s = state();
  std::lock_guard<std::recursive_mutex> lock(s.mutex);
  for (const auto& f : extraPluginFiles()) loadPlugin(f);
}

}  // namespace ropecage::core
