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

bool isValidStrip(const SurfaceMesh& mesh, const std::vector<int>& portals) {
  const int n = static_cast<int>(portals.size());
  if (n < 2) return false;
  for (int i = 0; i < n; ++i) {
    const int p = portals[i];
    const int q = mesh.twin(portals[i + 1 < n ? i + 1 : 0]);
    if (q != SurfaceMesh::next(p) && q != SurfaceMesh::prev(p)) return false;
  }
  return true;
}

bool isValidSleeve(const SurfaceMesh& mesh, const Sleeve& s) { return isValidStrip(mesh, s.portals); }

double closedLength(const std::vector<SurfacePoint>& pts) {
  double l = 0;
  for (size_t i = 0; i < pts.size(); ++i) l += (pts[(i + 1) % pts.size()].position - pts[i].position).norm();
  return l;
}

}  // namespace ropecage::rings

namespace ropecage::rings {

Vec3 closedCentroid(const std::vector<SurfacePoint>& pts) {
  if (pts.empty()) return Vec3::Zero();
  Vec3 c = Vec3::Zero();
  double total = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec3& a = pts[i].position;
    const Vec3& b = pts[(i + 1) % pts.size()].position;
    const double l = (b - a).norm();
    c += l * 0.5 * (a + b);
    total += l;
  }
  return total > 0 ? Vec3(c / total) : pts.front().position;
}

namespace {

std::vector<int> chain(const SurfaceMesh& mesh, const Sleeve& s, bool left) {
  std::vector<int> c;
  for (int h : s.portals) {
    const int v = left ? mesh.tail(h) : mesh.head(h);
    if (c.empty() || c.back() != v) c.push_back(v);
  }
  while (c.size() > 1 && c.front() == c.back()) c.pop_back();
  return c;
}

/// Removes repeats (a, a) and back-and-forth steps (a, b, a), cyclically.
void cancelBacktracks(std::vector<int>& loop) {
  std::vector<int> st;
  for (int v : loop) {
    if (!st.empty() && st.back() == v) continue;
    if (st.size() >= 2 && st[st.size() - 2] == v) {
      st.pop_back();
      continue;
    }
    st.push_back(v);
  }
  // Cyclic ends: the walk closes from st.back() to st.front().
  size_t b = 0;
  bool changed = true;
  while (changed && st.size() - b >= 3) {
    changed = false;
    if (st.back() == st[b]) {
      st.pop_back();
      changed = true;
    } else if (st[b + 1] == st.back()) {  // ..., x, | a, x, ...: a is a dead end
      ++b;
      changed = true;
    } else if (st[st.size() - 2] == st[b]) {  // ..., a, x | a, ...: x is a dead end
      st.pop_back();
      changed = true;
    }
  }
  loop.assign(st.begin() + static_cast<std::ptrdiff_t>(b), st.end());
  if (loop.size() < 3) loop.clear();
}

}  // namespace

std::vector<int> leftChain(const SurfaceMesh& mesh, const Sleeve& sleeve) { return chain(mesh, sleeve, true); }
std::vector<int> rightChain(const SurfaceMesh& mesh, const Sleeve& sleeve) { return chain(mesh, sleeve, false); }

Sleeve pushedSleeve(const SurfaceMesh& m, std::vector<int> loop, bool left) {
  Sleeve out;
  if (!left) std::reverse(loop.begin(), loop.end());
  cancelBacktracks(loop);
  const int n = static_cast<int>(loop.size());
  if (n < 3) return out;
  std::vector<int> hout(n);
  for (int i = 0; i < n; ++i) {
    hout[i] = m.halfedgeFromTo(loop[i], loop[(i + 1) % n]);
    if (hout[i] < 0) return out;
  }
  // Around loop[i], from hout[i] counter-clockwise to the edge back to
  // loop[i-1]: the fan on the left. The pushed curve crosses its inner edges
  // in clockwise order.
  std::vector<int> fan;
  for (int i = 0; i < n; ++i) {
    const int back = m.twin(hout[(i + n - 1) % n]);
    fan.clear();
    int w = hout[i];
    for (int k = 0; w != back; ++k) {
      if (k >= 32 && k >= m.valence(loop[i]) + 1) break;  // a full turn (counted only past ordinary fans)
      fan.push_back(w);
      w = m.rotateCCW(w);
    }
    if (w != back) return Sleeve{};
    for (size_t k = fan.size(); k-- > 1;) {
      const int p = m.twin(fan[k]);
      // Where the walk turns around a single face, the curve crosses an edge
      // and straight back: cancel the pair.
      if (!out.portals.empty() && out.portals.back() == m.twin(p))
        out.portals.pop_back();
      else
        out.portals.push_back(p);
    }
  }
  std::vector<int>& p = out.portals;
  size_t b = 0;
  while (p.size() - b >= 2 && p[b] == m.twin(p.back())) {
    p.pop_back();
    ++b;
  }
  p.erase(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(b));
  if (!isValidSleeve(m, out)) out.portals.clear();
  return out;
}

Sleeve displacedSleeve(const SurfaceMesh& m, const Sleeve& sleeve, bool left, int rows) {
  std::vector<int> chain = left ? leftChain(m, sleeve) : rightChain(m, sleeve);
  Sleeve s;
  for (int k = 0; k < rows; ++k) {
    // The first push to the right reverses the walk (pushedSleeve): the
    // strip's far chain is then its left one, pushed on to its left.
    s = pushedSleeve(m, chain, left || k > 0);
    if (s.portals.size() < 3) return Sleeve{};
    if (k + 1 < rows) chain = leftChain(m, s);
  }
  return s;
}

}  // namespace ropecage::rings
