// ropecage/rings/ring.hpp — rings: closed curves on the mesh surface.
#pragma once

#include <limits>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::rings {

using core::Vec3;

/// A point on the surface: a mesh vertex, or a point on an edge.
struct SurfacePoint {
  int vertex = -1;    ///< ≥ 0: the point is this vertex
  int a = -1, b = -1; ///< otherwise on edge (a, b) at (1 − t)·a + t·b
  double t = 0;
  Vec3 position = Vec3::Zero();
  bool onVertex() const { return vertex >= 0; }
};

/// Position of an edge point / vertex point on `mesh`.
SurfacePoint edgePoint(const core::SurfaceMesh& mesh, int a, int b, double t);
SurfacePoint vertexPoint(const core::SurfaceMesh& mesh, int v);

/// A cyclic "sleeve": the strip of faces a closed curve crosses. Portal i
/// is the halfedge p_i of the crossed edge that lies in the face f_i the
/// curve enters; the curve then leaves f_i through the edge of
/// twin(p_{i+1}). Seen along the curve, tail(p_i) is on its left and
/// head(p_i) on its right.
struct Sleeve {
  std::vector<int> portals;
};

/// Checks the sleeve invariant (twin(p_{i+1}) is an edge of face(p_i) other
/// than p_i); returns false on the first violation.
bool isValidSleeve(const core::SurfaceMesh& mesh, const Sleeve& sleeve);
/// The same check on a bare portal sequence.
bool isValidStrip(const core::SurfaceMesh& mesh, const std::vector<int>& portals);

/// Length of a closed polyline.
double closedLength(const std::vector<SurfacePoint>& points);

/// Length-weighted centre of a closed polyline (the mean of its segment
/// midpoints weighted by segment length; the first point when it has length 0).
Vec3 closedCentroid(const std::vector<SurfacePoint>& points);

/// The closed walk of vertices on the left (tails of the portals) or the
/// right (heads) of a sleeve, consecutive repeats removed. Consecutive
/// vertices are adjacent; the walk is homotopic to any curve in the sleeve.
std::vector<int> leftChain(const core::SurfaceMesh& mesh, const Sleeve& sleeve);
std::vector<int> rightChain(const core::SurfaceMesh& mesh, const Sleeve& sleeve);

/// The sleeve of the closed vertex walk `loop` pushed off its vertices to
/// its left (`left`) or right: the strip of faces around each vertex on that
/// side. Back-and-forth steps (a, b, a) are cancelled first. Returns an empty
/// sleeve when the walk is not closed through edges or cancels to nothing.
Sleeve pushedSleeve(const core::SurfaceMesh& mesh, std::vector<int> loop, bool left);

/// The sleeve `rows` (≥ 1) rows of vertices beyond the left (`left`) or
/// right side of `sleeve`: its left or right chain pushed off to that side,
/// then the new strip's far chain pushed on, `rows` times (1: the strip just
/// beyond the vertices on that side, the stability test's displacement).
/// Empty when the walk degenerates on the way.
Sleeve displacedSleeve(const core::SurfaceMesh& mesh, const Sleeve& sleeve, bool left, int rows);

}  // namespace ropecage::rings
