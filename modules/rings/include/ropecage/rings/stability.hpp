// ropecage/rings/stability.hpp — only strict local minima are rings (beyond
// the paper's convergence test).
//
// The certificate of certificate.hpp checks first-order optimality: it
// passes a ring through exactly flat vertices (angle π on both sides) that a
// small push would shorten — a circle on a flat cap, a ring on a flat band —
// and rings that are local minima only within less than an edge (a "ladder"
// of rings, each descending onto the next). The stability test displaces the
// ring to each side — its sleeve is replaced by the strip just beyond the
// vertices on that side of it (at most one edge away, usually a fraction of
// one) — and stretches it again with the same operator (stretch.hpp):
//   - both copies come back no shorter than the ring (to `length_tolerance`,
//     relative): a strict local minimum, kept ("stable");
//   - a copy collapses: the ring is no cage at all (it would slide off or
//     shrink to a point when disturbed), dropped;
//   - a copy comes back shorter: the displacement was a homotopy, so the
//     shorter ring is the same class (isotopic for simple rings); it replaces
//     the ring and is tested in turn (at most `max_descents` times).
// Copies that come back to a ring of the same length elsewhere (a symmetric
// twin, or a neutral direction of a developable band) count as coming back:
// the length is what a rope feels.
#pragma once

#include <atomic>

#include "ropecage/rings/stretch.hpp"

namespace ropecage::rings {

struct StabilityOptions {
  bool enabled = true;             ///< test every ring (off: keep every converged ring)
  double length_tolerance = 1e-6;  ///< relative: "comes back" = length ≥ (1 − this)·length
  int max_descents = 16;           ///< cap on replacements by a shorter displaced ring
};

struct StabilityResult {
  bool stable = false;     ///< both displaced copies came back (after `descents` replacements)
  bool collapsed = false;  ///< a displaced copy collapsed: not a cage
  int descents = 0;        ///< times a shorter displaced copy replaced the ring
  StretchResult ring;      ///< the ring after the descents (the input when descents = 0)
  /// Lengths the two displaced copies came back to in the last test (NaN
  /// when a side could not be built, e.g. a strip with no vertex on that side).
  double displaced_length[2] = {0, 0};
  bool cancelled = false;  ///< stopped by the caller's flag before it was decided
};

/// Tests `ring` (a converged stretchRing result). `diagonal` as for stretchRing.
/// `cancel`, when given and set, ends the test within one push round of the
/// displaced stretch under way (stretchRing's `cancel`) with `cancelled` set
/// (the result is then not a test).
StabilityResult settleRing(const core::SurfaceMesh& mesh, const StretchResult& ring, double diagonal,
                           const StretchOptions& stretch, const StabilityOptions& options = {},
                           const std::atomic<bool>* cancel = nullptr);

}  // namespace ropecage::rings
