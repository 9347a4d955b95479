#include "ropecage/topology/field.hpp"

#include "indexed_heap.hpp"

#include <cmath>
#include <limits>
#include <queue>

namespace ropecage::topology {

using core::InputError;
using core::SurfaceMesh;
using core::Vec3;

namespace {

/// Dijkstra over vertices and m Steiner points per edge, with implicit
/// neighbours. Node ids: vertex v -> v; Steiner point j (0..m-1) of edge e
/// -> nV + e·m + j, at tail + (j+1)/(m+1)·(head − tail) of edgeHalfedge(e).
class SteinerGraph {
 public:
  SteinerGraph(const SurfaceMesh& mesh, int m) : mesh_(mesh), m_(m), nv_(mesh.numVertices()) {}

  int numNodes() const { return nv_ + mesh_.numEdges() * m_; }

  Vec3 position(int node) const {
    if (node < nv_) return mesh_.position(node);
    const int e = (node - nv_) / m_;
    const int j = (node - nv_) % m_;
    const int h = mesh_.edgeHalfedge(e);
    const double t = double(j + 1) / double(m_ + 1);
    return (1 - t) * mesh_.position(mesh_.tail(h)) + t * mesh_.position(mesh_.head(h));
  }

  /// Steiner point j of edge(h) counted from tail(h).
  int steinerAlong(int h, int j) const {
    const int e = mesh_.edge(h);
    const bool forward = mesh_.edgeHalfedge(e) == h;
    return nv_ + e * m_ + (forward ? j : m_ - 1 - j);
  }

  /// Calls visit(node) for every neighbour of `node`.
  template <class F>
  void forNeighbours(int node, F&& visit) const {
    if (node < nv_) {
      const int h0 = mesh_.vertexHalfedge(node);
      int h = h0;
      do {
        // Along the edge: first Steiner point (or the other vertex).
        visit(m_ > 0 ? steinerAlong(h, 0) : mesh_.head(h));
        // Across the face: Steiner points of the opposite edge.
        const int opp = SurfaceMesh::next(h);
        for (int j = 0; j < m_; ++j) visit(steinerAlong(opp, j));
        h = mesh_.rotateCCW(h);
      } while (h != h0);
      return;
    }
    const int e = (node - nv_) / m_;
    const int j = (node - nv_) % m_;
    const int he = mesh_.edgeHalfedge(e);
    visit(j == 0 ? mesh_.tail(he) : node - 1);
    visit(j == m_ - 1 ? mesh_.head(he) : node + 1);
    for (int h : {he, mesh_.twin(he)}) {
      const int a = SurfaceMesh::next(h);
      const int b = SurfaceMesh::prev(h);
      visit(mesh_.head(a));  // opposite vertex
      for (int k = 0; k < m_; ++k) {
        visit(steinerAlong(a, k));
        visit(steinerAlong(b, k));
      }
    }
  }

 private:
  const SurfaceMesh& mesh_;
  int m_;
  int nv_;
};

std::vector<double> dijkstra(const SurfaceMesh& mesh, const std::vector<int>& sources, int m, int* graph_nodes) {
  const SteinerGraph g(mesh, m);
  const int n = g.numNodes();
  if (graph_nodes) *graph_nodes = n;
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<Vec3> pos(n);
  for (int i = 0; i < n; ++i) pos[i] = g.position(i);
  IndexedHeap heap(n, dist);
  for (int s : sources) {
    dist[s] = 0;
    heap.push(s);
  }
  while (!heap.empty()) {
    const int u = heap.pop();
    const double d = dist[u];
    const Vec3& pu = pos[u];
    g.forNeighbours(u, [&](int w) {
      if (heap.settled(w)) return;
      const double nd = d + (pos[w] - pu).norm();
      if (nd < dist[w]) {
        dist[w] = nd;
        heap.push(w);
      }
    });
  }
  dist.resize(mesh.numVertices());
  return dist;
}

class SteinerSolver final : public FieldSolver {
 public:
  std::vector<double> distances(const SurfaceMesh& mesh, const std::vector<int>& sources, const FieldOptions& o,
                                int* graph_nodes) const override {
    if (o.steiner_points < 1)
      throw InputError("field.steiner_points must be >= 1 for method 'steiner' (got " +
                       std::to_string(o.steiner_points) + "); use method 'edge_graph' for none");
    return dijkstra(mesh, sources, o.steiner_points, graph_nodes);
  }
};

class EdgeGraphSolver final : public FieldSolver {
 public:
  std::vector<double> distances(const SurfaceMesh& mesh, const std::vector<int>& sources, const FieldOptions&,
                                int* graph_nodes) const override {
    return dijkstra(mesh, sources, 0, graph_nodes);
  }
};

}  // namespace

core::Registry<FieldSolver>& fieldSolvers() {
  static core::Registry<FieldSolver>* registry = [] {
    auto* r = new core::Registry<FieldSolver>();
    r->add("steiner", [] { return std::make_unique<SteinerSolver>(); });
    r->add("edge_graph", [] { return std::make_unique<EdgeGraphSolver>(); });
    return r;
  }();
  return *registry;
}

std::vector<int> groundVertices(const SurfaceMesh& mesh, const Vec3& up, double tolerance_fraction,
                                double* ground_height) {
  const int nv = mesh.numVertices();
  double lo = std::numeric_limits<double>::infinity();
  for (int v = 0; v < nv; ++v) lo = std::min(lo, mesh.position(v).dot(up));
  const double tol = tolerance_fraction * mesh.bbox().diagonal();
  std::vector<int> s;
  for (int v = 0; v < nv; ++v)
    if (mesh.position(v).dot(up) <= lo + tol) s.push_back(v);
  if (ground_height) *ground_height = lo;
  return s;
}

FieldResult computeField(const SurfaceMesh& mesh, const Vec3& up_in, const FieldOptions& options) {
  if (!(up_in.norm() > 0) || !up_in.allFinite()) throw InputError("up direction must be a finite non-zero vector");
  if (!(options.ground_tolerance >= 0) || !std::isfinite(options.ground_tolerance))
    throw InputError("field.ground_tolerance must be >= 0");
  const Vec3 up = up_in.normalized();
  const auto solver = fieldSolvers().create(options.method);
  FieldResult r;
  r.method = options.method;
  r.sources = groundVertices(mesh, up, options.ground_tolerance, &r.ground_height);
  r.values = solver->distances(mesh, r.sources, options, &r.graph_nodes);
  for (double v : r.values) {
    if (!std::isfinite(v)) throw InputError("field: a vertex is unreachable from the ground (disconnected mesh)");
    r.max_value = std::max(r.max_value, v);
  }
  return r;
}

}  // namespace ropecage::topology
