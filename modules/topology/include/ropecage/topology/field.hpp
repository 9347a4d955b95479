// ropecage/topology/field.hpp — the approximate geodesic distance (AGD) field
// from the ground, paper §III-A.
//
// Dijkstra on a graph with "virtual paths": `steiner_points` Steiner points
// on every edge, every pair of points of a face that do not share an edge
// linked by a straight segment across the face, consecutive points of an
// edge linked along it. T. Kanai, H. Suzuki, "Approximate shortest path on a
// polyhedral surface and its applications", CAD 33(11), 2001. With zero
// Steiner points it is the plain edge-graph Dijkstra. The graph is never
// stored: neighbours are generated from the halfedge mesh, so memory is
// O(#nodes).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::topology {

struct FieldOptions {
  /// Back-end: "steiner" (Kanai–Suzuki virtual paths) or "edge_graph"
  /// (Dijkstra on mesh edges only; kept to measure the difference).
  std::string method = "steiner";
  /// Steiner points per edge for "steiner" (≥ 1; more = closer to exact
  /// geodesics, slower). Ignored by "edge_graph".
  int steiner_points = 2;
  /// Vertices whose height along `up` is within this fraction of the
  /// bounding-box diagonal of the lowest height are sources ("on the ground").
  double ground_tolerance = 1e-3;
};

struct FieldResult {
  std::vector<double> values;  ///< G per vertex (metres), 0 on the sources
  std::vector<int> sources;    ///< source vertices
  double ground_height = 0;    ///< lowest height along `up`
  double max_value = 0;        ///< g_max
  int graph_nodes = 0;         ///< Dijkstra nodes (vertices + Steiner points)
  std::string method;          ///< back-end that produced it
};

/// A field back-end: geodesic-like distances from `sources` to every vertex.
class FieldSolver {
 public:
  virtual ~FieldSolver() = default;
  /// Returns one distance per vertex; `graph_nodes` receives the node count.
  virtual std::vector<double> distances(const core::SurfaceMesh& mesh, const std::vector<int>& sources,
                                        const FieldOptions& options, int* graph_nodes) const = 0;
};

/// Registry of field back-ends ("steiner", "edge_graph").
core::Registry<FieldSolver>& fieldSolvers();

/// Vertices within options.ground_tolerance·diag of the lowest height along `up`.
std::vector<int> groundVertices(const core::SurfaceMesh& mesh, const core::Vec3& up, double tolerance_fraction,
                                double* ground_height = nullptr);

/// One-shot: sources from `up`, then the chosen back-end. Throws InputError on
/// bad options (unknown method, steiner_points < 1, up of zero length).
FieldResult computeField(const core::SurfaceMesh& mesh, const core::Vec3& up, const FieldOptions& options = {});

}  // namespace ropecage::topology
