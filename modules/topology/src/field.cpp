#include "ropecage/topology/field.hpp"

#include "indexed_heap.hpp"

#include <cmath>
#include <limits>

namespace ropecage::topology {

using core::InputError;
using core::SurfaceMesh;
using core::Vec3;

core::Registry<FieldSolver>& fieldSolvers() {
  // Never destroyed: plugins' factories live in it until the process ends.
  static auto* registry = new core::Registry<FieldSolver>(
      "field_solver", {{"steiner", "ropecage_field_solvers.so"}, {"edge_graph", "ropecage_field_solvers.so"}});
  return *registry;
}

std::unique_ptr<FieldSolver> makeFieldSolver(const FieldOptions& options, const std::string& context) {
  return fieldSolvers().create(options.method, options.solver_options, context);
}

FieldOptions readFieldOptions(const YAML::Node& field) {
  FieldOptions o;
  if (!field || field.IsNull()) return o;
  if (!field.IsMap()) throw InputError("config: 'field' must be a mapping");
  YAML::Node solver(YAML::NodeType::Map);
  for (const auto& kv : field) {
    const std::string key = kv.first.as<std::string>();
    try {
      if (key == "method")
        o.method = kv.second.as<std::string>();
      else if (key == "ground_tolerance")
        o.ground_tolerance = kv.second.as<double>();
      else
        solver[key] = YAML::Clone(kv.second);
    } catch (const YAML::Exception&) {
      throw InputError("config: 'field." + key + "' has the wrong type");
    }
  }
  o.solver_options = solver;
  if (!(o.ground_tolerance >= 0) || !std::isfinite(o.ground_tolerance))
    throw InputError("config: 'field.ground_tolerance' must be >= 0");
  makeFieldSolver(o, "config: field");  // unknown method or bad solver option: InputError naming it
  return o;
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

FieldResult computeField(const SurfaceMesh& mesh, const Vec3& up_in, const FieldOptions& options, VertexSink* sink) {
  if (!(up_in.norm() > 0) || !up_in.allFinite()) throw InputError("up direction must be a finite non-zero vector");
  if (!(options.ground_tolerance >= 0) || !std::isfinite(options.ground_tolerance))
    throw InputError("field.ground_tolerance must be >= 0");
  const Vec3 up = up_in.normalized();
  const auto solver = makeFieldSolver(options);
  FieldResult r;
  r.method = options.method;
  r.sources = groundVertices(mesh, up, options.ground_tolerance, &r.ground_height);
  r.values = sink ? solver->distancesInOrder(mesh, r.sources, &r.graph_nodes, *sink)
                  : solver->distances(mesh, r.sources, &r.graph_nodes);
  for (double v : r.values) {
    if (!std::isfinite(v)) throw InputError("field: a vertex is unreachable from the ground (disconnected mesh)");
    r.max_value = std::max(r.max_value, v);
  }
  return r;
}

}  // namespace ropecage::topology
