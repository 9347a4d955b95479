#include "ropecage/grasp/collision.hpp"

#include <stdexcept>

namespace ropecage::grasp {

Part transformed(const Part& part, const core::Vec3& origin, const Eigen::Matrix3d& rotation) {
  Part p = part;
  p.centre = origin + rotation * part.centre;
  p.rotation = rotation * part.rotation;
  return p;
}

core::Registry<CollisionBackend>& collisionCheckers() {
  // Never destroyed: plugins' factories live in it until the process ends.
  static auto* registry = new core::Registry<CollisionBackend>("collision_checker", {{"fcl", "ropecage_fcl_checker.so"}});
  return *registry;
}

std::unique_ptr<CollisionChecker> makeCollisionChecker(const std::string& name, const core::SurfaceMesh& mesh,
                                                       const TablePlane& table, const CollisionOptions& options) {
  return collisionCheckers().create(name, YAML::Node(), "grasp")->build(mesh, table, options);
}

}  // namespace ropecage::grasp
