// ropecage/core/repair.hpp — turning a defective soup into a closed,
// consistently oriented 2-manifold with CGAL Polygon Mesh Processing.
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

struct RepairOptions {
  bool fill_holes = true;        ///< triangulate, refine and fair every hole
  bool fair_holes = true;        ///< fairing after refinement (needs Eigen)
  int max_hole_edges = 100000;   ///< larger holes are left open (then the repair fails)
  bool keep_largest_component_only = false;
};

struct RepairReport {
  int degenerate_faces_removed = 0;
  int duplicate_faces_removed = 0;
  int non_manifold_vertices_split = 0;
  int borders_stitched = 0;      ///< halfedge pairs stitched
  int holes_filled = 0;
  int faces_added = 0;
  int components_removed = 0;
  bool reoriented = false;
  bool self_intersecting = false;  ///< reported, not fixed
  std::string log;                 ///< one line per step
};

/// Repairs `soup` (indices change: the result has its own numbering).
/// Throws InputError naming what could not be fixed when the result would
/// still fail validate().
TriangleSoup repairMesh(const TriangleSoup& soup, const RepairOptions& options, RepairReport* report);

}  // namespace ropecage::core
