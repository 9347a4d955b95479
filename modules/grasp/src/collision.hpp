// Private: the FCL scene of the grasp planner (object BVH + support plane).
// FCL stays inside modules/grasp/src; public headers never include it.
#pragma once

#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/math/bv/OBBRSS.h>

#include "ropecage/grasp/planner.hpp"

namespace ropecage::grasp::detail {

class CollisionScene {
 public:
  /// Builds the object's BVH (OBBRSS) and the support half-space
  /// {x : up·x ≤ ground_height} (up unit). `fast_fit`: fit the bounding
  /// volumes with FastOBBRSSFitter instead of FCL's default fitter.
  CollisionScene(const core::SurfaceMesh& mesh, const Vec3& up, double ground_height, bool fast_fit);

  bool objectCollides(const std::vector<OrientedBox>& boxes) const;
  bool tableCollides(const std::vector<OrientedBox>& boxes) const;
  /// Smallest distance from any box to the object (0 when one touches it).
  double objectDistance(const std::vector<OrientedBox>& boxes) const;

 private:
  fcl::BVHModel<fcl::OBBRSSd> object_;
  fcl::Halfspaced ground_;
};

}  // namespace ropecage::grasp::detail
