// ropecage/grasp/collision.hpp — collision checking of gripper parts against
// the object and the table, behind one interface so that back-ends are
// interchangeable (and, later, run-time plugins): `CollisionChecker`, made
// by name from `collisionCheckers()`. The built-in back-end "fcl" (FCL 0.7,
// in src/fcl_checker.cpp — the only translation unit that includes FCL)
// holds the object as an OBBRSS bounding-volume hierarchy and the table as
// a half-space.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/registry.hpp"

namespace ropecage::grasp {

/// One rigid part of the hand (or the arm), a box or a cylinder.
struct Part {
  enum class Shape { Box, Cylinder };
  std::string name;  ///< "palm", "finger0.proximal", "finger1.distal2", "wrist", "hand", "rope.tail", …
  Shape shape = Shape::Box;
  core::Vec3 centre = core::Vec3::Zero();
  /// Frame from part; a box's axes are its columns, a cylinder's axis is column 2.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  core::Vec3 size = core::Vec3::Zero();  ///< box: full side lengths; cylinder: (radius, radius, length)
  /// Part of the hand's body (palm, wrist, rope tail): checked while the
  /// stand-off is searched. Otherwise part of the closed loop (fingers),
  /// checked once the loop has been shown to cage.
  bool body = false;
  /// It only grows with the stand-off from a fixed start (a rope's tail from
  /// its knot): once it meets the object it meets it at every larger stand-off.
  bool grows = false;
};

/// `part` moved by the rigid motion x ↦ origin + rotation·x.
Part transformed(const Part& part, const core::Vec3& origin, const Eigen::Matrix3d& rotation);

/// What the table is: the half-space {x : up·x ≤ ground_height} (up unit).
struct TablePlane {
  core::Vec3 up = core::Vec3::UnitZ();
  double ground_height = 0;
};

/// Options every checker understands.
struct CollisionOptions {
  /// "fcl": fit the object BVH's OBBRSS volumes with a cheaper fitter than
  /// FCL's default (same collision and distance answers; a third of the
  /// build time on 89k faces, queries a few per cent slower). false = FCL's fitter.
  bool fast_bvh_fit = true;
};

/// The object and the table, queried with parts in world coordinates.
class CollisionChecker {
 public:
  virtual ~CollisionChecker() = default;
  /// Index in `parts` of the first part that meets the object, −1 for none.
  virtual int firstObjectContact(const std::vector<Part>& parts) const = 0;
  /// Index of the first part that meets the table half-space, −1 for none.
  virtual int firstTableContact(const std::vector<Part>& parts) const = 0;
  /// Smallest distance from any part to the object (metres; 0 when one
  /// touches it), or `cap` when nothing is closer than `cap` (a cap lets the
  /// search stop early: a hand far from a dense mesh is costly to measure).
  virtual double objectClearance(const std::vector<Part>& parts,
                                 double cap = std::numeric_limits<double>::infinity()) const = 0;
  /// Time it took to build the checker's acceleration structures (ms).
  virtual double buildMs() const = 0;
};

/// A collision back-end: makes the checker of one object and table. A plugin
/// family ("collision_checker", core/registry.hpp): the in-tree "fcl"
/// (ropecage_fcl_checker.so, the only code that links FCL) is loaded the
/// first time a checker is made; a plugin may register others. The factory
/// gets the back-end's own YAML options (none for "fcl").
class CollisionBackend {
 public:
  virtual ~CollisionBackend() = default;
  virtual std::unique_ptr<CollisionChecker> build(const core::SurfaceMesh& mesh, const TablePlane& table,
                                                  const CollisionOptions& options) const = 0;
};

/// The registry of collision back-ends.
core::Registry<CollisionBackend>& collisionCheckers();

/// collisionCheckers().create(name)->build(…); throws core::InputError for an
/// unknown name (listing the known ones and where they came from).
std::unique_ptr<CollisionChecker> makeCollisionChecker(const std::string& name, const core::SurfaceMesh& mesh,
                                                       const TablePlane& table, const CollisionOptions& options);

}  // namespace ropecage::grasp
