// Internal: factories of the built-in back-ends and the CGAL helpers, each
// defined in its own translation unit (the only one including that library).
#pragma once

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ropecage/reconstruct/reconstructor.hpp"

namespace ropecage::reconstruct::detail {

std::unique_ptr<Reconstructor> makePclPoisson();     // pcl_poisson.cpp
std::unique_ptr<Reconstructor> makeOpen3dPoisson();  // open3d_poisson.cpp

/// Constrained Delaunay triangulation of the region bounded by the closed
/// polylines `edges` over `points` (even–odd rule), no new vertices.
/// Triangles are counter-clockwise. Throws core::InputError when the
/// constraints cross (the triangulation would need new vertices) or two
/// points coincide. (cgal_ops.cpp)
std::vector<std::array<int, 3>> triangulateRegion(const std::vector<Eigen::Vector2d>& points,
                                                  const std::vector<std::pair<int, int>>& edges);

/// Checks the input of a back-end; throws core::InputError.
void checkInput(const OrientedPoints& input, const PoissonOptions& options, const char* backend);

}  // namespace ropecage::reconstruct::detail
