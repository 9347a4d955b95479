// ropecage_field_solvers.so — the in-tree field back-ends as a plugin:
// "steiner" (Dijkstra over vertices and Steiner points, Kanai & Suzuki 2001)
// and "edge_graph" (the same with no Steiner points: mesh edges only).
// Registered into topology::fieldSolvers() when the plugin is loaded.
#include <limits>
#include <queue>

#include "ropecage/core/plugin.hpp"
#include "ropecage/topology/field.hpp"

#include "indexed_heap.hpp"

namespace ropecage::topology {

using core::InputError;
using core::SurfaceMesh;
using core::Vec3;

namespace {

/// Dijkstra over vertices and m Steiner points per edge, with implicit
/// neighbours. Node ids: vertex v -> v; Steiner point j (0..m-1) of edge e
/// -> nV + e·m + j, at tail + (j+1)/(m+1)·(head − tail) of edgeHalfedge(e).
/// M ≥ 0 fixes m at compile time (its divisions become shifts and
/// multiplications: the field is on the planner's critical path); M < 0
/// reads it at run time.
template <int M>
class SteinerGraph {
 public:
  SteinerGraph(const SurfaceMesh& mesh, int points) : mesh_(mesh), m_(M >= 0 ? M : points), nv_(mesh.numVertices()) {}

  int numNodes() const { return nv_ + mesh_.numEdges() * m(); }

  Vec3 position(int node) const {
    if (node < nv_) return mesh_.position(node);
    const int e = (node - nv_) / m();
    const int j = (node - nv_) % m();
    const int h = mesh_.edgeHalfedge(e);
    const double t = double(j + 1) / double(m() + 1);
    return (1 - t) * mesh_.position(mesh_.tail(h)) + t * mesh_.position(mesh_.head(h));
  }

  /// Steiner point j of edge(h) counted from tail(h).
  int steinerAlong(int h, int j) const {
    const int e = mesh_.edge(h);
    const bool forward = mesh_.edgeHalfedge(e) == h;
    return nv_ + e * m() + (forward ? j : m() - 1 - j);
  }

  /// Calls visit(node) for every neighbour of `node`.
  template <class F>
  void forNeighbours(int node, F&& visit) const {
    if (node < nv_) {
      const int h0 = mesh_.vertexHalfedge(node);
      int h = h0;
      do {
        // Along the edge: first Steiner point (or the other vertex).
        visit(m() > 0 ? steinerAlong(h, 0) : mesh_.head(h));
        // Across the face: Steiner points of the opposite edge.
        const int opp = SurfaceMesh::next(h);
        for (int j = 0; j < m(); ++j) visit(steinerAlong(opp, j));
        h = mesh_.rotateCCW(h);
      } while (h != h0);
      return;
    }
    const int e = (node - nv_) / m();
    const int j = (node - nv_) % m();
    const int he = mesh_.edgeHalfedge(e);
    visit(j == 0 ? mesh_.tail(he) : node - 1);
    visit(j == m() - 1 ? mesh_.head(he) : node + 1);
    for (int h : {he, mesh_.twin(he)}) {
      const int a = SurfaceMesh::next(h);
      const int b = SurfaceMesh::prev(h);
      visit(mesh_.head(a));  // opposite vertex
      for (int k = 0; k < m(); ++k) {
        visit(steinerAlong(a, k));
        visit(steinerAlong(b, k));
      }
    }
  }

 private:
  const SurfaceMesh& mesh_;
  int m() const { return M >= 0 ? M : m_; }
  int m_;
  int nv_;
};

template <int M>
std::vector<double> dijkstraOn(const SurfaceMesh& mesh, const std::vector<int>& sources, int m, int* graph_nodes,
                               VertexSink* sink) {
  const SteinerGraph<M> g(mesh, m);
  const int n = g.numNodes();
  const int nv = mesh.numVertices();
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
    if (sink && u < nv) sink->settled(u, d);  // the vertices are nodes 0 .. nv − 1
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

std::vector<double> dijkstra(const SurfaceMesh& mesh, const std::vector<int>& sources, int m, int* graph_nodes,
                             VertexSink* sink) {
  switch (m) {
    case 1: return dijkstraOn<1>(mesh, sources, m, graph_nodes, sink);
    case 2: return dijkstraOn<2>(mesh, sources, m, graph_nodes, sink);
    case 3: return dijkstraOn<3>(mesh, sources, m, graph_nodes, sink);
    default: return dijkstraOn<-1>(mesh, sources, m, graph_nodes, sink);
  }
}

/// Options: steiner_points (default 2, in [1, 64]: it multiplies the graph's size).
class SteinerSolver final : public FieldSolver {
 public:
  explicit SteinerSolver(const YAML::Node& options) {
    core::OptionReader r(options);
    r.get("steiner_points", points_);
    r.finish();
    r.check("steiner_points", points_ >= 1 && points_ <= 64, "in [1, 64] (use method 'edge_graph' for none)", points_);
  }
  std::vector<double> distances(const SurfaceMesh& mesh, const std::vector<int>& sources,
                                int* graph_nodes) const override {
    return dijkstra(mesh, sources, points_, graph_nodes, nullptr);
  }
  std::vector<double> distancesInOrder(const SurfaceMesh& mesh, const std::vector<int>& sources, int* graph_nodes,
                                       VertexSink& sink) const override {
    return dijkstra(mesh, sources, points_, graph_nodes, &sink);
  }
  YAML::Node options() const override {
    YAML::Node n(YAML::NodeType::Map);
    n["steiner_points"] = points_;
    return n;
  }

 private:
  int points_ = 2;
};

/// No options.
class EdgeGraphSolver final : public FieldSolver {
 public:
  explicit EdgeGraphSolver(const YAML::Node& options) { core::OptionReader(options).finish(); }
  std::vector<double> distances(const SurfaceMesh& mesh, const std::vector<int>& sources,
                                int* graph_nodes) const override {
    return dijkstra(mesh, sources, 0, graph_nodes, nullptr);
  }
  std::vector<double> distancesInOrder(const SurfaceMesh& mesh, const std::vector<int>& sources, int* graph_nodes,
                                       VertexSink& sink) const override {
    return dijkstra(mesh, sources, 0, graph_nodes, &sink);
  }
};

}  // namespace

}  // namespace ropecage::topology

ROPECAGE_PLUGIN(registrar) {
  using namespace ropecage::topology;
  registrar.add(fieldSolvers(), "steiner", [](const YAML::Node& o) { return std::make_unique<SteinerSolver>(o); });
  registrar.add(fieldSolvers(), "edge_graph", [](const YAML::Node& o) { return std::make_unique<EdgeGraphSolver>(o); });
}
