#include "ropecage/rings/simplify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <queue>

namespace ropecage::rings {

using core::InputError;
using core::SurfaceMesh;
using core::Tri;
using core::Vec3;

namespace {

class Collapser {
 public:
  Collapser(const SurfaceMesh& m, double max_turn, const std::vector<char>* keep)
      : keep_(keep), pos_(m.positions()), faces_(m.faces()), face_alive_(m.numFaces(), 1), vf_(m.numVertices()),
        vertex_alive_(m.numVertices(), 1), parent_(m.numVertices()), cos_turn_(std::cos(max_turn)),
        stamp_(m.numVertices(), 0u) {
    for (int f = 0; f < m.numFaces(); ++f)
      for (int v : faces_[f]) vf_[v].push_back(f);
    std::iota(parent_.begin(), parent_.end(), 0);
    faces_alive_ = m.numFaces();
    vertices_alive_ = m.numVertices();
  }

  int faces() const { return faces_alive_; }

  /// One pass: alive edges shortest first; each vertex takes part in at most
  /// one collapse per pass (so regions grow evenly). Returns the collapses made.
  int pass(int target) {
    // Keys: float length bits (positive floats order like their bits) and the edge index.
    edges_.clear();
    keys_.clear();
    for (size_t f = 0; f < faces_.size(); ++f) {
      if (!face_alive_[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f][k], b = faces_[f][(k + 1) % 3];
        if (a >= b) continue;
        const float len = static_cast<float>((pos_[a] - pos_[b]).squaredNorm());
        std::uint32_t bits;
        std::memcpy(&bits, &len, sizeof(bits));
        keys_.push_back((static_cast<std::uint64_t>(bits) << 32) | static_cast<std::uint32_t>(edges_.size()));
        edges_.push_back({a, b});
      }
    }
    std::sort(keys_.begin(), keys_.end());
    std::vector<char> locked(vertex_alive_.size(), 0);
    int done = 0;
    for (std::uint64_t key : keys_) {
      if (faces_alive_ <= target) break;
      const auto [a, b] = edges_[static_cast<std::uint32_t>(key)];
      if (locked[a] || locked[b] || !vertex_alive_[a] || !vertex_alive_[b]) continue;
      if (tryCollapse(a, b) || tryCollapse(b, a)) {
        locked[a] = locked[b] = 1;
        ++done;
      }
    }
    return done;
  }

  SimplifiedMesh result(int collapses) {
    SimplifiedMesh s;
    const int nv = static_cast<int>(vertex_alive_.size());
    std::vector<int> id(nv, -1);
    std::vector<Vec3> pts;
    for (int v = 0; v < nv; ++v)
      if (vertex_alive_[v]) {
        id[v] = static_cast<int>(pts.size());
        s.fine_of.push_back(v);
        pts.push_back(pos_[v]);
      }
    std::vector<Tri> tris;
    for (size_t f = 0; f < faces_.size(); ++f)
      if (face_alive_[f]) tris.push_back({id[faces_[f][0]], id[faces_[f][1]], id[faces_[f][2]]});
    s.coarse_of.resize(nv);
    for (int v = 0; v < nv; ++v) s.coarse_of[v] = id[root(v)];
    s.mesh = SurfaceMesh(std::move(pts), std::move(tris));
    s.collapses = collapses;
    return s;
  }

 private:
  int root(int v) {
    while (parent_[v] != v) v = parent_[v] = parent_[parent_[v]];
    return v;
  }

  static Vec3 normal(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

  /// Removes u, moving its faces to v, when that keeps the topology and no face turns over.
  bool tryCollapse(int u, int v) {
    if (vertices_alive_ <= 4) return false;
    if (keep_ && (*keep_)[u] && !(*keep_)[v]) return false;
    int shared[2], opposite[2], ns = 0;
    for (int f : vf_[u]) {
      const Tri& t = faces_[f];
      if (t[0] != v && t[1] != v && t[2] != v) continue;
      if (ns == 2) return false;
      shared[ns] = f;
      opposite[ns] = t[0] != u && t[0] != v ? t[0] : (t[1] != u && t[1] != v ? t[1] : t[2]);
      ++ns;
    }
    if (ns != 2 || opposite[0] == opposite[1]) return false;
    // The opposite vertices keep valence >= 3, v gets >= 3 neighbours
    // (on a closed manifold a vertex has as many faces as neighbours).
    if (vf_[opposite[0]].size() < 4 || vf_[opposite[1]].size() < 4) return false;
    if (vf_[u].size() + vf_[v].size() < 7) return false;
    // Link condition: the common neighbours are exactly the two opposite vertices.
    const unsigned mark = nextToken(), seen = nextToken();
    for (int f : vf_[v])
      for (int w : faces_[f]) stamp_[w] = mark;
    int common = 0;
    for (int f : vf_[u])
      for (int w : faces_[f]) {
        if (w == u || w == v) continue;
        if (stamp_[w] == mark) {
          if (w != opposite[0] && w != opposite[1]) return false;
          stamp_[w] = seen;
          ++common;
        }
      }
    if (common != 2) return false;
    // No face of u may turn over or degenerate.
    for (int f : vf_[u]) {
      if (f == shared[0] || f == shared[1]) continue;
      const Tri& t = faces_[f];
      const Vec3 n0 = normal(pos_[t[0]], pos_[t[1]], pos_[t[2]]);
      const Vec3& p0 = t[0] == u ? pos_[v] : pos_[t[0]];
      const Vec3& p1 = t[1] == u ? pos_[v] : pos_[t[1]];
      const Vec3& p2 = t[2] == u ? pos_[v] : pos_[t[2]];
      const Vec3 n1 = normal(p0, p1, p2);
      const double l0 = n0.norm(), l1 = n1.norm();
      if (!(l1 > 1e-12 * (p1 - p0).squaredNorm() + 1e-300)) return false;
      if (l0 > 0 && n0.dot(n1) < cos_turn_ * l0 * l1) return false;
    }
    // Apply.
    for (int k = 0; k < 2; ++k) {
      const int f = shared[k];
      face_alive_[f] = 0;
      --faces_alive_;
      for (int w : faces_[f]) {
        auto& l = vf_[w];
        l.erase(std::find(l.begin(), l.end(), f));
      }
    }
    for (int f : vf_[u]) {
      for (int& w : faces_[f])
        if (w == u) w = v;
      vf_[v].push_back(f);
    }
    vf_[u].clear();
    vertex_alive_[u] = 0;
    --vertices_alive_;
    parent_[u] = v;
    return true;
  }

  const std::vector<char>* keep_;
  const std::vector<Vec3>& pos_;
  std::vector<Tri> faces_;
  std::vector<char> face_alive_;
  std::vector<std::vector<int>> vf_;
  std::vector<char> vertex_alive_;
  std::vector<int> parent_;
  double cos_turn_;
  int faces_alive_ = 0, vertices_alive_ = 0;
  unsigned nextToken() {
    if (++token_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      token_ = 1;
    }
    return token_;
  }
  std::vector<unsigned> stamp_;
  unsigned token_ = 0;
  std::vector<std::pair<int, int>> edges_;
  std::vector<std::uint64_t> keys_;
};

}  // namespace

SimplifiedMesh simplifyMesh(const SurfaceMesh& fine, const SimplifyOptions& o) {
  if (o.target_faces < 4) throw InputError("simplify: target_faces must be >= 4");
  if (!(o.max_normal_turn > 0 && o.max_normal_turn < M_PI)) throw InputError("simplify: max_normal_turn must be in (0, pi)");
  if (o.keep && static_cast<int>(o.keep->size()) != fine.numVertices())
    throw InputError("simplify: keep must have one entry per vertex");
  Collapser c(fine, o.max_normal_turn, o.keep);
  int collapses = 0;
  for (int p = 0; p < o.max_passes && c.faces() > o.target_faces; ++p) {
    const int n = c.pass(o.target_faces);
    collapses += n;
    if (n == 0) break;
  }
  SimplifiedMesh s = c.result(collapses);
  s.reached_target = s.mesh.numFaces() <= o.target_faces;
  return s;
}

std::vector<int> liftWalk(const SurfaceMesh& fine, const SimplifiedMesh& s, const std::vector<int>& walk) {
  std::vector<int> out;
  const int n = static_cast<int>(walk.size());
  if (n < 2) return out;
  // Shortest fine path from fine_of[a] to fine_of[b] inside regions a and b.
  std::vector<double> dist;
  std::vector<int> parent, touched;
  std::vector<int> path;
  for (int i = 0; i < n; ++i) {
    const int a = walk[i], b = walk[(i + 1) % n];
    const int src = s.fine_of[a], dst = s.fine_of[b];
    if (dist.empty()) {
      dist.assign(fine.numVertices(), std::numeric_limits<double>::infinity());
      parent.assign(fine.numVertices(), -1);
    }
    for (int v : touched) {
      dist[v] = std::numeric_limits<double>::infinity();
      parent[v] = -1;
    }
    touched.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist[src] = 0;
    touched.push_back(src);
    heap.emplace(0.0, src);
    bool found = false;
    while (!heap.empty()) {
      const auto [d, x] = heap.top();
      heap.pop();
      if (d > dist[x]) continue;
      if (x == dst) {
        found = true;
        break;
      }
      const int h0 = fine.vertexHalfedge(x);
      int h = h0;
      do {
        const int w = fine.head(h);
        const int cw = s.coarse_of[w];
        if (cw == a || cw == b) {
          const double nd = d + (fine.position(w) - fine.position(x)).norm();
          if (nd < dist[w]) {
            if (std::isinf(dist[w])) touched.push_back(w);
            dist[w] = nd;
            parent[w] = x;
            heap.emplace(nd, w);
          }
        }
        h = fine.rotateCCW(h);
      } while (h != h0);
    }
    if (!found) return {};
    path.clear();
    for (int x = dst; x != src; x = parent[x]) path.push_back(x);
    path.push_back(src);
    // Append src .. (before dst): dst starts the next piece.
    for (auto it = path.rbegin(); it + 1 != path.rend(); ++it) out.push_back(*it);
  }
  return out;
}

}  // namespace ropecage::rings
