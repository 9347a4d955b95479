// ropecage/sensing/raycast.hpp — first-hit ray casting against a triangle
// set with CGAL's AABB tree (the only translation unit that includes CGAL).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::sensing {

class RayCaster {
 public:
  struct Hit {
    double t = 0.0;                        ///< hit point = origin + t · direction
    int triangle = -1;                     ///< index into the constructor's triangles
    core::Vec3 normal = core::Vec3::Zero(); ///< unit normal of the triangle (right-hand rule)
  };

  /// Builds the tree. Degenerate (zero-area) triangles are skipped; indices
  /// in Hit::triangle still refer to `triangles`. Throws core::InputError on
  /// an index out of range or a non-finite point.
  RayCaster(const std::vector<core::Vec3>& points, const std::vector<core::Tri>& triangles);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  /// First intersection of the ray origin + t·direction, t > 0 (direction
  /// need not be unit). std::nullopt when nothing is hit.
  std::optional<Hit> cast(const core::Vec3& origin, const core::Vec3& direction) const;

  int numTriangles() const;  ///< triangles in the tree (degenerate ones excluded)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ropecage::sensing
