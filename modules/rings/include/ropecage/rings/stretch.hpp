// ropecage/rings/stretch.hpp — stretching a ring into a locally shortest
// closed curve on the surface (paper §III-C, "stretched ropes").
//
// An exact equivalent of the paper's edge and node operators (C. C. L. Wang,
// "CyberTape", Computers & Graphics 28(5), 2004): the ring's strip of faces
// (its sleeve) is unfolded into the plane and the shortest closed path in
// it is found with the funnel algorithm (D. T. Lee, F. P. Preparata,
// Networks 14, 1984), minimising over where the path crosses the first
// edge (the length is convex there, so bisection on its derivative is
// exact). That path is straight across every crossed edge — the edge
// operator's fixed point. Where it bends around a mesh vertex whose angle
// on the outer side is below π, the ring is pushed across the vertex (the
// node operator, the "wrap" rule of S.-Q. Xin, Y. He, C.-W. Fu,
// "Efficiently computing exact geodesic loops within finite steps", IEEE
// TVCG 18(6), 2012): the sleeve's fan around the vertex is replaced by the
// fan on the other side, which strictly shortens the ring. Repeat until no
// vertex qualifies. A ring whose sleeve shrinks to the fan of one vertex
// (or to nothing) has collapsed to a point and is reported as such.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "ropecage/rings/ring.hpp"

namespace ropecage::rings {

struct StretchOptions {
  /// Push the ring across a vertex when its outer-side angle is below π − this (rad).
  double angle_tolerance = 1e-7;
  /// Cap on push rounds (every round pushes all qualifying vertices at once).
  int max_rounds = 5000;
  /// Cap on the steps of the bracketed secant (Illinois) search for where
  /// the ring crosses its first edge; 50 is far more than it needs.
  int bisection_iterations = 50;
  /// A ring shorter than this fraction of the bounding-box diagonal has collapsed.
  double collapse_length = 1e-6;
};

struct StretchResult {
  bool collapsed = false;      ///< shrank to a point (around one vertex or inside one face)
  std::string collapse_reason; ///< why, when collapsed
  bool converged = false;      ///< no vertex left to push across, within max_rounds
  Sleeve sleeve;               ///< final strip of faces
  /// The stretched ring (vertex points merge runs of crossings); empty when
  /// it collapsed before its last strip was measured.
  std::vector<SurfacePoint> points;
  double length = 0;
  int rounds = 0;              ///< push rounds
  int pushes = 0;              ///< vertices pushed across, in all
  bool stopped = false;        ///< ended early because `stop` said so, or `cancel` was set
};

/// Stretches the closed curve whose sleeve is `initial`. `diagonal` is the
/// mesh's bounding-box diagonal (for the collapse length). Throws
/// std::invalid_argument if `initial` is not a valid sleeve. `stop`, when
/// given, is asked after every push round (with the ring as it stands) and
/// ends the stretching when it returns true — the planner uses it to stop a
/// ring that has reached one it already converged. `cancel`, when given, is
/// read before every push round: once set, the stretching ends there with
/// `stopped` set and the ring as it stands (not a result: the planner sets
/// it to end a stability test it no longer needs without waiting for it).
StretchResult stretchRing(const core::SurfaceMesh& mesh, const Sleeve& initial, double diagonal,
                          const StretchOptions& options = {},
                          const std::function<bool(const StretchResult&)>& stop = {},
                          const std::atomic<bool>* cancel = nullptr);

}  // namespace ropecage::rings
