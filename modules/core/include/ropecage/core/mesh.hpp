// ropecage/core/mesh.hpp — triangle soups and the closed-manifold surface mesh
// with constant-time halfedge adjacency that every algorithm in ropecage uses.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ropecage::core {

using Vec3 = Eigen::Vector3d;
using Tri = std::array<int, 3>;

/// Bad input (file, mesh or parameter): the message names the problem.
/// Command-line tools map it to exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Triangles over a shared vertex array, as loaded: no connectivity, no
/// guarantees. `points` P: #V positions in metres; `triangles` T: #F vertex
/// index triples.
struct TriangleSoup {
  std::vector<Vec3> points;
  std::vector<Tri> triangles;
};

/// Axis-aligned bounding box.
struct BoundingBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  double diagonal() const { return (max - min).norm(); }
};
BoundingBox boundingBox(const std::vector<Vec3>& points);

/// A closed, consistently oriented, 2-manifold triangle mesh with constant
/// time adjacency.
///
/// Halfedges are implicit: halfedge h = 3·f + k runs from face(f)[k] to
/// face(f)[(k+1) % 3], so next/prev/face are arithmetic and only the twin
/// table is stored. Edges are numbered 0..nE-1; edgeHalfedge(e) is one of
/// its two halfedges. The constructor validates its invariants and throws
/// InputError naming the first defect (use core::validate() beforehand for a
/// full report).
class SurfaceMesh {
 public:
  SurfaceMesh() = default;
  SurfaceMesh(std::vector<Vec3> positions, std::vector<Tri> faces);

  int numVertices() const { return static_cast<int>(positions_.size()); }
  int numFaces() const { return static_cast<int>(faces_.size()); }
  int numEdges() const { return static_cast<int>(edge_halfedge_.size()); }
  int numHalfedges() const { return 3 * numFaces(); }

  const std::vector<Vec3>& positions() const { return positions_; }
  const std::vector<Tri>& faces() const { return faces_; }
  const Vec3& position(int v) const { return positions_[v]; }
  const Tri& face(int f) const { return faces_[f]; }

  static int faceOf(int h) { return h / 3; }
  static int next(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static int prev(int h) { return h - h % 3 + (h % 3 + 2) % 3; }
  int twin(int h) const { return twin_[h]; }
  /// Origin vertex of h.
  int tail(int h) const { return faces_[h / 3][h % 3]; }
  /// Target vertex of h.
  int head(int h) const { return faces_[h / 3][(h % 3 + 1) % 3]; }
  int edge(int h) const { return edge_of_[h]; }
  int edgeHalfedge(int e) const { return edge_halfedge_[e]; }
  /// One halfedge leaving v.
  int vertexHalfedge(int v) const { return vertex_halfedge_[v]; }
  /// The next halfedge leaving tail(h), turning counter-clockwise (seen
  /// from outside on an outward-oriented mesh).
  int rotateCCW(int h) const { return twin_[prev(h)]; }
  /// The halfedge from vertex a to vertex b, −1 when a and b share no edge.
  int halfedgeFromTo(int a, int b) const {
    const int h0 = vertexHalfedge(a);
    int h = h0;
    do {
      if (head(h) == b) return h;
      h = rotateCCW(h);
    } while (h != h0);
    return -1;
  }
  /// Vertex-valence (number of edges at v); precomputed.
  int valence(int v) const { return valence_[v]; }

  int eulerCharacteristic() const { return numVertices() - numEdges() + numFaces(); }
  /// Genus of the closed surface, assuming one connected component.
  int genus() const { return (2 - eulerCharacteristic()) / 2; }
  /// Number of connected components.
  int countComponents() const;

  double edgeLength(int e) const;
  Vec3 faceNormal(int f) const;       ///< unit, right-hand rule on face(f)
  double faceArea(int f) const;
  /// Interior angle at tail(h) inside face(h) (between h and prev(h) reversed);
  /// precomputed.
  double cornerAngle(int h) const { return corner_angle_[h]; }
  /// Sum of corner angles at v (2π on a flat interior vertex); precomputed.
  double angleSum(int v) const { return angle_sum_[v]; }
  /// The third vertex of face(h) in the frame of h laid flat: x along h, y
  /// to its left, both in units of h's length (what unfolding a strip of
  /// faces needs per face); precomputed.
  const Eigen::Vector2d& apex(int h) const { return apex_[h]; }
  /// Area-weighted vertex normals (unit), one per vertex.
  std::vector<Vec3> vertexNormals() const;
  /// Signed enclosed volume: > 0 when faces are oriented outward.
  double signedVolume() const;
  BoundingBox bbox() const { return boundingBox(positions_); }

 private:
  std::vector<Vec3> positions_;
  std::vector<Tri> faces_;
  std::vector<int> twin_;
  std::vector<int> edge_of_;
  std::vector<int> edge_halfedge_;
  std::vector<int> vertex_halfedge_;
  std::vector<int> valence_;
  std::vector<double> corner_angle_;
  std::vector<double> angle_sum_;
  std::vector<Eigen::Vector2d> apex_;
};

}  // namespace ropecage::core
