// ropecage/rings/linking.hpp — is a ring linked with the solid? (beyond the
// paper: shared/paper-notes.md, "Beyond the paper").
//
// A ring's homology class is read off its sleeve: the vertices on the
// sleeve's left side form a closed walk of the edge graph homotopic to the
// ring (topology::HomologyBasis::classOfWalk gives its 2g coefficients in the
// tree–cotree basis). Its linking numbers with the solid's g cycles follow
// from the basis' linking matrix (topology/homology.hpp). Then:
//   - class 0  ⇔ the ring bounds on the surface: it is separating (for a
//     simple ring; the union–find test of caging.hpp agrees, and the tests
//     check it does);
//   - a non-zero linking number ⇔ the ring is linked with the solid: a
//     closed rope on it cannot come off without passing through the object,
//     whatever its length ("linked" cage);
//   - non-separating with all linking numbers 0 (e.g. a torus' longitude, a
//     circle along the wall of a bolt hole): it bounds a surface in the air
//     around the object, so a rope there slides off — no cage at all.
// Cost: O(sleeve length · (valence + 2g)) per ring, no 3-D computation.
#pragma once

#include <vector>

#include "ropecage/rings/ring.hpp"
#include "ropecage/topology/homology.hpp"

namespace ropecage::rings {

struct RingClass {
  bool simple = true;         ///< the sleeve crosses every face at most once
  std::vector<int> homology;  ///< 2g coefficients in the basis {X_i} (empty for genus 0)
  std::vector<int> linking;   ///< g linking numbers with the solid basis (empty for genus 0)
  bool separating() const;    ///< homology class 0
  bool linked() const;        ///< some linking number non-zero
};

RingClass classifyRing(const core::SurfaceMesh& mesh, const topology::HomologyBasis& basis, const Sleeve& sleeve);

/// `v` with its sign chosen so that the first non-zero entry is positive
/// (rings are unoriented: a class and its negative are the same ring class).
std::vector<int> canonicalSign(std::vector<int> v);

}  // namespace ropecage::rings
