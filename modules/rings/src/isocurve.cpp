#include "ropecage/rings/isocurve.hpp"

#include <algorithm>
#include <cmath>

namespace ropecage::rings {

using core::SurfaceMesh;

std::vector<IsoLoop> extractIsoLoops(const SurfaceMesh& mesh, const std::vector<double>& g, double c) {
  const int nh = mesh.numHalfedges();
  auto above = [&](int v) { return g[v] > c; };
  // A portal is a halfedge with its tail above and its head below; the curve
  // enters face(h) through it and leaves through the face's other mixed edge.
  std::vector<char> used(nh, 0);
  std::vector<IsoLoop> loops;
  for (int h0 = 0; h0 < nh; ++h0) {
    if (used[h0] || !above(mesh.tail(h0)) || above(mesh.head(h0))) continue;
    IsoLoop loop;
    loop.isovalue = c;
    int h = h0;
    do {
      used[h] = 1;
      loop.sleeve.portals.push_back(h);
      const int a = mesh.tail(h), b = mesh.head(h);
      const double t = std::clamp((g[a] - c) / (g[a] - g[b]), 0.0, 1.0);
      loop.points.push_back(edgePoint(mesh, a, b, t));
      // Exit: the halfedge of this face running below -> above.
      const int n1 = SurfaceMesh::next(h);
      const int exit = (!above(mesh.tail(n1)) && above(mesh.head(n1))) ? n1 : SurfaceMesh::prev(h);
      h = mesh.twin(exit);
    } while (h != h0 && !used[h]);
    loop.length = closedLength(loop.points);
    loops.push_back(std::move(loop));
  }
  return loops;
}

std::vector<double> ringIsovalues(int k, double g_max, const std::vector<double>& critical, bool add_missed) {
  std::vector<double> c;
  if (!(g_max > 0) || k < 1) return c;
  for (int i = 1; i <= k; ++i) c.push_back(double(i) / double(k + 1) * g_max);
  if (add_missed) {
    std::vector<double> cv = critical;
    cv.push_back(0.0);
    cv.push_back(g_max);
    std::sort(cv.begin(), cv.end());
    cv.erase(std::unique(cv.begin(), cv.end()), cv.end());
    const double tau = double(k + 1) / g_max;
    for (size_t j = 0; j + 1 < cv.size(); ++j) {
      if (std::ceil(tau * cv[j]) == std::ceil(tau * cv[j + 1]) && cv[j + 1] > cv[j])
        c.push_back(0.5 * (cv[j] + cv[j + 1]));
    }
  }
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  return c;
}

}  // namespace ropecage::rings
