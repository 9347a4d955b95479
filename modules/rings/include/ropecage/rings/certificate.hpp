// ropecage/rings/certificate.hpp — checking that a ring is a locally
// shortest closed curve on the surface (a closed geodesic), independently
// of how it was computed (paper §III-C).
//
// Certificate: consecutive points share a face; at every point on an edge
// the ring is straight when the edge's two faces are unfolded into a plane
// (angle on either side = π); at every vertex the ring touches, the surface
// angle on each side is ≥ π (so pushing the ring to either side of the
// vertex cannot shorten it).
#pragma once

#include <vector>

#include "ropecage/rings/ring.hpp"

namespace ropecage::rings {

struct Certificate {
  bool faces_ok = true;          ///< consecutive points share a face
  double edge_residual = 0;      ///< max |π − unfolded angle| over edge points (rad)
  double vertex_residual = 0;    ///< max (π − smaller side angle, 0) over vertex points (rad)
  double min_vertex_angle = 0;   ///< smallest side angle at a touched vertex (rad); +inf if none
  int vertex_points = 0;
  /// max(edge_residual, vertex_residual), +inf when !faces_ok.
  double residual() const;
};

Certificate certify(const core::SurfaceMesh& mesh, const std::vector<SurfacePoint>& ring);

/// Surface angles on the two sides of a ring passing through vertex v,
/// arriving from `prev` and leaving to `next` (both in faces around v).
/// `ccw` is measured counter-clockwise from prev's direction to next's.
/// Returns false when a point is not in a face around v.
bool vertexSideAngles(const core::SurfaceMesh& mesh, int v, const SurfacePoint& prev, const SurfacePoint& next,
                      double* ccw, double* cw);

/// A face containing both points, or -1.
int commonFace(const core::SurfaceMesh& mesh, const SurfacePoint& p, const SurfacePoint& q);

/// The halfedge a → b, or -1 when a and b are not adjacent.
int findHalfedge(const core::SurfaceMesh& mesh, int a, int b);

}  // namespace ropecage::rings
