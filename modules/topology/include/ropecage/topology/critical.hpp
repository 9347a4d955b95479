// ropecage/topology/critical.hpp — critical points of the field by flooding
// (paper §III-A, Reeb graph not built explicitly).
//
// Faces are scored by the largest field value of their vertices and added to
// the flooded region F in ascending order (ties broken by vertex rank, a
// symbolic perturbation). F starts with the faces touching the ground. After
// each insertion the change in the number of boundary loops of F decides
// the face's kind: more loops = splitting, fewer = merging, a face that
// closes a loop = tail (T-critical). The region is treated as a surface
// with boundary whose vertices are split where F touches itself at a vertex
// only, so faces meeting F at a vertex are handled and Euler's relation
//   χ(M) = χ(F₀) + minima − splits − merges + tails
// holds exactly. Loop counting is incremental: loops are traced only from
// the boundary halfedges at the inserted face's corners, all traces walk in
// lock-step and stop when at most one is left, so a non-critical insertion
// costs O(1) and a split or merge O(length of the smaller loop).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"

namespace ropecage::topology {

enum class CriticalKind { Split, Merge, Tail, Minimum };
std::string toString(CriticalKind kind);

struct CriticalPoint {
  int vertex = -1;     ///< vertex of the critical face with the largest field value
  int face = -1;       ///< the critical face
  double value = 0;    ///< field value at `vertex`
  CriticalKind kind = CriticalKind::Split;
  /// T-critical (a tail, local maximum) vs C-critical (everything else).
  bool tCritical() const { return kind == CriticalKind::Tail; }
};

struct FloodResult {
  std::vector<CriticalPoint> points;  ///< in flooding order (ascending value)
  int ground_faces = 0;               ///< |F₀|
  int ground_euler = 0;               ///< χ(F₀)
  int ground_loops = 0;               ///< boundary loops of F₀
  int splits = 0, merges = 0, tails = 0, minima = 0;
  int mesh_euler = 0;                 ///< χ(M) = V − E + F
  /// χ(F₀) + minima − splits − merges + tails, accumulated by the flood.
  int flood_euler = 0;
  int final_loops = 0;                ///< boundary loops when every face is in F (must be 0)
  bool eulerHolds() const { return flood_euler == mesh_euler && final_loops == 0; }
  /// Sorted, deduplicated critical values including 0 and g_max.
  std::vector<double> criticalValues() const;
};

/// Floods the mesh in ascending field order. `field` has one value per
/// vertex, `sources` are the ground vertices. Throws InputError on size
/// mismatch or an empty source set.
FloodResult floodCriticalPoints(const core::SurfaceMesh& mesh, const std::vector<double>& field,
                                const std::vector<int>& sources);

/// The same flood fed one vertex at a time, in ascending field order, as a
/// Dijkstra solver settles them — so that it can run beside the field on
/// another thread (topology::VertexSink). Adding every vertex in (value,
/// index) order and calling finish() gives floodCriticalPoints' result
/// exactly (it is built on this class). The faces whose largest vertex is
/// the one added are inserted at once; the ground faces in the constructor.
/// It keeps a reference to `mesh`, which must outlive it.
class Flooder {
 public:
  /// Throws InputError for an empty or out-of-range source set.
  Flooder(const core::SurfaceMesh& mesh, const std::vector<int>& sources);
  ~Flooder();
  Flooder(const Flooder&) = delete;
  Flooder& operator=(const Flooder&) = delete;
  /// Vertex `vertex` has field value `value`. Throws std::invalid_argument
  /// for a vertex out of range or added before.
  void add(int vertex, double value);
  /// add() would take `vertex`: it is in range and not added yet.
  bool accepts(int vertex) const;
  int added() const;
  /// The critical points found so far, in flooding order (a prefix of
  /// finish()'s when the order holds).
  const std::vector<CriticalPoint>& points() const;
  /// False once a vertex came out of (value, index) order: the result is
  /// then not floodCriticalPoints' (recompute it from the whole field).
  bool ordered() const;
  /// The result, once every vertex is added (std::logic_error otherwise).
  FloodResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ropecage::topology
