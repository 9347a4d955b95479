// ropecage/grasp/section.hpp — planar cross-sections of a closed mesh and
// what a closed hand loop encloses in them: the geometric evidence behind
// every caging claim of the grasp planner (issue 11; the paper, Kwok et al.,
// "Rope Caging and Grasping", ICRA 2016, §IV, only states that "caging holds
// when the gripper's finger ring is larger than the stretched ring" — this is
// the test that makes it checkable).
//
// Slicing: a bounding-volume hierarchy over the triangles (built once per
// mesh) finds the faces that straddle a plane inside a query ball. Each such
// face gives one segment; a vertex exactly on the plane counts as below it
// (symbolic perturbation), so every crossed edge is shared by exactly two
// crossed faces and the segments link, by mesh edge, into chains — closed
// curves, or open ones where the curve leaves the ball. Segments are oriented
// from the face's descending crossing to its ascending one (in the face's
// counter-clockwise order), which on an outward-oriented mesh keeps the solid
// on the left seen from the plane normal's side: a piece's outer boundary
// runs counter-clockwise (signed area > 0), a hole in it clockwise.
//
// Plane coordinates: a point p maps to ((p − origin)·e1, (p − origin)·e2)
// with e1, e2 orthonormal; the plane normal is e1 × e2.
#pragma once

#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"

namespace ropecage::grasp {

using Vec2 = Eigen::Vector2d;

/// One curve of a section.
struct SectionChain {
  std::vector<Vec2> points;  ///< in order along the curve (solid on its left); a closed chain does not repeat its first point
  bool closed = true;        ///< false: the curve leaves the query ball (its two ends are on the ball's boundary)
  double area = 0;           ///< signed area (closed chains; 0 for open ones): > 0 outer boundary, < 0 a hole
  Eigen::AlignedBox2d box;   ///< bounding box of the points
};

/// The object's section by a plane.
struct Section {
  std::vector<SectionChain> chains;
  int faces = 0;  ///< faces crossed (one segment each)
};

/// Slices one mesh by any number of planes (the hierarchy is built once).
class MeshSlicer {
 public:
  /// Keeps a reference to `mesh`: it must outlive the slicer.
  explicit MeshSlicer(const core::SurfaceMesh& mesh);
  ~MeshSlicer();
  MeshSlicer(MeshSlicer&&) noexcept;
  MeshSlicer& operator=(MeshSlicer&&) noexcept;

  /// The section by the plane through `origin` spanned by the orthonormal
  /// `e1`, `e2`, restricted to the faces whose bounding box meets the ball of
  /// `radius` around `ball_centre` (infinite radius: the whole mesh).
  Section slice(const core::Vec3& origin, const core::Vec3& e1, const core::Vec3& e2, const core::Vec3& ball_centre,
                double radius = std::numeric_limits<double>::infinity()) const;

  double buildMs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- planar polygon helpers (polygons: vertex lists, closing edge implied) ----

/// Signed area (> 0 counter-clockwise).
double signedArea(const std::vector<Vec2>& polygon);
/// Length of the polyline; `closed` adds the edge from the last point to the first.
double polylineLength(const std::vector<Vec2>& points, bool closed);
/// Even–odd point-in-polygon test.
bool insidePolygon(const std::vector<Vec2>& polygon, const Vec2& q);
/// Convex hull, counter-clockwise, no collinear points, first point not repeated
/// (Andrew's monotone chain). Fewer than 3 distinct points: those points.
std::vector<Vec2> convexHull(std::vector<Vec2> points);
/// Smallest distance from q to the polyline.
double distanceToPolyline(const std::vector<Vec2>& points, bool closed, const Vec2& q);
/// Smallest distance between two polylines (0 when they cross).
double distanceBetween(const std::vector<Vec2>& a, bool a_closed, const std::vector<Vec2>& b, bool b_closed);
/// Whether any edge of the closed polygon `loop` meets any edge of `chain`
/// (the loop's edges in a uniform grid: each chain segment meets only those near it).
bool crosses(const std::vector<Vec2>& loop, const SectionChain& chain);

/// What a closed hand loop holds in a section.
struct LoopEvidence {
  /// The chain the ring point lies on (nearest to it), or −1 when the section is empty.
  int ring_chain = -1;
  /// The outer boundary of the ring's piece: ring_chain itself, or, when the
  /// ring point lies on a hole, the smallest closed outer chain around it (−1: none).
  int ring_piece = -1;
  double ring_distance = std::numeric_limits<double>::infinity();  ///< ring point to ring_chain
  bool ring_piece_closed = false;    ///< the ring's piece lies inside the query ball
  bool ring_piece_enclosed = false;  ///< the loop encloses the ring's piece (and does not cross it)
  int enclosed_pieces = 0;           ///< pieces (closed outer chains) inside the loop, the ring's included
  int crossed = 0;                   ///< chains the loop crosses
};

/// Classifies `loop` (a closed polygon in plane coordinates) against the
/// section: which pieces it encloses, which chains it crosses, and the piece
/// the ring point lies on.
LoopEvidence classifyLoop(const Section& section, const std::vector<Vec2>& loop, const Vec2& ring_point);

}  // namespace ropecage::grasp
