#include "ropecage/grasp/collision.hpp"

#include <stdexcept>

#include "fcl_checker.hpp"

namespace ropecage::grasp {

Part transformed(const Part& part, const core::Vec3& origin, const Eigen::Matrix3d& rotation) {
  Part p = part;
  p.centre = origin + rotation * part.centre;
  p.rotation = rotation * part.rotation;
  return p;
}

void CollisionCheckerRegistry::add(const std::string& name, Factory factory) {
  if (!factories_.emplace(name, std::move(factory)).second)
    throw std::logic_error("collision checker '" + name + "' registered twice");
}

std::unique_ptr<CollisionChecker> CollisionCheckerRegistry::create(const std::string& name,
                                                                   const core::SurfaceMesh& mesh,
                                                                   const TablePlane& table,
                                                                   const CollisionOptions& options) const {
  const auto it = factories_.find(name);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& kv : factories_) known += (known.empty() ? "" : ", ") + kv.first;
    throw core::InputError("grasp: unknown collision checker '" + name + "' (known: " + known + ")");
  }
  return it->second(mesh, table, options);
}

std::vector<std::string> CollisionCheckerRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& kv : factories_) n.push_back(kv.first);
  return n;
}

CollisionCheckerRegistry& collisionCheckers() {
  static CollisionCheckerRegistry* registry = [] {
    auto* r = new CollisionCheckerRegistry();
    detail::addFclChecker(*r);
    return r;
  }();
  return *registry;
}

}  // namespace ropecage::grasp
