// ropecage/rings/isocurve.hpp — closed isocurves G = c of a vertex field
// (paper §III-B).
//
// Vertices with G > c are "above", the others "below" (a symbolic
// perturbation: a vertex exactly at c counts as below), so every face with
// mixed labels holds exactly one segment and segments always link into
// closed loops, whatever c is.
#pragma once

#include <vector>

#include "ropecage/rings/ring.hpp"

namespace ropecage::rings {

struct IsoLoop {
  double isovalue = 0;
  Sleeve sleeve;                      ///< crossed edges, "above" on the left
  std::vector<SurfacePoint> points;   ///< one per portal, linear interpolation of G
  double length = 0;
};

/// All loops of the isocurve G = c. `field` has one value per vertex.
std::vector<IsoLoop> extractIsoLoops(const core::SurfaceMesh& mesh, const std::vector<double>& field, double c);

/// Every loop of every isovalue, with the branch (arc of the Reeb graph)
/// each lies on. One pass over the halfedges buckets the crossed edges by
/// level, so the cost is O(#halfedges + total loop length), not O(levels ·
/// #halfedges). Loops of consecutive isovalues c_j < c_{j+1} are on the same
/// arc when they bound the same component of the band c_j < G ≤ c_{j+1}
/// and that component has exactly one loop on each side (an annulus, no
/// critical point inside); arcs are the classes of that relation.
struct IsoLoopSet {
  /// Level by level (ascending isovalue), in the order extractIsoLoops gives;
  /// `points` are left empty (to save memory: sleeves and lengths only).
  std::vector<IsoLoop> loops;
  std::vector<int> arc;        ///< arc id of each loop, 0..arcs−1 in order of first appearance
  int arcs = 0;
};
/// `isovalues` must be sorted ascending without repeats (ringIsovalues gives that).
IsoLoopSet extractIsoLoopSet(const core::SurfaceMesh& mesh, const std::vector<double>& field,
                             const std::vector<double>& isovalues);

/// Uniform isovalues c_i = i/(k+1)·g_max, i = 1..k, plus (c_j + c_{j+1})/2
/// for every pair of consecutive critical values that no uniform isovalue
/// separates (⌈τ c_j⌉ = ⌈τ c_{j+1}⌉, τ = (k+1)/g_max), sorted.
std::vector<double> ringIsovalues(int k, double g_max, const std::vector<double>& critical_values,
                                  bool add_missed_branches = true);

}  // namespace ropecage::rings
