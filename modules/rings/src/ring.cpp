#include "ropecage/rings/ring.hpp"

namespace ropecage::rings {

using core::SurfaceMesh;

SurfacePoint edgePoint(const SurfaceMesh& mesh, int a, int b, double t) {
  SurfacePoint p;
  p.a = a;
  p.b = b;
  p.t = t;
  p.position = (1 - t) * mesh.position(a) + t * mesh.position(b);
  return p;
}

SurfacePoint vertexPoint(const SurfaceMesh& mesh, int v) {
  SurfacePoint p;
  p.vertex = v;
  p.position = mesh.position(v);
  return p;
}

bool isValidSleeve(const SurfaceMesh& mesh, const Sleeve& s) {
  const int n = static_cast<int>(s.portals.size());
  if (n < 2) return false;
  for (int i = 0; i < n; ++i) {
    const int p = s.portals[i];
    const int q = mesh.twin(s.portals[(i + 1) % n]);
    if (q != SurfaceMesh::next(p) && q != SurfaceMesh::prev(p)) return false;
  }
  return true;
}

double closedLength(const std::vector<SurfacePoint>& pts) {
  double l = 0;
  for (size_t i = 0; i < pts.size(); ++i) l += (pts[(i + 1) % pts.size()].position - pts[i].position).norm();
  return l;
}

}  // namespace ropecage::rings
