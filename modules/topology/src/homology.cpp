#include "ropecage/topology/homology.hpp"

#include "indexed_heap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <stdexcept>

namespace ropecage::topology {

using core::InputError;
using core::SurfaceMesh;
using core::Vec3;

namespace {

/// Shortest-path tree of the edge graph from `root` (Dijkstra, ties by vertex index).
void shortestPathTree(const SurfaceMesh& m, int root, HomologyBasis& b) {
  const int nv = m.numVertices();
  b.distance.assign(nv, std::numeric_limits<double>::infinity());
  b.parent_halfedge.assign(nv, -1);
  b.depth.assign(nv, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
  b.distance[root] = 0;
  heap.emplace(0.0, root);
  std::vector<char> done(nv, 0);
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (done[u]) continue;
    done[u] = 1;
    if (b.parent_halfedge[u] >= 0) b.depth[u] = b.depth[m.tail(b.parent_halfedge[u])] + 1;
    const int h0 = m.vertexHalfedge(u);
    int h = h0;
    do {
      const int w = m.head(h);
      if (!done[w]) {
        const double nd = d + (m.position(w) - m.position(u)).norm();
        if (nd < b.distance[w]) {
          b.distance[w] = nd;
          b.parent_halfedge[w] = h;
          heap.emplace(nd, w);
        }
      }
      h = m.rotateCCW(h);
    } while (h != h0);
  }
  for (int v = 0; v < nv; ++v)
    if (!done[v]) throw InputError("homology: vertex " + std::to_string(v) + " is not connected to the root");
}

/// Exact rank-revealing selection of independent columns of an integer matrix.
std::vector<int> independentColumns(const std::vector<std::vector<int>>& M, int rows, int cols, int want) {
  // Fraction-free elimination on the transposed matrix: rows of `basis` are
  // the chosen columns reduced against each other.
  std::vector<std::vector<long long>> basis;
  std::vector<int> pivot_col;
  std::vector<int> chosen;
  for (int k = 0; k < cols && static_cast<int>(chosen.size()) < want; ++k) {
    std::vector<long long> v(rows);
    for (int i = 0; i < rows; ++i) v[i] = M[i][k];
    for (size_t r = 0; r < basis.size(); ++r) {
      const int p = pivot_col[r];
      if (v[p] == 0) continue;
      const long long a = basis[r][p], c = v[p];
      for (int i = 0; i < rows; ++i) v[i] = v[i] * a - basis[r][i] * c;
      long long g = 0;
      for (long long x : v) g = std::gcd(g, x < 0 ? -x : x);
      if (g > 1)
        for (long long& x : v) x /= g;
    }
    int p = -1;
    for (int i = 0; i < rows && p < 0; ++i)
      if (v[i] != 0) p = i;
    if (p < 0) continue;
    basis.push_back(v);
    pivot_col.push_back(p);
    chosen.push_back(k);
  }
  return chosen;
}

/// The loop "tree path + edge h + tree path" of a shortest-path tree given by
/// its depths, distances and parent vertices, from the two paths' meeting
/// vertex round through h and back: its vertices and its length.
template <class ParentOf>
VertexLoop loopThroughEdge(const SurfaceMesh& m, int h, const std::vector<int>& depth,
                           const std::vector<double>& dist, ParentOf&& parent) {
  int a = m.tail(h), b = m.head(h);
  std::vector<int> la{a}, lb{b};
  while (depth[a] > depth[b]) la.push_back(a = parent(a));
  while (depth[b] > depth[a]) lb.push_back(b = parent(b));
  while (a != b) {
    la.push_back(a = parent(a));
    lb.push_back(b = parent(b));
  }
  VertexLoop loop;
  loop.vertices.assign(la.rbegin(), la.rend());
  loop.vertices.insert(loop.vertices.end(), lb.begin(), lb.end() - 1);
  loop.length = dist[m.tail(h)] + dist[m.head(h)] + (m.position(m.head(h)) - m.position(m.tail(h))).norm() -
                2 * dist[a];
  return loop;
}

}  // namespace

bool HomologyBasis::inTree(const SurfaceMesh& m, int h) const {
  return parent_halfedge[m.head(h)] == h || parent_halfedge[m.tail(h)] == m.twin(h);
}

VertexLoop HomologyBasis::treeLoop(const SurfaceMesh& m, int h) const {
  return loopThroughEdge(m, h, depth, distance, [&](int v) { return m.tail(parent_halfedge[v]); });
}

std::vector<int> HomologyBasis::classOfWalk(const SurfaceMesh& m, const std::vector<int>& walk) const {
  std::vector<int> c(2 * genus, 0);
  if (genus == 0) return c;
  const size_t n = walk.size();
  for (size_t i = 0; i < n; ++i) {
    const int a = walk[i], b = walk[(i + 1) % n];
    if (a == b) continue;
    const int h = m.halfedgeFromTo(a, b);
    if (h < 0)
      throw std::invalid_argument("classOfWalk: vertices " + std::to_string(a) + " and " + std::to_string(b) +
                                  " are not adjacent");
    const int e = m.edge(h);
    const int s = m.edgeHalfedge(e) == h ? 1 : -1;
    for (int j = coef_begin[e]; j < coef_begin[e + 1]; ++j) c[coef[j].first] += s * coef[j].second;
  }
  return c;
}

std::vector<int> HomologyBasis::classOfEdge(const SurfaceMesh& m, int h) const {
  std::vector<int> c(2 * genus, 0);
  if (genus == 0) return c;
  const int e = m.edge(h);
  const int s = m.edgeHalfedge(e) == h ? 1 : -1;
  for (int j = coef_begin[e]; j < coef_begin[e + 1]; ++j) c[coef[j].first] += s * coef[j].second;
  return c;
}

std::vector<int> HomologyBasis::linkingOf(const std::vector<int>& cls) const {
  std::vector<int> l(solid_basis.size(), 0);
  for (size_t k = 0; k < solid_basis.size(); ++k)
    for (size_t i = 0; i < cls.size(); ++i) l[k] += cls[i] * linking_matrix[i][solid_basis[k]];
  return l;
}

std::vector<std::vector<Vec3>> HomologyBasis::solidCycles() const {
  std::vector<std::vector<Vec3>> c;
  for (int k : solid_basis) c.push_back(dual_loops[k]);
  return c;
}

HomologyBasis computeHomology(const SurfaceMesh& m, int root, const HomologyOptions& o) {
  const int nv = m.numVertices(), nf = m.numFaces(), ne = m.numEdges();
  if (root < 0 || root >= nv) throw InputError("homology: root vertex " + std::to_string(root) + " out of range");
  if (!(o.push_fraction > 0) || !(o.push_fraction < 0.5))
    throw InputError("homology.push_fraction must be in (0, 0.5)");
  HomologyBasis b;
  b.root = root;
  const int chi = m.eulerCharacteristic();
  if (chi > 2 || (2 - chi) % 2 != 0) throw InputError("homology: Euler characteristic " + std::to_string(chi) +
                                                      " is not that of a closed connected orientable surface");
  b.genus = (2 - chi) / 2;
  shortestPathTree(m, root, b);
  b.coef_begin.assign(ne + 1, 0);
  if (b.genus == 0) return b;

  std::vector<char> tree(ne, 0), cotree(ne, 0);
  for (int v = 0; v < nv; ++v)
    if (b.parent_halfedge[v] >= 0) tree[m.edge(b.parent_halfedge[v])] = 1;
  // Cotree: breadth-first over the dual through non-tree edges.
  std::vector<int> face_parent(nf, -1), face_depth(nf, -1);  // halfedge in the parent crossing into the face
  std::vector<int> queue{0};
  face_depth[0] = 0;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int f = queue[q];
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * f + k;
      const int e = m.edge(h);
      if (tree[e]) continue;
      const int g = SurfaceMesh::faceOf(m.twin(h));
      if (face_depth[g] >= 0) continue;
      face_depth[g] = face_depth[f] + 1;
      face_parent[g] = h;
      cotree[e] = 1;
      queue.push_back(g);
    }
  }
  if (static_cast<int>(queue.size()) != nf) throw InputError("homology: the mesh is not connected");
  for (int e = 0; e < ne; ++e)
    if (!tree[e] && !cotree[e]) b.generators.push_back(m.edgeHalfedge(e));
  if (static_cast<int>(b.generators.size()) != 2 * b.genus)
    throw std::logic_error("homology: " + std::to_string(b.generators.size()) + " leftover edges for genus " +
                           std::to_string(b.genus));

  // Dual loops: crossing sequences (halfedge in the face left behind).
  const int ng = 2 * b.genus;
  std::vector<std::vector<int>> crossings(ng);
  for (int i = 0; i < ng; ++i) {
    const int h = b.generators[i];
    std::vector<int>& c = crossings[i];
    c.push_back(h);
    int fa = SurfaceMesh::faceOf(m.twin(h));  // walk up from here ...
    int fb = SurfaceMesh::faceOf(h);          // ... and down to here
    std::vector<int> up, down;
    while (face_depth[fa] > face_depth[fb]) {
      up.push_back(m.twin(face_parent[fa]));
      fa = SurfaceMesh::faceOf(face_parent[fa]);
    }
    while (face_depth[fb] > face_depth[fa]) {
      down.push_back(face_parent[fb]);
      fb = SurfaceMesh::faceOf(face_parent[fb]);
    }
    while (fa != fb) {
      up.push_back(m.twin(face_parent[fa]));
      fa = SurfaceMesh::faceOf(face_parent[fa]);
      down.push_back(face_parent[fb]);
      fb = SurfaceMesh::faceOf(face_parent[fb]);
    }
    c.insert(c.end(), up.begin(), up.end());
    c.insert(c.end(), down.rbegin(), down.rend());
  }
  // Crossing coefficients: D_i crosses edge(c) from the left of c to its right.
  std::vector<std::pair<int, std::pair<int, int>>> entries;  // (edge, (generator, coefficient))
  for (int i = 0; i < ng; ++i)
    for (int c : crossings[i]) {
      const int e = m.edge(c);
      entries.push_back({e, {i, m.edgeHalfedge(e) == c ? 1 : -1}});
    }
  std::sort(entries.begin(), entries.end());
  b.coef.reserve(entries.size());
  for (const auto& en : entries) {
    ++b.coef_begin[en.first + 1];
    b.coef.push_back(en.second);
  }
  for (int e = 0; e < ne; ++e) b.coef_begin[e + 1] += b.coef_begin[e];

  // Primal loops on the surface, dual loops pushed inside.
  const std::vector<Vec3> vn = m.vertexNormals();
  for (int i = 0; i < ng; ++i) b.primal_loops.push_back(b.treeLoop(m, b.generators[i]));
  for (int i = 0; i < ng; ++i) {
    std::vector<Vec3> poly;
    for (int c : crossings[i]) {
      const int f0 = SurfaceMesh::faceOf(c), f1 = SurfaceMesh::faceOf(m.twin(c));
      const Vec3 a = m.position(m.tail(c)), bb = m.position(m.head(c));
      Vec3 n = m.faceNormal(f0) + m.faceNormal(f1);
      if (n.norm() < 1e-12) n = vn[m.tail(c)] + vn[m.head(c)];
      poly.push_back(0.5 * (a + bb) - o.push_fraction * (bb - a).norm() * n.normalized());
      const core::Tri& t = m.face(f1);
      const Vec3 p0 = m.position(t[0]), p1 = m.position(t[1]), p2 = m.position(t[2]);
      const double mean_edge = ((p1 - p0).norm() + (p2 - p1).norm() + (p0 - p2).norm()) / 3;
      poly.push_back((p0 + p1 + p2) / 3 - o.push_fraction * mean_edge * m.faceNormal(f1));
    }
    b.dual_loops.push_back(std::move(poly));
  }
  // Linking matrix and solid basis.
  b.linking_matrix.assign(ng, std::vector<int>(ng, 0));
  std::vector<std::vector<Vec3>> primal_poly(ng);
  for (int i = 0; i < ng; ++i)
    for (int v : b.primal_loops[i].vertices) primal_poly[i].push_back(m.position(v));
  for (int i = 0; i < ng; ++i)
    for (int k = 0; k < ng; ++k) b.linking_matrix[i][k] = linkingNumber(primal_poly[i], b.dual_loops[k]);
  b.solid_basis = independentColumns(b.linking_matrix, ng, ng, b.genus);
  if (static_cast<int>(b.solid_basis.size()) != b.genus)
    throw std::logic_error("homology: the linking matrix has rank " + std::to_string(b.solid_basis.size()) +
                           ", expected the genus " + std::to_string(b.genus));
  return b;
}

namespace {

/// Per linked class, the shortest distinct loops seen so far.
class LoopStore {
 public:
  LoopStore(const SurfaceMesh& m, int per_class) : m_(m), per_class_(per_class), stamp_(m.numVertices(), -1) {}

  /// Worth building the loop of this length for this class?
  bool wants(const std::vector<int>& key, double length) const {
    const auto it = classes_.find(key);
    if (it == classes_.end()) return true;
    return static_cast<int>(it->second.size()) < 4 * per_class_ || length < it->second.back().length;
  }

  void add(const std::vector<int>& key, VertexLoop loop) {
    auto& list = classes_[key];
    // The same loop found again (from another root): keep the shorter copy.
    ++token_;
    for (int v : loop.vertices) stamp_[v] = token_;
    for (auto& other : list) {
      size_t shared = 0;
      for (int v : other.vertices) shared += stamp_[v] == token_;
      if (2 * shared >= std::min(other.vertices.size(), loop.vertices.size())) {
        if (loop.length < other.length) other = std::move(loop);
        sortList(list);
        return;
      }
    }
    list.push_back(std::move(loop));
    sortList(list);
    if (static_cast<int>(list.size()) > 4 * per_class_) list.pop_back();
  }

  /// The classes of a greedy basis first (shortest class that raises the
  /// rank of the linking vectors, Erickson–Whittlesey's greedy rule), then
  /// the other classes by length, at most max_classes in all.
  std::vector<LinkedLoop> result(int max_classes) const {
    std::vector<std::pair<std::vector<int>, const std::vector<VertexLoop>*>> cls;
    for (const auto& [k, v] : classes_) cls.emplace_back(k, &v);
    std::stable_sort(cls.begin(), cls.end(),
                     [](const auto& a, const auto& b) { return a.second->front().length < b.second->front().length; });
    std::vector<char> pick(cls.size(), 0);
    if (!cls.empty()) {
      std::vector<std::vector<int>> keys;
      for (const auto& c : cls) keys.push_back(c.first);
      for (int c : independentVectors(keys, static_cast<int>(keys.front().size()))) pick[c] = 1;
    }
    int n = 0;
    for (size_t c = 0; c < cls.size(); ++c) n += pick[c];
    for (size_t c = 0; c < cls.size() && n < max_classes; ++c)
      if (!pick[c]) {
        pick[c] = 1;
        ++n;
      }
    std::vector<LinkedLoop> out;
    for (size_t c = 0; c < cls.size(); ++c) {
      if (!pick[c]) continue;
      for (size_t i = 0; i < cls[c].second->size() && static_cast<int>(i) < per_class_; ++i)
        out.push_back({(*cls[c].second)[i], cls[c].first});
    }
    return out;
  }

 private:
  static void sortList(std::vector<VertexLoop>& l) {
    std::stable_sort(l.begin(), l.end(), [](const VertexLoop& a, const VertexLoop& b) { return a.length < b.length; });
  }
  const SurfaceMesh& m_;
  int per_class_;
  std::map<std::vector<int>, std::vector<VertexLoop>> classes_;
  std::vector<int> stamp_;
  int token_ = 0;
};

/// Linking vector of a class, canonical sign; false when not linked or
/// beyond ±max_linking. `flipped` says whether the sign was changed.
bool linkedKey(const HomologyBasis& b, const std::vector<int>& cls, int max_linking, std::vector<int>& key,
               bool& flipped) {
  key = b.linkingOf(cls);
  int first = 0;
  for (int x : key) {
    if (std::abs(x) > max_linking) return false;
    if (first == 0) first = x;
  }
  if (first == 0) return false;
  flipped = first < 0;
  if (flipped)
    for (int& x : key) x = -x;
  return true;
}

}  // namespace

/// Candidate edges of one tree, by loop length through the root.
struct LoopCand {
  double sigma;
  int halfedge;
  std::vector<int> key;
};

struct LinkedLoopSearch::Impl {
  const SurfaceMesh& m;
  const HomologyBasis& b;
  LoopSearchOptions o;
  LoopStore store;
  int nv, ng;
  bool active;   // something to search (genus > 0, classes and loops asked for)
  bool local;    // trees from roots at all
  int searched = 0;
  bool stopped = false;  // max_roots reached: every later root is ignored
  std::vector<int> key;
  std::vector<double> dist;
  std::vector<int> parent, parent_vertex, depth, touched, cls;
  // The tree class of each vertex (the basis coefficients of its tree path
  // from the root) is row pid[v] of `rows` (ng ints each): a vertex shares
  // its parent's row unless the edge between them has coefficients, so a
  // tree copies one int per vertex, and equal row ids mean equal classes.
  std::vector<int> pid, rows;
  std::vector<char> settled, covered;
  // The one-rings as flat arrays in rotation order (from vertexHalfedge, as
  // the mesh walks them), read by every tree: no halfedge arithmetic and
  // no square roots in the relaxations and the loop scans.
  struct Nbr {
    int w;         // the neighbour (head of h)
    int h;         // halfedge u → w
    int twin;      // w → u
    int e;         // its edge
    double len;    // its length
    bool bounded;  // no basis coefficient on the edge
  };
  std::vector<int> ring_begin;
  std::vector<Nbr> nbr;

  Impl(const SurfaceMesh& mesh, const HomologyBasis& basis, const LoopSearchOptions& options)
      : m(mesh), b(basis), o(options), store(mesh, options.per_class), nv(mesh.numVertices()), ng(2 * basis.genus) {
    active = b.genus > 0 && o.max_classes > 0 && o.per_class > 0;
    local = active && o.radius > 0 && static_cast<double>(nv) * ng <= 4e7;
    if (!active) return;
    basisTree();
    if (!local) return;
    dist.assign(nv, std::numeric_limits<double>::infinity());
    parent.assign(nv, -1);
    parent_vertex.assign(nv, -1);
    depth.assign(nv, 0);
    pid.assign(nv, 0);
    settled.assign(nv, 0);
    covered.assign(nv, 0);
    cls.assign(ng, 0);
    const int ne = m.numEdges();
    ring_begin.assign(nv + 1, 0);
    nbr.reserve(2 * static_cast<size_t>(ne));
    std::vector<double> edge_length(ne);
    for (int e = 0; e < ne; ++e) edge_length[e] = m.edgeLength(e);
    for (int u = 0; u < nv; ++u) {
      const int h0 = m.vertexHalfedge(u);
      int h = h0;
      do {
        const int e = m.edge(h);
        nbr.push_back({m.head(h), h, m.twin(h), e, edge_length[e], b.coef_begin[e] == b.coef_begin[e + 1]});
        h = m.rotateCCW(h);
      } while (h != h0);
      ring_begin[u + 1] = static_cast<int>(nbr.size());
    }
  }

  // At most 4·per_class loops built per class and tree.
  template <class LoopOf>
  void buildBest(std::vector<LoopCand>& cands, LoopOf&& loopOf) {
    std::stable_sort(cands.begin(), cands.end(),
                     [](const LoopCand& x, const LoopCand& y) { return x.sigma < y.sigma; });
    std::map<std::vector<int>, int> built;
    for (const LoopCand& c : cands) {
      int& n = built[c.key];
      if (n >= 4 * o.per_class) continue;
      ++n;
      VertexLoop l = loopOf(c.halfedge);
      if (store.wants(c.key, l.length)) store.add(c.key, std::move(l));
    }
  }

  // The basis' own tree: the class of an edge's loop is its coefficient vector.
  void basisTree() {
    bool flipped = false;
    std::vector<LoopCand> cands;
    for (int e = 0; e < m.numEdges(); ++e) {
      if (b.coef_begin[e] == b.coef_begin[e + 1]) continue;
      const int h = m.edgeHalfedge(e);
      if (b.inTree(m, h)) continue;
      if (!linkedKey(b, b.classOfEdge(m, h), o.max_linking, key, flipped)) continue;
      const double sigma = b.distance[m.tail(h)] + b.distance[m.head(h)] + m.edgeLength(e);
      cands.push_back({sigma, flipped ? m.twin(h) : h, key});
    }
    buildBest(cands, [&](int h) { return b.treeLoop(m, h); });
  }

  void addCoef(int h, int* out, int sign) const {  // out += sign · δ(h)
    const int e = m.edge(h);
    const int s = (m.edgeHalfedge(e) == h ? 1 : -1) * sign;
    for (int j = b.coef_begin[e]; j < b.coef_begin[e + 1]; ++j) out[b.coef[j].first] += s * b.coef[j].second;
  }

  // A local tree from `root`, up to `radius`, and its loops.
  void tree(int root) {
    for (int v : touched) {
      dist[v] = std::numeric_limits<double>::infinity();
      parent[v] = -1;
      parent_vertex[v] = -1;
      settled[v] = 0;
      pid[v] = 0;
    }
    touched.clear();
    rows.assign(ng, 0);  // row 0: the root's class, zero
    IndexedHeap heap(nv, dist);
    dist[root] = 0;
    depth[root] = 0;
    touched.push_back(root);
    heap.push(root);
    std::vector<int> order;
    while (!heap.empty()) {
      const int u = heap.pop();
      const double d = dist[u];
      if (d > o.radius) break;
      settled[u] = 1;
      order.push_back(u);
      if (d < o.cover_radius) covered[u] = 1;  // roots this close add little
      if (parent[u] >= 0) {
        const int p = parent_vertex[u];
        depth[u] = depth[p] + 1;
        const int e = m.edge(parent[u]);
        if (b.coef_begin[e] == b.coef_begin[e + 1]) {
          pid[u] = pid[p];
        } else {
          const size_t from = static_cast<size_t>(pid[p]) * ng, to = rows.size();
          rows.resize(to + ng);
          std::copy(rows.begin() + from, rows.begin() + from + ng, rows.begin() + to);
          addCoef(parent[u], &rows[to], 1);
          pid[u] = static_cast<int>(to / ng);
        }
      }
      for (int k = ring_begin[u]; k < ring_begin[u + 1]; ++k) {
        const Nbr& a = nbr[k];
        if (heap.settled(a.w)) continue;
        const double nd = d + a.len;
        if (nd < dist[a.w]) {
          if (std::isinf(dist[a.w])) touched.push_back(a.w);
          dist[a.w] = nd;
          parent[a.w] = a.h;
          parent_vertex[a.w] = u;
          heap.push(a.w);
        }
      }
    }
    // Loops of the local tree: every settled edge not in it.
    auto localLoop = [&](int h) { return loopThroughEdge(m, h, depth, dist, [&](int v) { return parent_vertex[v]; }); };
    bool flipped = false;
    std::vector<LoopCand> cands;
    for (int u : order) {
      const int* pu = &rows[static_cast<size_t>(pid[u]) * ng];
      for (int k = ring_begin[u]; k < ring_begin[u + 1]; ++k) {
        const Nbr& a = nbr[k];
        const int w = a.w;
        if (!(u < w && settled[w] && parent[w] != a.h && parent[u] != a.twin)) continue;
        const int* pw = &rows[static_cast<size_t>(pid[w]) * ng];
        // Most loops bound (same tree class on both ends, no coefficient on the edge).
        if (a.bounded && (pid[u] == pid[w] || std::equal(pu, pu + ng, pw))) continue;
        for (int i = 0; i < ng; ++i) cls[i] = pu[i] - pw[i];
        addCoef(a.h, cls.data(), 1);
        if (linkedKey(b, cls, o.max_linking, key, flipped))
          cands.push_back({dist[u] + dist[w] + a.len, flipped ? a.twin : a.h, key});
      }
    }
    buildBest(cands, localLoop);
  }
};

LinkedLoopSearch::LinkedLoopSearch(const SurfaceMesh& mesh, const HomologyBasis& basis,
                                   const LoopSearchOptions& options)
    : impl_(std::make_unique<Impl>(mesh, basis, options)) {}
LinkedLoopSearch::~LinkedLoopSearch() = default;

bool LinkedLoopSearch::addRoot(int root) {
  Impl& s = *impl_;
  if (!s.local || s.stopped || root < 0 || root >= s.nv || s.covered[root]) return false;
  if (s.searched >= s.o.max_roots) {
    s.stopped = true;
    return false;
  }
  ++s.searched;
  s.tree(root);
  return true;
}

bool LinkedLoopSearch::done() const { return !impl_->local || impl_->stopped; }

std::vector<LinkedLoop> LinkedLoopSearch::result() const {
  if (!impl_->active) return {};
  return impl_->store.result(impl_->o.max_classes);
}

std::vector<LinkedLoop> shortLinkedLoops(const SurfaceMesh& m, const HomologyBasis& b, const LoopSearchOptions& o) {
  LinkedLoopSearch search(m, b, o);
  for (int root : o.roots) {
    if (search.done()) break;
    search.addRoot(root);
  }
  return search.result();
}

std::vector<int> independentVectors(const std::vector<std::vector<int>>& vectors, int want) {
  if (vectors.empty()) return {};
  const int rows = static_cast<int>(vectors[0].size()), cols = static_cast<int>(vectors.size());
  std::vector<std::vector<int>> M(rows, std::vector<int>(cols));
  for (int c = 0; c < cols; ++c) {
    if (static_cast<int>(vectors[c].size()) != rows)
      throw std::invalid_argument("independentVectors: the vectors differ in length");
    for (int i = 0; i < rows; ++i) M[i][c] = vectors[c][i];
  }
  return independentColumns(M, rows, cols, want);
}

// ------------------------------------------------------------- linking ----

namespace {

using Vec2 = Eigen::Vector2d;
double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Linking number from the crossings of one projection, or false when a
/// crossing is too close to degenerate to decide.
bool projectedLinking(const std::vector<Vec3>& A, const std::vector<Vec3>& B, const Vec3& d, int* out) {
  Vec3 u = d.unitOrthogonal();
  Vec3 w = d.cross(u);  // (u, w, d) right-handed: seen from +d, (u, w) is the usual plane orientation
  const int na = static_cast<int>(A.size()), nb = static_cast<int>(B.size());
  std::vector<Vec2> a2(na), b2(nb);
  std::vector<double> az(na), bz(nb);
  double scale = 0;
  Eigen::AlignedBox2d box;
  for (int i = 0; i < na; ++i) {
    a2[i] = Vec2(A[i].dot(u), A[i].dot(w));
    az[i] = A[i].dot(d);
    box.extend(a2[i]);
  }
  for (int i = 0; i < nb; ++i) {
    b2[i] = Vec2(B[i].dot(u), B[i].dot(w));
    bz[i] = B[i].dot(d);
    box.extend(b2[i]);
  }
  for (const Vec3& p : A) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  for (const Vec3& p : B) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  scale = std::max(scale, 1e-300);
  const double orient_tol = 1e-13 * scale * scale;
  const double height_tol = 1e-12 * scale;
  // Uniform grid over the projected box holding B's segments.
  const Vec2 lo = box.min(), ext = (box.max() - box.min()).cwiseMax(Vec2::Constant(1e-300));
  const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(na + nb))));
  const double sx = cells / ext.x(), sy = cells / ext.y();
  auto cx = [&](double x) { return std::clamp(static_cast<int>((x - lo.x()) * sx), 0, cells - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<int>((y - lo.y()) * sy), 0, cells - 1); };
  std::vector<int> start(cells * cells + 1, 0);
  auto forCells = [&](const Vec2& p, const Vec2& q, auto&& fn) {
    const int x0 = cx(std::min(p.x(), q.x())), x1 = cx(std::max(p.x(), q.x()));
    const int y0 = cy(std::min(p.y(), q.y())), y1 = cy(std::max(p.y(), q.y()));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) fn(y * cells + x);
  };
  for (int j = 0; j < nb; ++j) forCells(b2[j], b2[(j + 1) % nb], [&](int c) { ++start[c + 1]; });
  for (int c = 0; c < cells * cells; ++c) start[c + 1] += start[c];
  std::vector<int> items(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int j = 0; j < nb; ++j) forCells(b2[j], b2[(j + 1) % nb], [&](int c) { items[fill[c]++] = j; });
  }
  std::vector<int> seen(nb, -1);
  int over_a = 0, over_b = 0;
  bool ok = true;
  for (int i = 0; i < na && ok; ++i) {
    const Vec2 &p0 = a2[i], &p1 = a2[(i + 1) % na];
    const double z0 = az[i], z1 = az[(i + 1) % na];
    forCells(p0, p1, [&](int c) {
      for (int k = start[c]; k < start[c + 1] && ok; ++k) {
        const int j = items[k];
        if (seen[j] == i) continue;
        seen[j] = i;
        const Vec2 &q0 = b2[j], &q1 = b2[(j + 1) % nb];
        // Quick reject on boxes.
        if (std::max(p0.x(), p1.x()) < std::min(q0.x(), q1.x()) || std::max(q0.x(), q1.x()) < std::min(p0.x(), p1.x()) ||
            std::max(p0.y(), p1.y()) < std::min(q0.y(), q1.y()) || std::max(q0.y(), q1.y()) < std::min(p0.y(), p1.y()))
          continue;
        const Vec2 r = p1 - p0, s = q1 - q0;
        const double o1 = cross2(r, q0 - p0), o2 = cross2(r, q1 - p0);
        const double o3 = cross2(s, p0 - q0), o4 = cross2(s, p1 - q0);
        if (std::abs(o1) < orient_tol || std::abs(o2) < orient_tol || std::abs(o3) < orient_tol ||
            std::abs(o4) < orient_tol) {
          // Near-touching in the projection: fine when clearly apart anyway.
          const bool apart = (o1 > orient_tol && o2 > orient_tol) || (o1 < -orient_tol && o2 < -orient_tol) ||
                             (o3 > orient_tol && o4 > orient_tol) || (o3 < -orient_tol && o4 < -orient_tol);
          if (!apart) ok = false;
          continue;
        }
        if ((o1 > 0) == (o2 > 0) || (o3 > 0) == (o4 > 0)) continue;
        const double t = o3 / (o3 - o4);  // along A
        const double v = o1 / (o1 - o2);  // along B
        const double za = z0 + t * (z1 - z0);
        const double zb = bz[j] + v * (bz[(j + 1) % nb] - bz[j]);
        if (std::abs(za - zb) < height_tol) {
          ok = false;
          continue;
        }
        const double c2 = cross2(r, s);
        if (za > zb)
          over_a += c2 > 0 ? 1 : -1;  // A over B: sign of (over × under)
        else
          over_b += c2 > 0 ? -1 : 1;  // B over A: sign of (s × r)
      }
    });
  }
  if (!ok || over_a != over_b) return false;
  *out = over_a;
  return true;
}

}  // namespace

int linkingNumber(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() < 2 || b.size() < 2) return 0;
  static const Vec3 dirs[] = {Vec3(0.2673, 0.5345, 0.8018), Vec3(-0.6123, 0.3312, 0.7181), Vec3(0.5812, -0.7409, 0.3366),
                              Vec3(0.8861, 0.1732, -0.4299), Vec3(-0.3019, -0.8745, 0.3797), Vec3(0.1179, 0.9557, 0.2697),
                              Vec3(0.7433, 0.6077, 0.2797), Vec3(-0.9121, 0.2107, -0.3516), Vec3(0.0631, -0.2417, 0.9683),
                              Vec3(0.4472, -0.1211, -0.8863), Vec3(-0.2213, 0.7789, -0.5868), Vec3(0.6955, -0.3511, -0.6269)};
  for (const Vec3& d : dirs) {
    int lk = 0;
    if (projectedLinking(a, b, d.normalized(), &lk)) return lk;
  }
  throw std::runtime_error("linkingNumber: the curves touch (no projection separates their crossings)");
}

double gaussLinkingIntegral(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double total = 0;
  const size_t na = a.size(), nb = b.size();
  auto unit = [](const Vec3& v) {
    const double n = v.norm();
    return n > 0 ? Vec3(v / n) : Vec3::Zero();
  };
  auto asinc = [](double x) { return std::asin(std::clamp(x, -1.0, 1.0)); };
  for (size_t i = 0; i < na; ++i) {
    const Vec3 &p1 = a[i], &p2 = a[(i + 1) % na];
    for (size_t j = 0; j < nb; ++j) {
      const Vec3 &p3 = b[j], &p4 = b[(j + 1) % nb];
      const Vec3 r13 = p3 - p1, r14 = p4 - p1, r23 = p3 - p2, r24 = p4 - p2;
      const Vec3 n1 = unit(r13.cross(r14)), n2 = unit(r14.cross(r24)), n3 = unit(r24.cross(r23)),
                 n4 = unit(r23.cross(r13));
      const double omega = asinc(n1.dot(n2)) + asinc(n2.dot(n3)) + asinc(n3.dot(n4)) + asinc(n4.dot(n1));
      const double s = (p4 - p3).cross(p2 - p1).dot(r13);
      total += s > 0 ? omega : (s < 0 ? -omega : 0.0);
    }
  }
  return total / (4 * M_PI);
}

}  // namespace ropecage::topology
