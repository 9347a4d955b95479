#include "ropecage/grasp/frame.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

namespace ropecage::grasp {

using core::InputError;

std::string ringDefect(const rings::PlannedRing& ring, double min_length) {
  const size_t n = ring.points.size();
  if (n < 2) return "bad ring: " + std::to_string(n) + " point" + (n == 1 ? "" : "s") + " (need at least 2)";
  if (ring.normals.size() != n)
    return "bad ring: " + std::to_string(n) + " points but " + std::to_string(ring.normals.size()) + " normals";
  for (size_t i = 0; i < n; ++i) {
    if (!ring.points[i].position.allFinite()) return "bad ring: non-finite position at point " + std::to_string(i);
    if (!ring.normals[i].allFinite()) return "bad ring: non-finite normal at point " + std::to_string(i);
    if (!(ring.normals[i].norm() > 1e-12)) return "bad ring: zero normal at point " + std::to_string(i);
  }
  const double length = rings::closedLength(ring.points);
  if (length == 0) return "degenerate ring: all " + std::to_string(n) + " points coincide (length 0)";
  if (!(length > min_length)) {
    std::ostringstream o;
    o << "degenerate ring: length " << length << " m is not above " << min_length << " m";
    return o.str();
  }
  return "";
}

std::vector<RingSample> sampleRing(const rings::PlannedRing& ring, int count) {
  const std::string defect = ringDefect(ring, 0);
  if (!defect.empty()) throw InputError(defect);
  if (count < 1) throw InputError("sampleRing: count must be >= 1 (got " + std::to_string(count) + ")");
  const int n = static_cast<int>(ring.points.size());
  std::vector<double> cum(n + 1, 0.0);  // arc length at the start of segment i (i → i+1)
  for (int i = 0; i < n; ++i)
    cum[i + 1] = cum[i] + (ring.points[(i + 1) % n].position - ring.points[i].position).norm();
  const double total = cum[n];
  std::vector<RingSample> out;
  out.reserve(count);
  int seg = 0;
  for (int k = 0; k < count; ++k) {
    const double s = total * k / count;
    while (seg < n - 1 && cum[seg + 1] <= s) ++seg;
    // Skip zero-length segments so the tangent is defined.
    int useg = seg;
    for (int guard = 0; guard < n && cum[useg + 1] - cum[useg] <= 0; ++guard) useg = (useg + 1) % n;
    const Vec3& a = ring.points[seg].position;
    const Vec3& b = ring.points[(seg + 1) % n].position;
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    RingSample r;
    r.position = (1 - t) * a + t * b;
    const Vec3 na = ring.normals[seg].normalized(), nb = ring.normals[(seg + 1) % n].normalized();
    const Vec3 nm = (1 - t) * na + t * nb;
    r.normal = nm.norm() > 1e-9 ? Vec3(nm.normalized()) : (t <= 0.5 ? na : nb);
    r.tangent = (ring.points[(useg + 1) % n].position - ring.points[useg].position).normalized();
    out.push_back(r);
  }
  return out;
}

HandFrame handFrame(const Vec3& n_r, const Vec3& n_next, const Vec3& tangent, double parallel_tolerance) {
  HandFrame f;
  const Vec3 x = n_r.normalized();
  Vec3 z = n_next.normalized().cross(x);
  if (!(z.norm() >= parallel_tolerance)) {
    f.degenerate = true;
    Vec3 t = tangent - tangent.dot(x) * x;
    if (t.norm() > 1e-9 && t.allFinite()) {
      z = t.normalized().cross(x);
    } else {
      z = x.unitOrthogonal();
    }
  }
  z.normalize();
  const Vec3 y = z.cross(x).normalized();
  z = x.cross(y);  // exactly orthogonal to x and y after rounding
  f.rotation.col(0) = x;
  f.rotation.col(1) = y;
  f.rotation.col(2) = z;
  return f;
}

namespace {

/// Normal of the least-squares plane of P[first..first+count) (cyclic), or
/// zero when the points are (nearly) collinear. `centroid` receives their mean.
Vec3 planeNormal(const std::vector<RingSample>& P, int first, int count, Vec3& centroid) {
  const int n = static_cast<int>(P.size());
  centroid.setZero();
  for (int j = 0; j < count; ++j) centroid += P[((first + j) % n + n) % n].position;
  centroid /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j = 0; j < count; ++j) {
    const Vec3 d = P[((first + j) % n + n) % n].position - centroid;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov);  // eigenvalues ascending
  const Eigen::Vector3d ev = es.eigenvalues();
  if (!(ev[2] > 0) || ev[1] < 1e-6 * ev[2]) return Vec3::Zero();
  return es.eigenvectors().col(0).normalized();
}

}  // namespace

HandFrame ringFrame(const std::vector<RingSample>& P, int k, double parallel_tolerance) {
  const int n = static_cast<int>(P.size());
  if (n < 3) throw InputError("ringFrame: need at least 3 samples (got " + std::to_string(n) + ")");
  const Vec3& p = P[k].position;
  Vec3 t = P[(k + 1) % n].position - P[(k + n - 1) % n].position;
  const int half = std::max(1, n / 4);
  Vec3 centroid;
  Vec3 z = planeNormal(P, k - half, 2 * half + 1, centroid);
  if (z.isZero()) z = planeNormal(P, 0, n, centroid);
  if (z.isZero() || !(t.norm() > 0)) {
    const HandFrame f = handFrame(P[k].normal, P[(k + 1) % n].normal, P[k].tangent, parallel_tolerance);
    HandFrame g = f;
    g.degenerate = true;
    return g;
  }
  const Vec3 y = t.normalized();
  z = z - z.dot(y) * y;
  if (!(z.norm() > 1e-9)) {  // the tangent is normal to the plane: no frame from it
    HandFrame g = handFrame(P[k].normal, P[(k + 1) % n].normal, P[k].tangent, parallel_tolerance);
    g.degenerate = true;
    return g;
  }
  z.normalize();
  Vec3 x = y.cross(z);
  const double into = (centroid - p).dot(x);
  if (into < 0 || (into == 0 && x.dot(P[k].normal) < 0)) {
    x = -x;
    z = -z;
  }
  HandFrame f;
  f.rotation.col(0) = x;
  f.rotation.col(1) = y;
  f.rotation.col(2) = x.cross(y);
  return f;
}

}  // namespace ropecage::grasp
