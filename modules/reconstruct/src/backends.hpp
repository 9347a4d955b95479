// Internal: the CGAL helpers of the stage, defined in cgal_ops.cpp (the only
// translation unit of the library that includes CGAL).
#pragma once

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct::detail {

/// Constrained Delaunay triangulation of the region bounded by the closed
/// polylines `edges` over `points` (even–odd rule), no new vertices.
/// Triangles are counter-clockwise. Throws core::InputError when the
/// constraints cross (the triangulation would need new vertices) or two
/// points coincide. (cgal_ops.cpp)
std::vector<std::array<int, 3>> triangulateRegion(const std::vector<Eigen::Vector2d>& points,
                                                  const std::vector<std::pair<int, int>>& edges);

}  // namespace ropecage::reconstruct::detail
