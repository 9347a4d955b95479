// ropecage/report/decimate.hpp — a lighter mesh for display: vertex
// clustering (J. Rossignac, P. Borrel, "Multi-resolution 3D approximations for
// rendering complex scenes", Modeling in Computer Graphics, Springer 1993).
//
// Space is cut into cubes of side h; all vertices in one cube become one
// vertex at their mean; a triangle survives when its three corners land in
// three different cubes, and a triangle whose three cubes an earlier one
// already joined is dropped (so a sheet that collapses onto itself keeps one
// copy). Orientation is kept. Every output vertex is the mean of the input
// vertices of its cube, so it lies within h·√3 of them; the output is for
// drawing only — it need not be closed or manifold, and the planner never
// sees it.
//
// h starts from the surface area A and the target T (a closed surface of
// V vertices has about 2V triangles, one cube per vertex of area h²:
// h = √(2A/T)) and grows by `growth` until at most T triangles remain.
#pragma once

#include "ropecage/core/mesh.hpp"

namespace ropecage::report {

struct ClusterOptions {
  /// Keep at most this many triangles; a soup already within it is returned
  /// as is. In [1, 50'000'000].
  int max_triangles = 50000;
  /// Factor by which the cube side grows while too many triangles remain; in (1, 4].
  double growth = 1.2;
  /// Cap on the passes (each pass re-clusters from the input); in [1, 100].
  int max_passes = 40;
};

struct ClusterResult {
  core::TriangleSoup mesh;  ///< the display mesh (the input when not decimated)
  bool decimated = false;   ///< false: the input had at most max_triangles triangles
  double cell = 0;          ///< cube side h of the last pass (metres); 0 when not decimated
  int passes = 0;           ///< clustering passes run
};

/// Vertex clustering down to at most `options.max_triangles` triangles.
/// Throws core::InputError on invalid options, a triangle index out of
/// range or a non-finite coordinate (naming the element); an empty soup is
/// returned as is. If `max_passes` runs out before the target is met (it
/// does not for surfaces: the cube grows geometrically to the whole box,
/// where nothing survives), the last pass is returned with the count it has.
ClusterResult clusterVertices(const core::TriangleSoup& soup, const ClusterOptions& options = {});

}  // namespace ropecage::report
