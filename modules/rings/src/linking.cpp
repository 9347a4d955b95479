#include "ropecage/rings/linking.hpp"

#include <algorithm>

namespace ropecage::rings {

bool RingClass::separating() const {
  return std::all_of(homology.begin(), homology.end(), [](int x) { return x == 0; });
}

bool RingClass::linked() const {
  return std::any_of(linking.begin(), linking.end(), [](int x) { return x != 0; });
}

std::vector<int> canonicalSign(std::vector<int> v) {
  for (int x : v) {
    if (x == 0) continue;
    if (x < 0)
      for (int& y : v) y = -y;
    break;
  }
  return v;
}

RingClass classifyRing(const core::SurfaceMesh& mesh, const topology::HomologyBasis& basis, const Sleeve& sleeve) {
  RingClass c;
  std::vector<int> faces;
  faces.reserve(sleeve.portals.size());
  for (int h : sleeve.portals) faces.push_back(core::SurfaceMesh::faceOf(h));
  std::sort(faces.begin(), faces.end());
  c.simple = std::adjacent_find(faces.begin(), faces.end()) == faces.end();
  if (basis.genus == 0) return c;
  c.homology = basis.classOfWalk(mesh, leftChain(mesh, sleeve));
  c.linking = basis.linkingOf(c.homology);
  return c;
}

}  // namespace ropecage::rings
