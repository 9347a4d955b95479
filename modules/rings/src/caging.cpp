#include "ropecage/rings/caging.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ropecage::rings {

using core::SurfaceMesh;

CagingAnalyzer::CagingAnalyzer(const SurfaceMesh& mesh, const std::vector<double>& field, const CagingOptions& o,
                               std::vector<int> landmarks)
    : mesh_(mesh), field_(field), landmarks_(std::move(landmarks)) {
  const int s = std::max(1, o.sweep_levels);
  const double gmax = *std::max_element(field.begin(), field.end());
  for (int j = 0; j < s; ++j) levels_.push_back((j + 0.5) / s * gmax);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const core::Tri& t = mesh.face(f);
    double lo = field[t[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = std::min(lo, field[t[k]]);
      hi = std::max(hi, field[t[k]]);
    }
    if (!(hi > lo) || gmax <= 0) continue;
    const int j0 = std::max(0, static_cast<int>(std::ceil(lo / gmax * s - 0.5)));
    for (int j = j0; j < s && levels_[j] < hi; ++j) {
      const double c = levels_[j];
      if (c <= lo) continue;
      Vec3 pts[2];
      int np = 0;
      for (int k = 0; k < 3 && np < 2; ++k) {
        const int a = t[k], b = t[(k + 1) % 3];
        const double ga = field[a], gb = field[b];
        if ((ga > c) != (gb > c)) {
          const double u = (ga - c) / (ga - gb);
          pts[np++] = (1 - u) * mesh.position(a) + u * mesh.position(b);
        }
      }
      if (np == 2) entries_.push_back({f, j, static_cast<float>((pts[1] - pts[0]).norm())});
    }
  }
}

CagingAnalysis CagingAnalyzer::analyze(const Sleeve& sleeve, const std::vector<SurfacePoint>& ring) const {
  CagingAnalysis r;
  const auto& p = sleeve.portals;
  const int n = static_cast<int>(p.size());
  const int nf = mesh_.numFaces();
  std::vector<int> visit(nf, -1);
  for (int i = 0; i < n; ++i) {
    const int f = SurfaceMesh::faceOf(p[i]);
    if (visit[f] >= 0) r.simple = false;
    visit[f] = i;
  }
  if (!r.simple) {
    r.escape_margin = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  std::vector<int> parent(nf + 2 * n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  auto unite = [&](int a, int b) { parent[find(a)] = find(b); };
  auto leftPiece = [&](int i) { return nf + 2 * i; };
  auto rightPiece = [&](int i) { return nf + 2 * i + 1; };
  auto exitsNext = [&](int i) { return mesh_.twin(p[(i + 1) % n]) == SurfaceMesh::next(p[i]); };
  // Piece of face(h) that holds the whole of edge(h) (h is not a portal edge).
  auto pieceOf = [&](int h) {
    const int g = SurfaceMesh::faceOf(h);
    const int i = visit[g];
    if (i < 0) return g;
    return exitsNext(i) ? leftPiece(i) : rightPiece(i);  // third edge: left when exiting through next
  };
  std::vector<int> portal_index(mesh_.numHalfedges(), -1);
  for (int i = 0; i < n; ++i) portal_index[p[i]] = i;
  for (int e = 0; e < mesh_.numEdges(); ++e) {
    const int h = mesh_.edgeHalfedge(e);
    const int ht = mesh_.twin(h);
    const int i = portal_index[h] >= 0 ? portal_index[h] : portal_index[ht];
    if (i >= 0) {
      const int prev = (i + n - 1) % n;
      unite(leftPiece(i), leftPiece(prev));
      unite(rightPiece(i), rightPiece(prev));
    } else {
      unite(pieceOf(h), pieceOf(ht));
    }
  }
  const int left = find(leftPiece(0)), right = find(rightPiece(0));
  r.separating = left != right;
  if (!r.separating) {
    r.escape_margin = std::numeric_limits<double>::infinity();
    return r;
  }
  // Side of every vertex: 0 left, 1 right.
  const int nv = mesh_.numVertices();
  std::vector<signed char> side(nv, -1);
  for (int v = 0; v < nv; ++v) {
    const int h = mesh_.vertexHalfedge(v);
    const int g = SurfaceMesh::faceOf(h);
    const int i = visit[g];
    int piece;
    if (i < 0) {
      piece = g;
    } else {
      const bool is_left = v == mesh_.tail(p[i]) || (v != mesh_.head(p[i]) && exitsNext(i));
      piece = is_left ? leftPiece(i) : rightPiece(i);
    }
    const int c = find(piece);
    side[v] = c == left ? 0 : (c == right ? 1 : -1);
    if (side[v] >= 0 && field_[v] == 0.0) r.sides[side[v]].touches_ground = true;
  }
  for (int v : landmarks_) r.landmark_sides.push_back(side[v]);
  for (int f = 0; f < nf; ++f) {
    if (visit[f] >= 0) continue;
    const int c = find(f);
    if (c == left) ++r.sides[0].faces;
    if (c == right) ++r.sides[1].faces;
  }
  // Ring's own field range (interpolated at its points).
  double rmin = std::numeric_limits<double>::infinity(), rmax = -rmin;
  for (const SurfacePoint& q : ring) {
    const double g = q.onVertex() ? field_[q.vertex] : (1 - q.t) * field_[q.a] + q.t * field_[q.b];
    rmin = std::min(rmin, g);
    rmax = std::max(rmax, g);
  }
  const int s = static_cast<int>(levels_.size());
  std::vector<double> acc(2 * s, 0.0);
  for (const Entry& en : entries_) {
    const double c = levels_[en.level];
    if (c >= rmin && c <= rmax) continue;
    const core::Tri& t = mesh_.face(en.face);
    int v = -1;
    for (int k = 0; k < 3; ++k)
      if ((c > rmax && field_[t[k]] > c) || (c < rmin && field_[t[k]] < c)) v = t[k];
    if (v < 0 || side[v] < 0) continue;
    acc[side[v] * s + en.level] += en.length;
  }
  const double len = closedLength(ring);
  r.escape_margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    double w = len;
    for (int j = 0; j < s; ++j) w = std::max(w, acc[k * s + j]);
    r.sides[k].width = w;
    r.sides[k].margin = w - len;
    r.escape_margin = std::min(r.escape_margin, r.sides[k].margin);
  }
  return r;
}

}  // namespace ropecage::rings
