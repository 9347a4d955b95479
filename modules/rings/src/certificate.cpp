#include "ropecage/rings/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ropecage::rings {

using core::SurfaceMesh;

namespace {

double angleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// Faces that contain point p (up to the fan of a vertex).
void facesOf(const SurfaceMesh& m, const SurfacePoint& p, std::vector<int>& out) {
  out.clear();
  if (p.onVertex()) {
    const int h0 = m.vertexHalfedge(p.vertex);
    int h = h0;
    do {
      out.push_back(SurfaceMesh::faceOf(h));
      h = m.rotateCCW(h);
    } while (h != h0);
    return;
  }
  const int h = findHalfedge(m, p.a, p.b);
  if (h < 0) return;
  out.push_back(SurfaceMesh::faceOf(h));
  out.push_back(SurfaceMesh::faceOf(m.twin(h)));
}

/// Angular coordinates of points p and q around v (0 at vertexHalfedge(v),
/// CCW) in one walk round v; NaN for a point not in v's fan.
void angularCoordinates(const SurfaceMesh& m, int v, const SurfacePoint& p, const SurfacePoint& q, double& phi_p,
                        double& phi_q) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  phi_p = phi_q = nan;
  const int h0 = m.vertexHalfedge(v);
  int h = h0;
  double phi = 0;
  const Vec3& pv = m.position(v);
  // Coordinate of point a if it lies on edge v–x or inside the angle (x, y).
  auto at = [&](const SurfacePoint& a, int x, int y) {
    if (a.onVertex()) return a.vertex == x ? phi : nan;
    if ((a.a == v && a.b == x) || (a.b == v && a.a == x)) return phi;
    if ((a.a == x && a.b == y) || (a.a == y && a.b == x)) return phi + angleBetween(m.position(x) - pv, a.position - pv);
    return nan;
  };
  do {
    const int x = m.head(h);
    const int y = m.tail(SurfaceMesh::prev(h));
    if (std::isnan(phi_p)) phi_p = at(p, x, y);
    if (std::isnan(phi_q)) phi_q = at(q, x, y);
    if (!std::isnan(phi_p) && !std::isnan(phi_q)) return;
    phi += m.cornerAngle(h);
    h = m.rotateCCW(h);
  } while (h != h0);
}

}  // namespace

int findHalfedge(const SurfaceMesh& m, int a, int b) { return m.halfedgeFromTo(a, b); }

int commonFace(const SurfaceMesh& m, const SurfacePoint& p, const SurfacePoint& q) {
  std::vector<int> fp, fq;
  facesOf(m, p, fp);
  facesOf(m, q, fq);
  for (int f : fp)
    if (std::find(fq.begin(), fq.end(), f) != fq.end()) return f;
  return -1;
}

bool vertexSideAngles(const SurfaceMesh& m, int v, const SurfacePoint& prev, const SurfacePoint& next, double* ccw,
                      double* cw) {
  double a, b;
  angularCoordinates(m, v, prev, next, a, b);
  if (std::isnan(a) || std::isnan(b)) return false;
  const double total = m.angleSum(v);
  double d = std::fmod(b - a, total);
  if (d < 0) d += total;
  *ccw = d;
  *cw = total - d;
  return true;
}

double Certificate::residual() const {
  if (!faces_ok) return std::numeric_limits<double>::infinity();
  return std::max(edge_residual, vertex_residual);
}

Certificate certify(const SurfaceMesh& m, const std::vector<SurfacePoint>& ring) {
  Certificate c;
  c.min_vertex_angle = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(ring.size());
  if (n < 2) {
    c.faces_ok = false;
    return c;
  }
  for (int i = 0; i < n; ++i) {
    const SurfacePoint& p = ring[(i + n - 1) % n];
    const SurfacePoint& x = ring[i];
    const SurfacePoint& q = ring[(i + 1) % n];
    if (commonFace(m, x, q) < 0) c.faces_ok = false;
    if (x.onVertex()) {
      double ccw = 0, cw = 0;
      if (!vertexSideAngles(m, x.vertex, p, q, &ccw, &cw)) {
        c.faces_ok = false;
        continue;
      }
      ++c.vertex_points;
      const double s = std::min(ccw, cw);
      c.min_vertex_angle = std::min(c.min_vertex_angle, s);
      c.vertex_residual = std::max(c.vertex_residual, M_PI - s);
    } else {
      const int fp = commonFace(m, p, x);
      const int fq = commonFace(m, x, q);
      double res;
      if (fp < 0 || fq < 0) {
        c.faces_ok = false;
        continue;
      }
      const Vec3 ea = m.position(x.a) - x.position;
      const Vec3 dp = p.position - x.position;
      const Vec3 dq = q.position - x.position;
      if (dp.norm() == 0 || dq.norm() == 0 || ea.norm() == 0) {
        res = 0;  // coincident points: no angle to measure
      } else if (fp == fq && !(p.onVertex() && (p.vertex == x.a || p.vertex == x.b)) &&
                 !(q.onVertex() && (q.vertex == x.a || q.vertex == x.b))) {
        res = M_PI;  // leaves through the edge it came in by
      } else {
        res = std::abs(M_PI - (angleBetween(dp, ea) + angleBetween(ea, dq)));
      }
      c.edge_residual = std::max(c.edge_residual, res);
    }
  }
  if (c.vertex_points == 0) c.vertex_residual = 0;
  return c;
}

}  // namespace ropecage::rings
