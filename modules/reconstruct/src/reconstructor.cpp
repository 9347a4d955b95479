// ropecage/reconstruct/reconstructor.cpp — the back-end registry and the
// checks every back-end shares. The back-ends themselves are plugins
// (pcl_poisson.cpp, open3d_poisson.cpp).
#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct {

core::Registry<Reconstructor>& reconstructors() {
  // Never destroyed: plugins' factories live in it until the process ends.
  static auto* registry = new core::Registry<Reconstructor>(
      "reconstructor",
      {{"pcl_poisson", "ropecage_pcl_poisson.so"}, {"open3d_poisson", "ropecage_open3d_poisson.so"}});
  return *registry;
}

std::unique_ptr<Reconstructor> makeReconstructor(const std::string& name, const YAML::Node& options,
                                                 const std::string& context) {
  return reconstructors().create(name, options, context);
}

std::pair<std::string, YAML::Node> readBackendSection(const YAML::Node& node, const std::string& section) {
  std::pair<std::string, YAML::Node> r{"pcl_poisson", YAML::Node(YAML::NodeType::Map)};
  if (!node || node.IsNull()) return r;
  if (!node.IsMap()) throw core::InputError("config: '" + section + "' must be a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key != "backend") {
      r.second[key] = YAML::Clone(kv.second);
      continue;
    }
    try {
      r.first = kv.second.as<std::string>();
    } catch (const YAML::Exception&) {
      throw core::InputError("config: '" + section + ".backend' has the wrong type");
    }
  }
  return r;
}

void checkOrientedPoints(const OrientedPoints& in, const std::string& b) {
  if (in.points.size() != in.normals.size())
    throw core::InputError(b + ": " + std::to_string(in.points.size()) + " points but " +
                           std::to_string(in.normals.size()) + " normals");
  if (in.points.size() < 10)
    throw core::InputError(b + ": too few points (" + std::to_string(in.points.size()) + ", need at least 10)");
  for (std::size_t i = 0; i < in.points.size(); ++i)
    if (!in.points[i].allFinite() || !in.normals[i].allFinite() || !(in.normals[i].norm() > 0))
      throw core::InputError(b + ": point " + std::to_string(i) + " has a non-finite position or a zero normal");
}

}  // namespace ropecage::reconstruct
