// ropecage/core/registry.hpp — named factories for swappable back-ends.
//
// A stage interface owns one Registry<Interface>; each back-end registers a
// factory under its name; configuration picks one by name and an unknown
// name is rejected with the list of known ones. No central enum.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

template <class Interface>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Interface>()>;

  /// Registers `factory` under `name`; throws std::logic_error on a duplicate.
  void add(const std::string& name, Factory factory) {
    if (!factories_.emplace(name, std::move(factory)).second)
      throw std::logic_error("back-end '" + name + "' registered twice");
  }
  /// Creates the back-end called `name`; throws InputError listing the known
  /// names when there is none.
  std::unique_ptr<Interface> create(const std::string& name) const {
    auto it = factories_.find(name);
    if (it == factories_.end()) {
      std::string known;
      for (const auto& kv : factories_) known += (known.empty() ? "" : ", ") + kv.first;
      throw InputError("unknown back-end '" + name + "' (known: " + known + ")");
    }
    return it->second();
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& kv : factories_) n.push_back(kv.first);
    return n;
  }

 private:
  std::map<std::string, Factory> factories_;
};

}  // namespace ropecage::core
