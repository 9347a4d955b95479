// ropecage/rings/simplify.hpp — a topology-preserving simplification on
// which rings are stretched first (issue 12, item 5: a ring stretched on a
// mesh 16× finer needs 4× more push rounds of a 4× longer strip).
//
// Method: half-edge collapses (H. Hoppe, "Progressive meshes", SIGGRAPH
// 1996), shortest edges first in passes in which every vertex takes part in
// at most one collapse (so the regions grow evenly), each
// allowed only when it keeps a closed 2-manifold of the same topology — the
// link condition (T. K. Dey, H. Edelsbrunner, S. Guha, D. V. Nekhayev,
// "Topology preserving edge contraction", 1999): the endpoints' neighbours
// in common are exactly the two vertices opposite the edge — and no face
// turns over (its normal keeps within 60° of where it was) or degenerates.
// The surviving vertex keeps its position, so every coarse vertex is a
// vertex of the fine mesh; each fine vertex maps to the coarse vertex it
// was collapsed into, and the fine vertices mapped to one coarse vertex
// form a connected region. A closed walk on the coarse mesh lifts to a
// closed walk on the fine mesh through the regions of its vertices
// (liftWalk), homotopic to it under the collapse map.
#pragma once

#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::rings {

struct SimplifyOptions {
  int target_faces = 50000;  ///< stop at or below this many faces (≥ 4)
  double max_normal_turn = 1.0471975511965976;  ///< a collapse may turn no face's normal by more (rad, 60°)
  int max_passes = 24;       ///< passes over the edges (each vertex in at most one collapse per pass)
  /// Optional, per fine vertex: a vertex marked here is only ever collapsed
  /// into another marked one (the planner keeps the ground this way).
  const std::vector<char>* keep = nullptr;
};

struct SimplifiedMesh {
  core::SurfaceMesh mesh;          ///< the coarse mesh
  std::vector<int> coarse_of;      ///< fine vertex → coarse vertex
  std::vector<int> fine_of;        ///< coarse vertex → its fine vertex (same position)
  int collapses = 0;
  bool reached_target = false;     ///< false when no more collapse was allowed before the target
};

/// Throws InputError on bad options. A mesh already at or below the target is copied.
SimplifiedMesh simplifyMesh(const core::SurfaceMesh& fine, const SimplifyOptions& options = {});

/// The fine closed walk through the regions of the coarse closed walk's
/// vertices: consecutive coarse vertices are joined by the shortest fine
/// path inside their two regions. Empty when the coarse walk is not closed
/// through coarse edges.
std::vector<int> liftWalk(const core::SurfaceMesh& fine, const SimplifiedMesh& s, const std::vector<int>& coarse_walk);

}  // namespace ropecage::rings
