#include "ropecage/rings/isocurve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

namespace ropecage::rings {

IsoLoopSet extractIsoLoopSet(const SurfaceMesh& mesh, const std::vector<double>& g, const std::vector<double>& c) {
  IsoLoopSet out;
  const int nl = static_cast<int>(c.size());
  const int nh = mesh.numHalfedges();
  const int nv = mesh.numVertices();
  if (nl == 0) return out;
  for (int j = 1; j < nl; ++j)
    if (!(c[j] > c[j - 1])) throw std::invalid_argument("extractIsoLoopSet: isovalues must be strictly ascending");
  // Portals of level j: halfedges with G(tail) > c_j >= G(head).
  std::vector<int> count(nl + 1, 0);
  auto range = [&](int h, int& j0, int& j1) {
    const double gt = g[mesh.tail(h)], gh = g[mesh.head(h)];
    if (!(gt > gh)) {
      j0 = 0;
      j1 = -1;
      return;
    }
    j0 = static_cast<int>(std::lower_bound(c.begin(), c.end(), gh) - c.begin());      // first c >= G(head)
    j1 = static_cast<int>(std::lower_bound(c.begin(), c.end(), gt) - c.begin()) - 1;  // last c < G(tail)
  };
  for (int h = 0; h < nh; ++h) {
    int j0, j1;
    range(h, j0, j1);
    for (int j = j0; j <= j1; ++j) ++count[j + 1];
  }
  for (int j = 0; j < nl; ++j) count[j + 1] += count[j];
  std::vector<int> portals(count[nl]);
  {
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (int h = 0; h < nh; ++h) {
      int j0, j1;
      range(h, j0, j1);
      for (int j = j0; j <= j1; ++j) portals[fill[j]++] = h;
    }
  }
  std::vector<int> portal_loop(portals.size(), -1);
  // Slot of each portal of level j in `portals`, in the array of j's parity
  // (levels are visited in ascending order, two neighbouring ones at a
  // time); an entry left from level j − 2 fails the range check.
  std::vector<int> slot[2] = {std::vector<int>(nh, -1), std::vector<int>(nh, -1)};
  auto fillSlots = [&](int j) {
    for (int k = count[j]; k < count[j + 1]; ++k) slot[j % 2][portals[k]] = k;
  };
  auto portalIndex = [&](int j, int h) {
    const int k = slot[j % 2][h];
    return k >= count[j] && k < count[j + 1] && portals[k] == h ? k : -1;
  };
  // Trace the loops level by level (same order and content as extractIsoLoops).
  std::vector<int> level_first(nl + 1, 0);
  for (int j = 0; j < nl; ++j) {
    fillSlots(j);
    level_first[j] = static_cast<int>(out.loops.size());
    const double cj = c[j];
    auto above = [&](int v) { return g[v] > cj; };
    for (int k = count[j]; k < count[j + 1]; ++k) {
      if (portal_loop[k] >= 0) continue;
      const int id = static_cast<int>(out.loops.size());
      IsoLoop loop;
      loop.isovalue = cj;
      int h = portals[k];
      int idx = k;
      Vec3 first = Vec3::Zero(), prev = Vec3::Zero();
      bool started = false;
      do {
        portal_loop[idx] = id;
        loop.sleeve.portals.push_back(h);
        const int a = mesh.tail(h), b = mesh.head(h);
        const double t = std::clamp((g[a] - cj) / (g[a] - g[b]), 0.0, 1.0);
        const Vec3 p = (1 - t) * mesh.position(a) + t * mesh.position(b);
        if (started) loop.length += (p - prev).norm();
        else first = p;
        started = true;
        prev = p;
        const int n1 = SurfaceMesh::next(h);
        const int exit = (!above(mesh.tail(n1)) && above(mesh.head(n1))) ? n1 : SurfaceMesh::prev(h);
        h = mesh.twin(exit);
        idx = portalIndex(j, h);
      } while (idx >= 0 && portal_loop[idx] < 0);
      loop.length += (first - prev).norm();
      out.loops.push_back(std::move(loop));
    }
  }
  level_first[nl] = static_cast<int>(out.loops.size());
  const int nloops = static_cast<int>(out.loops.size());
  std::vector<int> parent(nloops);
  for (int i = 0; i < nloops; ++i) parent[i] = i;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  // Arcs: components of each band c_j < G <= c_{j+1}.
  std::vector<int> vstamp(nv, -1), lstamp(nloops, -1);
  std::vector<int> stack, lower_q, uppers;
  for (int j = 0; j + 1 < nl; ++j) {
    if (j == 0) fillSlots(0);
    fillSlots(j + 1);
    const double lo = c[j], hi = c[j + 1];
    for (int a0 = level_first[j]; a0 < level_first[j + 1]; ++a0) {
      if (lstamp[a0] == j) continue;
      lstamp[a0] = j;
      lower_q.assign(1, a0);
      uppers.clear();
      stack.clear();
      auto addUpper = [&](int h) {  // h is a portal of level j+1
        const int idx = portalIndex(j + 1, h);
        if (idx < 0) return;
        const int u = portal_loop[idx];
        if (lstamp[u] == j) return;
        lstamp[u] = j;
        uppers.push_back(u);
        for (int hp : out.loops[u].sleeve.portals) {
          const int v = mesh.head(hp);
          if (g[v] <= lo) {
            const int li = portal_loop[portalIndex(j, hp)];
            if (lstamp[li] != j) {
              lstamp[li] = j;
              lower_q.push_back(li);
            }
          } else if (vstamp[v] != j) {
            vstamp[v] = j;
            stack.push_back(v);
          }
        }
      };
      size_t qi = 0;
      while (qi < lower_q.size() || !stack.empty()) {
        if (qi < lower_q.size()) {
          const int a = lower_q[qi++];
          for (int h : out.loops[a].sleeve.portals) {
            const int v = mesh.tail(h);
            if (g[v] > hi) {
              addUpper(h);
            } else if (vstamp[v] != j) {
              vstamp[v] = j;
              stack.push_back(v);
            }
          }
          continue;
        }
        const int v = stack.back();
        stack.pop_back();
        const int h0 = mesh.vertexHalfedge(v);
        int h = h0;
        do {
          const int w = mesh.head(h);
          if (g[w] > hi) {
            addUpper(mesh.twin(h));
          } else if (g[w] <= lo) {
            const int idx = portalIndex(j, h);
            if (idx >= 0) {
              const int li = portal_loop[idx];
              if (lstamp[li] != j) {
                lstamp[li] = j;
                lower_q.push_back(li);
              }
            }
          } else if (vstamp[w] != j) {
            vstamp[w] = j;
            stack.push_back(w);
          }
          h = mesh.rotateCCW(h);
        } while (h != h0);
      }
      if (lower_q.size() == 1 && uppers.size() == 1) parent[find(uppers[0])] = find(lower_q[0]);
    }
  }
  out.arc.assign(nloops, -1);
  std::vector<int> id_of_root(nloops, -1);
  for (int i = 0; i < nloops; ++i) {
    const int r = find(i);
    if (id_of_root[r] < 0) id_of_root[r] = out.arcs++;
    out.arc[i] = id_of_root[r];
  }
  return out;
}

}  // namespace ropecage::rings
