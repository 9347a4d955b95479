// ropecage/reconstruct/surface.hpp — the mesh operations of the stage that
// are useful on their own: density trimming, cutting at a plane with a flat
// cap, alpha wrapping, and the Chamfer distance used to check the result.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::reconstruct {

using core::TriangleSoup;
using core::Vec3;

/// Removes the vertices whose density is below the `quantile` quantile of
/// `densities` (one per vertex) and every face using one; unreferenced
/// vertices are dropped. Returns the number of vertices removed.
int trimByDensity(TriangleSoup& soup, const std::vector<double>& densities, double quantile, int* faces_removed = nullptr);

struct CutResult {
  TriangleSoup mesh;
  int faces_removed = 0;   ///< entirely below (or on) the plane
  int faces_split = 0;     ///< crossing it, clipped
  int loops = 0;           ///< border loops on the plane that were capped
  int cap_faces = 0;
};

/// Keeps the part of `soup` above the plane up·p = height, clips the faces
/// crossing it, and closes every border loop lying on the plane with a flat
/// cap whose faces point along −up (outward for an outward-oriented mesh):
/// the region inside the loops (even–odd nesting, so annuli are right) is
/// triangulated by a constrained Delaunay triangulation (CGAL) without new
/// vertices. A surface that does not reach below the plane is returned
/// unchanged. Throws core::InputError when nothing is above the plane or the
/// cut loops cross each other.
CutResult cutBelowPlane(const TriangleSoup& soup, const Vec3& up, double height);

/// CGAL 3D alpha wrapping of a triangle soup, or of `points` when the soup
/// has no faces: a watertight, 2-manifold, outward-oriented surface without
/// self-intersections at distance `offset` outside the input; cavities
/// narrower than about `alpha` are not entered. Throws core::InputError when
/// both inputs are empty or alpha, offset are not > 0.
TriangleSoup alphaWrap(const TriangleSoup& soup, const std::vector<Vec3>& points, double alpha, double offset);

/// `n` points sampled uniformly by area on the soup's triangles (deterministic for a seed).
std::vector<Vec3> sampleSurface(const TriangleSoup& soup, int n, std::uint64_t seed = 1);

/// Distance from each point to the nearest triangle of `soup` (exact point–triangle distances, grid-accelerated).
std::vector<double> distancesToSurface(const std::vector<Vec3>& points, const TriangleSoup& soup);

/// Symmetric Chamfer distance: the mean of (mean distance from samples of
/// `a` to surface `b`) and (mean distance from samples of `b` to surface
/// `a`), with `samples` area-uniform samples on each.
double chamferDistance(const TriangleSoup& a, const TriangleSoup& b, int samples = 20000, std::uint64_t seed = 1);

}  // namespace ropecage::reconstruct
