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

/// Uniform isovalues c_i = i/(k+1)·g_max, i = 1..k, plus (c_j + c_{j+1})/2
/// for every pair of consecutive critical values that no uniform isovalue
/// separates (⌈τ c_j⌉ = ⌈τ c_{j+1}⌉, τ = (k+1)/g_max), sorted.
std::vector<double> ringIsovalues(int k, double g_max, const std::vector<double>& critical_values,
                                  bool add_missed_branches = true);

}  // namespace ropecage::rings
