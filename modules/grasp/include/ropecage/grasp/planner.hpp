// ropecage/grasp/planner.hpp — caging grasps from stretched rings: Algorithm
// 1 of Kwok et al., "Rope Caging and Grasping", ICRA 2016 (§IV), with the
// caging claim of every grasp made checkable (issue 11): the closed hand
// loop as geometry, evidence from the object's cross-section, placement from
// the ring, reachability, and a ranking by what each ring cages.
//
// Per ring (rings::PlannedRing; its `cage` says what it can cage):
//   * cage None: no candidates; the ring's summary line says why (the ring's
//     cage_reason; ring_t carries the kind and the reason over LCM).
//   * Waist: its escape width W (computed once, when a candidate first needs
//     it: the rope's loop length, or step 6) = min over its two sides of the ring
//     planner's isocurve-sweep width (ring length + that side's escape
//     margin) and of a planar-section sweep: sections parallel to the ring's
//     plane, stepped away from the ring on each side (GraspOptions::
//     sweep_levels per side, to the end of the object), following the piece
//     the ring lies on; the side's width is the largest convex-hull perimeter
//     met. Both are upper bounds of the true width (the least loop length
//     that slips off), the smaller is the tighter.
//   * `samples_per_ring` samples (frame.hpp), and at each sample p_r:
//     1. frame from the ring (ringFrame): y_p the tangent, x_p the approach in
//        the ring's local plane, z_p its normal;
//     2. approach cone: x_p·up ≤ sin(max_approach_up_deg) — else
//        "approach from below: 34° upward > 10°";
//     3. the ring's outline in the hand plane (its samples projected); the
//        gripper closes around it (Gripper::close: fingertips at the ring's
//        depth along x_p plus the tip margin; the rope tightened to
//        Gripper::loopLength) — else the gripper's reason ("gripper cannot
//        close: needs opening …");
//     4. stand-off search: min_standoff, + standoff_step, … ≤ max_standoff,
//        until the hand's body parts (palm / hand, rope tail) and the wrist —
//        a cylinder of wrist_radius × wrist_length behind the hand along
//        −x_p — meet neither the table nor the object (CollisionChecker).
//        Failing that: "object collision: palm hits the object at every
//        stand-off from 0.003 to 0.05 m" / "table collision: wrist under the
//        table …", or, when the fingers stop reaching past the ring first,
//        "object collision: palm hits the object up to stand-off 0.011 m, and
//        from 0.015 m gripper cannot close: …"; a part that only grows with
//        the stand-off (a rope's tail) ends the search when it meets the
//        object ("object collision: rope.tail hits the object from stand-off
//        0.07 m on");
//     5. caging evidence: the mesh sliced by the loop plane (MeshSlicer,
//        inside a ball around the loop) and the hand loop classified
//        (classifyLoop). Where the section of the ring's own piece reaches
//        beyond the ring's samples (by more than 0.5 mm), the piece joins the
//        outline and steps 3–5 run once more, so that the hand closes around
//        the object's actual section. The loop must enclose the piece the
//        ring lies on, and no other, and cross nothing — else "not caging: the ring's part leaves
//        the hand's reach" / "not caging: crosses 1 part of the object" /
//        "not caging: does not enclose the ring's part" / "not caging:
//        encloses 2 other parts of the object";
//     6. a Waist grasp also needs loop_length < W — else "loop too long:
//        loop 0.27 m ≥ escape width 0.12 m";
//     7. the loop's own parts (fingers) against the table and the object —
//        else "table collision: finger0.distal2 under the table" or "object
//        collision: finger1.distal3 hits the object"; on a Linked ring, when
//        the loop passes between the ring's part and another one, the hole is
//        measured (its extent along z_p where the loop stays clean in
//        sections offset along z_p, and the in-plane gap) and a hole smaller
//        than the finger is said so: "hole too small: hole 16.2 × 50 mm <
//        finger width 20 mm";
//     8. accepted. The best `clearance_ranks` distinct grasps (below) also get
//        their clearance: the smallest distance from the hand's parts (the
//        wrist and a rope's tail excluded) to the object, up to `clearance_cap`.
//
// Ranking of the accepted grasps, lexicographic: Linked before Waist; waists
// by slack (W − loop length, in whole millimetres, larger first); then the
// paper's shrinkage normalised by size, (initial − final length) / initial
// length of the ring (to 1e-6, larger first); then ring, alternate and sample
// index.
// Non-maximum suppression walks that order: a grasp whose hand position is
// within nms_distance of an already kept grasp *and* whose orientation is
// within nms_angle_deg of it is suppressed (stays accepted, rank −1,
// `suppressed_by` = the rank of the grasp that suppressed it). Kept grasps
// get rank 0, 1, … and score
// (K − rank)/K (K kept); suppressed and rejected ones score 0. The list:
// kept by rank, then suppressed, then rejected by ring and sample.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/log.hpp"
#include "ropecage/grasp/collision.hpp"
#include "ropecage/grasp/frame.hpp"
#include "ropecage/grasp/gripper.hpp"
#include "ropecage/grasp/section.hpp"

namespace ropecage::grasp {

struct GraspOptions {
  /// Rings not longer than this fraction of the mesh's bounding-box diagonal
  /// are degenerate (e.g. all points equal): no candidates.
  double min_ring_length = 1e-9;
  /// |n_next × n_r| below this: parallel normals (the fallback frame from the normals, handFrame).
  double parallel_tolerance = 1e-6;
  /// Measure the clearance of the best `clearance_ranks` distinct grasps, in
  /// [0, 4096] (0: none). A hand–mesh distance costs ~2 ms on 89k faces, so
  /// not every accepted grasp gets one; the ranking does not use it.
  int clearance_ranks = 8;
  /// Clearances are measured up to this (metres, > 0; +inf: exactly): a hand
  /// this far from the object counts as clear, and the search stops early.
  double clearance_cap = 0.02;
  /// Planar sections per side of a waist for its escape width, in [1, 256].
  int sweep_levels = 16;
  /// When none of a cage's candidates is accepted, the candidates of up to
  /// this many of its alternates (PlannedRing::alternates: other rings of the
  /// same cage, shortest first) are tried too, in [0, 64] (0: never). A mug
  /// handle's shortest ring can lie next to the table where no hand fits,
  /// while a longer ring of the same handle is reachable.
  int alternates = 3;
  /// Collision back-end, by name (collisionCheckers()).
  std::string collision_checker = "fcl";
  CollisionOptions collision;
};

/// Throws core::InputError naming the first invalid option.
void validateOptions(const GraspOptions& options);

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Grasp {
  int ring = -1;    ///< index of the ring in the input list
  /// −1: on the ring itself; k ≥ 0: on its alternate k (GraspOptions::alternates).
  int alternate = -1;
  int sample = -1;  ///< index of the sample on the ring (or on its alternate)
  rings::CageKind cage = rings::CageKind::None;  ///< what the ring cages (Linked: topological, Waist: length)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< hand position p_g: centre of the hand's front face
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< hand orientation [x_p y_p z_p] (world from hand)
  Eigen::Quaterniond quaternion = Eigen::Quaterniond::Identity();  ///< the same as a unit quaternion
  Eigen::Vector3d approach = Eigen::Vector3d::UnitX();  ///< x_p, from the hand towards the ring
  Eigen::Vector3d ring_point = Eigen::Vector3d::Zero();  ///< p_r, the ring sample
  std::array<Eigen::Vector3d, 2> fingertips{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< Closure::tips
  /// The closed hand loop, a polygon in the loop plane (last point joins the
  /// first); empty when the hand did not close.
  std::vector<Eigen::Vector3d> hand_loop;
  double loop_length = kNaN;   ///< perimeter of hand_loop (metres)
  /// Linked: +inf; Waist: W (metres) — NaN when none of the ring's candidates
  /// got as far as needing it (it is computed on demand, once per ring).
  double escape_width = kNaN;
  double slack = kNaN;         ///< escape_width − loop_length (+inf for Linked) when both are known
  int enclosed_pieces = -1;    ///< pieces of the section inside the loop (−1: not tested)
  int crossed_pieces = -1;     ///< section curves the loop crosses (−1: not tested)
  double standoff = kNaN;      ///< distance from p_r back to the hand's front face (metres)
  double tip_depth = kNaN;     ///< how far past p_r along x_p the loop closes (metres)
  double ring_depth = kNaN;    ///< the ring's depth along x_p (metres)
  double approach_up_deg = kNaN;  ///< how far x_p points upward (degrees above the horizontal)
  double shrink = 0;           ///< the ring's (initial − final length) / initial length
  bool frame_from_normals = false;  ///< the ring's plane was degenerate: frame from the normals
  bool accepted = false;       ///< caging, reachable, collision-free
  std::string reason;          ///< "" when accepted, else "category: detail" (header comment)
  /// Smallest distance from the hand (without the wrist or a rope's tail) to the object
  /// (metres, up to GraspOptions::clearance_cap) for the best
  /// GraspOptions::clearance_ranks distinct grasps; NaN otherwise.
  double clearance = kNaN;
  int rank = -1;           ///< 0 = best distinct accepted grasp; −1 for suppressed and rejected ones
  int suppressed_by = -1;  ///< for a suppressed grasp: the rank of the kept grasp it duplicates
  double score = 0;        ///< (K − rank)/K for kept grasps, 0 otherwise
  std::vector<Part> parts; ///< the hand's parts in world coordinates (with the wrist) once placed
};

/// What became of one ring.
struct RingSummary {
  int ring = -1;
  rings::CageKind cage = rings::CageKind::None;
  double length = 0;           ///< ring length (metres)
  double escape_width = kNaN;  ///< as in Grasp
  double loop_length = kNaN;   ///< the loop length the gripper chose (rope), NaN for fixed fingers
  int candidates = 0;           ///< on the ring and on the alternates tried
  int accepted = 0;
  int alternates_tried = 0;     ///< alternates planned because the ring itself got none accepted
  int best_rank = -1;          ///< best rank among its grasps, −1 when none is kept
  /// One line: "ring 3 (waist, 0.126 m, escape width 0.251 m): 29 of 32 accepted, best rank 0",
  /// "ring 4 (none, 0.2 m): no grasp: separating with no escape margin",
  /// "ring 8 (linked, 0.04 m): 0 of 32 accepted: 12 approach from below, 20 hole too small (hole 9 × 11 mm …)",
  /// "ring 0 (linked, 0.048 m): 14 of 96 accepted (2 alternates tried), best rank 0".
  std::string line;
};

struct GraspResult {
  std::vector<Grasp> grasps;        ///< every candidate (header comment: order)
  std::vector<RingSummary> rings;   ///< one per input ring, in input order
  /// "no rings: nothing to grasp", "ok: 12 of 64 candidates accepted, 5 distinct (rejected: …)",
  /// "no grasp accepted: 64 candidates rejected (…)".
  std::string status;
  int accepted = 0;  ///< accepted candidates (kept and suppressed; they come first in `grasps`)
  int distinct = 0;  ///< kept by the non-maximum suppression (ranks 0 … distinct − 1)
  /// checker, slicer (builds; one-shot only), rings (sampling), candidates
  /// (the waists' section sweeps included), ranking, clearance (ms).
  core::Timings timings;
};

/// Stateful planner: builds the collision checker and the slicer once, then
/// plans grasps for any number of ring sets on that mesh (the grasp stage).
class GraspPlanner {
 public:
  /// `up`: non-zero up direction; `ground_height`: height of the support
  /// plane along `up` (the table). Keeps a copy of the mesh. Throws
  /// core::InputError on an invalid gripper, options, up or ground height, an
  /// unknown collision checker, or an empty mesh.
  GraspPlanner(const core::SurfaceMesh& mesh, const core::Vec3& up, double ground_height, const GripperModel& gripper,
               const GraspOptions& options = {});
  ~GraspPlanner();
  GraspPlanner(GraspPlanner&&) noexcept;
  GraspPlanner& operator=(GraspPlanner&&) noexcept;

  GraspResult plan(const std::vector<rings::PlannedRing>& rings) const;

  /// Queries on the planner's scene for a grasp's `parts`.
  bool collidesWithObject(const Grasp& grasp) const;
  bool collidesWithTable(const Grasp& grasp) const;
  double clearance(const Grasp& grasp) const;  ///< smallest distance of its parts to the object (metres)
  /// The object's section by the plane of a grasp's hand loop (whole mesh).
  Section section(const Grasp& grasp) const;

  double checkerBuildMs() const;
  double slicerBuildMs() const;
  const GripperModel& gripper() const;
  const GraspOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One shot: builds a GraspPlanner and plans. An empty ring list gives an
/// empty, valid result with status "no rings: nothing to grasp".
GraspResult planGrasps(const core::SurfaceMesh& mesh, const std::vector<rings::PlannedRing>& rings,
                       const core::Vec3& up, double ground_height, const GripperModel& gripper,
                       const GraspOptions& options = {});

}  // namespace ropecage::grasp
