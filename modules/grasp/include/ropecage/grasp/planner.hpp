// ropecage/grasp/planner.hpp — caging grasps from stretched rings: Algorithm 1
// of Kwok et al., "Rope Caging and Grasping", ICRA 2016 (§IV), with a caging
// test, collision checking against the object and the support plane (FCL),
// clearance and ranking.
//
// For every ring, `samples_per_ring` samples (p_r, n_r) evenly spaced by arc
// length (frame.hpp). At each sample, with n_next the next sample's normal:
// R_g = R_p = [x_p y_p z_p] (handFrame), hand position p_g = p_r − tau_g·x_p,
// fingertips f_i = p_r + tau_f·x_p + tau_i·y_p with
// tau_0 = max_{p∈P} (p − p_r)·y_p − tau_tip and
// tau_1 = min_{p∈P} (p − p_r)·y_p + tau_tip (P = the ring's samples).
//
// Closed-finger model (in the finger plane spanned by x_p, y_p through p_r,
// coordinates u = (p − p_r)·x_p, v = (p − p_r)·y_p): finger i is mounted on
// the palm's front face (u = −tau_g) at v = B_i = ±(max_opening + thickness)/2,
// runs straight along x_p to its knuckle K_i = (u_k, B_i), then its curled
// distal part is the straight chord K_i → f_i = (tau_f, tau_i) at 45°:
// u_k = max(−tau_g, tau_f − d_i) with d_i = |B_i − tau_i| the fingertip's
// inward travel. Collision geometry: palm box (front face centred on p_g) and,
// per finger, a box of thickness × width around each of the two segments.
//
// A candidate is *caging* when all of these hold, tested in this order (the
// first failure is the reason "not caging: …"):
//   1. fingertip gap |tau_0 − tau_1| < the ring's extent along y_p
//      ("fingertip gap 0.05 >= ring extent 0.04") — Algorithm 1's closure;
//   2. opening needed = 2·max(max v, −min v) + 2·tau_g ≤ finger.max_opening:
//      the ring (with the gap tau_g on each side) passes between the open
//      fingers ("needs opening 0.2 > max_opening 0.1");
//   3. fingertip travel max_i d_i ≤ finger.curl ("fingertips must curl 0.06 >
//      curl 0.05");
//   4. finger length needed (u_k + tau_g) + |K_i f_i| ≤ finger.length
//      ("fingers need length 0.1 > finger.length 0.09");
//   5. encircling: every sample's projection (u, v) lies inside the closed
//      finger loop, the polygon (−tau_g, B_0) → K_0 → f_0 → f_1 → K_1 →
//      (−tau_g, B_1) through the palm front and the fingers' centre lines
//      ("ring not inside the closed fingers: 3 of 32 samples outside, ring
//      depth 0.07 vs fingertips at 0.06").
// Then, in this order: "table collision" (any gripper box meets the support
// half-space {x : up·x ≤ ground_height}), "object collision" (any gripper box
// meets the object's BVH). The others are accepted; their clearance is the
// smallest FCL distance from a gripper box to the object (FCL's built-in GJK
// solver; collision queries use FCL's default, libccd).
//
// Score of an accepted grasp (rejected ones score 0):
//   score = topological_weight · T + shrink_weight · S + margin_weight · M
//           + clearance_weight · C
// with T = 1 for a non-separating ring (a topological cage), else 0;
// S = (initial_length − length) / max over the input rings of
// (initial_length − length), clamped to [0, 1] (the paper's ranking of
// rings, normalised; 0 when no ring shrank); M = m / (m + length) for a
// separating ring with escape margin m (negative or NaN → 0; non-separating
// rings have M = 0, T covers them; a non-simple ring, whose sides the ring
// planner could not compute, has T = M = 0); C = min(clearance / tau_g, 1).
// With the default weights (3, 1, 1, 0.1) every accepted grasp on a
// non-separating ring ranks above every grasp on a separating one
// (3 > 1 + 1 + 0.1). Scores are
// rounded to 1e-9 (so rounding noise cannot order equal grasps). Grasps are
// sorted accepted first, then by score (descending), then ring and sample
// index; every candidate is kept.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/log.hpp"
#include "ropecage/grasp/frame.hpp"
#include "ropecage/grasp/gripper.hpp"

namespace ropecage::grasp {

struct GraspOptions {
  /// |n_next × n_r| below this: the normals are parallel and the hand frame
  /// comes from the ring tangent (handFrame).
  double parallel_tolerance = 1e-6;
  /// Rings not longer than this fraction of the mesh's bounding-box diagonal
  /// are degenerate (e.g. all points equal) and rejected as a whole.
  double min_ring_length = 1e-9;
  /// Compute the clearance (FCL distance) of accepted grasps; else it stays NaN.
  bool compute_clearance = true;
  /// Fit the object BVH's OBBRSS volumes with a cheaper fitter than FCL's
  /// default (principal axes of the triangle centroids by a closed-form
  /// solver, extents from every vertex, RSS = the OBB's rectangle grown by
  /// half its thickness): same collision and distance results (the volumes
  /// still contain every triangle), ~2.8× faster to build on 89k faces,
  /// distance queries ~20 % slower. false = FCL's default fitter.
  bool fast_bvh_fit = true;
  double topological_weight = 3.0;  ///< weight of T (non-separating ring) in the score
  double shrink_weight = 1.0;       ///< weight of S (normalised initial − final length)
  double margin_weight = 1.0;       ///< weight of M (relative escape margin of a separating ring)
  double clearance_weight = 0.1;    ///< weight of C (clearance / tau_g, capped at 1)
};

/// Throws core::InputError naming the first invalid option.
void validateOptions(const GraspOptions& options);

struct Grasp {
  int ring = -1;    ///< index of the ring in the input list
  int sample = -1;  ///< index of the sample on the ring; -1 for a ring rejected as a whole
  Eigen::Vector3d position = Eigen::Vector3d::Zero();       ///< hand position p_g (centre of the palm's front face)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();   ///< hand orientation R_g = [x_p y_p z_p] (world from hand)
  Eigen::Quaterniond quaternion = Eigen::Quaterniond::Identity();  ///< R_g as a unit quaternion
  std::array<Eigen::Vector3d, 2> fingertips{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< f_0, f_1
  Eigen::Vector3d approach = Eigen::Vector3d::UnitX();      ///< approach direction x_p (towards the object)
  double score = 0;       ///< ranking score (header comment); 0 for rejected candidates
  bool accepted = false;  ///< caging, no table collision, no object collision
  std::string reason;     ///< "" when accepted, else why not ("object collision", "not caging: …", …)
  /// Smallest distance from the gripper to the object (metres) for accepted
  /// grasps; 0 for "object collision"; NaN when not computed.
  double clearance = std::numeric_limits<double>::quiet_NaN();

  Eigen::Vector3d ring_point = Eigen::Vector3d::Zero();  ///< p_r, the ring sample
  std::array<Eigen::Vector3d, 2> finger_bases{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< where the fingers leave the palm
  std::array<Eigen::Vector3d, 2> knuckles{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};      ///< where the curled part starts
  double tip_gap = 0;         ///< |tau_0 − tau_1| (metres)
  double ring_extent = 0;     ///< extent of the ring's samples along y_p (metres)
  double opening_needed = 0;  ///< 2·max(max v, −min v) + 2·tau_g (metres)
  double curl_needed = 0;     ///< max_i d_i, inward fingertip travel (metres)
  bool degenerate_frame = false;  ///< n_next ∥ n_r: frame from the ring tangent
};

struct GraspResult {
  std::vector<Grasp> grasps;  ///< every candidate, best first (header comment)
  /// What happened: "no rings: nothing to grasp", "ok: 12 of 64 candidates
  /// accepted (…)", "no grasp accepted: 64 candidates rejected (…)".
  std::string status;
  int accepted = 0;           ///< number of accepted grasps (they come first in `grasps`)
  core::Timings timings;      ///< bvh (one-shot only), candidates, table, collision, clearance, ranking (ms)
};

/// A box of the gripper in world coordinates.
struct OrientedBox {
  std::string part;  ///< "palm", "finger0.proximal", "finger0.distal", …
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< world from box; box axes are its columns
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< full side lengths along the box axes
};

/// The gripper's collision boxes for a candidate in its caging configuration
/// (palm, then per finger its proximal and distal boxes; zero-length segments
/// are left out). Meaningless for a ring rejected as a whole (sample −1).
std::vector<OrientedBox> gripperBoxes(const GripperModel& gripper, const Grasp& grasp);

/// Stateful planner: builds the object's FCL BVH once, then plans grasps for
/// any number of ring sets on that mesh (for the pipeline's grasp stage).
class GraspPlanner {
 public:
  /// `up`: unit (or any non-zero) up direction; `ground_height`: height of the
  /// support plane along `up`. Throws core::InputError on an invalid gripper,
  /// options, up or ground height, or an empty mesh.
  GraspPlanner(const core::SurfaceMesh& mesh, const core::Vec3& up, double ground_height, const GripperModel& gripper,
               const GraspOptions& options = {});
  ~GraspPlanner();
  GraspPlanner(GraspPlanner&&) noexcept;
  GraspPlanner& operator=(GraspPlanner&&) noexcept;

  GraspResult plan(const std::vector<rings::PlannedRing>& rings) const;

  /// FCL queries on the planner's scene for the grasp's gripperBoxes().
  bool collidesWithObject(const Grasp& grasp) const;
  bool collidesWithTable(const Grasp& grasp) const;
  double clearance(const Grasp& grasp) const;  ///< smallest distance gripper–object (metres)

  double bvhBuildMs() const;  ///< time it took to build the BVH
  const GripperModel& gripper() const;
  const GraspOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One shot: builds a GraspPlanner and plans. An empty ring list gives an
/// empty, valid result with status "no rings: nothing to grasp"; a ring that
/// cannot be sampled (degenerate, inconsistent) gives one rejected entry with
/// sample −1 and the reason.
GraspResult planGrasps(const core::SurfaceMesh& mesh, const std::vector<rings::PlannedRing>& rings,
                       const core::Vec3& up, double ground_height, const GripperModel& gripper,
                       const GraspOptions& options = {});

}  // namespace ropecage::grasp
