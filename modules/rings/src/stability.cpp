#include "ropecage/rings/stability.hpp"

#include <cmath>
#include <limits>

namespace ropecage::rings {

StabilityResult settleRing(const core::SurfaceMesh& mesh, const StretchResult& ring, double diagonal,
                           const StretchOptions& stretch, const StabilityOptions& o, const std::atomic<bool>* cancel) {
  StabilityResult r;
  r.ring = ring;
  if (!o.enabled) {
    r.stable = true;
    return r;
  }
  // After a descent, only the side it went to is tried until it stops
  // paying off; both sides are tried before the ring counts as stable.
  int only_side = -1;
  bool tried_other = false;
  for (;;) {
    const double len = r.ring.length;
    StretchResult best;
    bool have_shorter = false;
    int best_side = -1;
    for (int side = 0; side < 2; ++side) {
      if (only_side >= 0 && side != only_side) continue;
      r.displaced_length[side] = std::numeric_limits<double>::quiet_NaN();
      const Sleeve displaced = displacedSleeve(mesh, r.ring.sleeve, side == 0, 1);
      if (displaced.portals.size() < 3) continue;
      if (cancel && cancel->load(std::memory_order_relaxed)) {
        r.cancelled = true;
        return r;
      }
      StretchResult s = stretchRing(mesh, displaced, diagonal, stretch, {}, cancel);
      if (s.stopped) {  // cancelled during the stretch
        r.cancelled = true;
        return r;
      }
      if (s.collapsed) {
        r.collapsed = true;
        r.stable = false;
        return r;
      }
      r.displaced_length[side] = s.length;
      if (s.length < len * (1 - o.length_tolerance) && (!have_shorter || s.length < best.length)) {
        best = std::move(s);
        have_shorter = true;
        best_side = side;
      }
    }
    if (!have_shorter) {
      if (only_side >= 0 && !tried_other) {  // the descent is over: now the other side
        only_side = 1 - only_side;
        tried_other = true;
        continue;
      }
      r.stable = true;
      return r;
    }
    if (r.descents >= o.max_descents) {
      r.stable = false;
      return r;
    }
    ++r.descents;
    r.ring = std::move(best);
    only_side = best_side;
    tried_other = false;
  }
}

}  // namespace ropecage::rings
