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
//
// The solvers are plugins (core::Registry "field_solver", docs/plugins.md):
// "steiner" and "edge_graph" live in the in-tree plugin
// ropecage_field_solvers.so, loaded the first time a field is computed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::topology {

struct FieldOptions {
  /// Back-end by name: "steiner" (Kanai–Suzuki virtual paths) or
  /// "edge_graph" (Dijkstra on mesh edges only; kept to measure the
  /// difference), or one a plugin registers.
  std::string method = "steiner";
  /// The back-end's own options, validated by its factory (unknown keys
  /// rejected): the keys of configs/rings.yaml `field:` other than `method`
  /// and `ground_tolerance`. "steiner": `steiner_points` (Steiner points per
  /// edge, default 2, in [1, 64]; more = closer to exact geodesics, slower).
  /// "edge_graph": none. Null = the back-end's defaults. (A YAML::Node copy
  /// shares the node: use YAML::Clone before changing a copy.)
  YAML::Node solver_options;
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

/// Told each mesh vertex as a solver settles it (its distance final), in
/// ascending distance, on the solver's thread: lets a consumer such as
/// topology::Flooder run beside the field.
class VertexSink {
 public:
  virtual ~VertexSink() = default;
  virtual void settled(int vertex, double distance) = 0;
};

/// A field back-end: geodesic-like distances from `sources` to every vertex.
/// Made by its factory from its own options; must be safe to call from
/// several threads.
class FieldSolver {
 public:
  virtual ~FieldSolver() = default;
  /// Returns one distance per vertex; `graph_nodes` receives the node count.
  virtual std::vector<double> distances(const core::SurfaceMesh& mesh, const std::vector<int>& sources,
                                        int* graph_nodes) const = 0;
  /// distances(), also telling `sink` every vertex as its distance becomes
  /// final, in ascending order (a Dijkstra's settling order). The default
  /// tells it nothing, so a consumer must check that every vertex came.
  virtual std::vector<double> distancesInOrder(const core::SurfaceMesh& mesh, const std::vector<int>& sources,
                                               int* graph_nodes, VertexSink& sink) const {
    (void)sink;
    return distances(mesh, sources, graph_nodes);
  }
  /// The options it runs with, defaults filled in (for result files).
  virtual YAML::Node options() const { return YAML::Node(YAML::NodeType::Map); }
};

/// Registry "field_solver"; in-tree: "steiner", "edge_graph" (ropecage_field_solvers.so).
core::Registry<FieldSolver>& fieldSolvers();

/// The back-end `options.method` made from `options.solver_options` (loads
/// its plugin when needed). Throws InputError for an unknown method (listing
/// the known ones) or a bad option, prefixed with `context` ("config: field").
std::unique_ptr<FieldSolver> makeFieldSolver(const FieldOptions& options, const std::string& context = "field");

/// Reads a `field:` mapping (configs/rings.yaml: method, ground_tolerance,
/// and the solver's own keys) into FieldOptions and checks it by making the
/// solver. Throws InputError naming the key.
FieldOptions readFieldOptions(const YAML::Node& field);

/// Vertices within options.ground_tolerance·diag of the lowest height along `up`.
std::vector<int> groundVertices(const core::SurfaceMesh& mesh, const core::Vec3& up, double tolerance_fraction,
                                double* ground_height = nullptr);

/// One-shot: sources from `up`, then the chosen back-end. Throws InputError on
/// bad options (unknown method, bad solver options, up of zero length).
/// `sink`, when given, is told the vertices as the solver settles them
/// (FieldSolver::distancesInOrder).
FieldResult computeField(const core::SurfaceMesh& mesh, const core::Vec3& up, const FieldOptions& options = {},
                         VertexSink* sink = nullptr);

}  // namespace ropecage::topology
