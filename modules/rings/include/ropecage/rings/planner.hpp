// ropecage/rings/planner.hpp — the ring planner: closed manifold mesh in,
// locally shortest caging rings out (paper §III, Kwok et al., "Rope Caging
// and Grasping", ICRA 2016).
//
// field (AGD from the ground) → critical points by flooding → initial rings
// on k uniform isovalues plus one per otherwise missed branch → stretching
// to closed geodesics → removal of collapsed rings, merging of rings that
// converge to the same place → separating / escape-margin analysis.
#pragma once

#include <string>
#include <vector>

#include "ropecage/core/log.hpp"
#include "ropecage/rings/caging.hpp"
#include "ropecage/rings/certificate.hpp"
#include "ropecage/rings/stretch.hpp"
#include "ropecage/topology/critical.hpp"
#include "ropecage/topology/field.hpp"

namespace ropecage::rings {

struct PlannerOptions {
  topology::FieldOptions field;
  /// k: uniform isovalues i/(k+1)·g_max (the paper uses 50).
  int isovalues = 50;
  /// Add a ring between consecutive critical values no uniform isovalue separates.
  bool missed_branches = true;
  StretchOptions stretch;
  /// Rings closer than this fraction of the bounding-box diagonal (Hausdorff
  /// distance between their polylines, and difference of length) are merged.
  double merge_tolerance = 0.01;
  /// Stop stretching a ring as soon as it is within merge_tolerance of a ring
  /// that has already converged (it would merge with it anyway); saves most
  /// of the work on rings that start on the same branch.
  bool early_merge = true;
  CagingOptions caging;
};

/// Throws InputError naming the first invalid option.
void validateOptions(const PlannerOptions& options);

/// What a ring can cage (paper-notes, "Beyond the paper").
enum class CageKind {
  /// Linked with the solid (non-trivial in H1 of the space around the
  /// object): a closed rope on it cannot come off, whatever its length.
  Linked,
  /// Separating, with an escape margin above the minimum: it cages a rope
  /// whose length lies between the ring's length and its escape width.
  Waist,
  /// Neither (e.g. non-separating but unlinked, no escape margin, not
  /// simple): no grasp is planned on it; `cage_reason` says why.
  None,
};
/// "linked", "waist", "none" (the spelling in result.json and ring_t).
std::string toString(CageKind kind);

struct PlannedRing {
  /// What the ring cages, and why not when None.
  CageKind cage = CageKind::None;
  std::string cage_reason;
  /// Linking numbers of the ring with a basis of the solid's cycles (empty
  /// when not computed); some non-zero entry means Linked.
  std::vector<int> linking;
  /// 0 = the best ring of the result (linked cages first, then waists by
  /// escape margin relative to length); -1 = not ranked.
  int rank = -1;
  std::vector<SurfacePoint> points;
  std::vector<Vec3> normals;          ///< inward unit normals, parallel to points
  double length = 0;                  ///< final length (metres)
  double initial_length = 0;          ///< length of the initial isocurve
  double isovalue = 0;                ///< isovalue of the initial ring
  std::vector<double> merged_isovalues;  ///< isovalues of rings merged into this one (including its own)
  CagingAnalysis caging;
  Certificate certificate;
  bool converged = false;
  int rounds = 0, pushes = 0;
  Sleeve sleeve;
};

struct PlanResult {
  topology::FieldResult field;
  topology::FloodResult flood;
  std::vector<double> isovalues;      ///< every isovalue used
  std::vector<PlannedRing> rings;     ///< sorted by (initial − final length), largest first
  int initial_rings = 0;              ///< loops extracted
  int collapsed = 0;                  ///< removed: shrank to a point
  int merged = 0;                     ///< removed: converged onto another ring
  int unconverged = 0;                ///< kept, but hit the round cap
  core::Timings timings;              ///< field, flooding, isocurves, stretching, merging, caging (ms)
};

PlanResult planRings(const core::SurfaceMesh& mesh, const Vec3& up, const PlannerOptions& options = {});

}  // namespace ropecage::rings
