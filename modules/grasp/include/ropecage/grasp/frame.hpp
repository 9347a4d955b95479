// ropecage/grasp/frame.hpp — the geometric steps of Algorithm 1 (Kwok et al.,
// "Rope Caging and Grasping", ICRA 2016): even sampling of a ring with its
// inward normals, the paper's hand frame R_p = [x_p y_p z_p] from the
// normals, and the frame the planner uses instead, from the ring's own
// geometry (its tangent and local plane): vertex normals tilt the hand at
// creases (a ring along a barrel–flange corner has normals halfway between
// the two faces), the ring's plane does not.
#pragma once

#include <string>
#include <vector>

#include "ropecage/rings/planner.hpp"

namespace ropecage::grasp {

using core::Vec3;

/// One sample of a ring.
struct RingSample {
  Vec3 position = Vec3::Zero();  ///< p_r, on the ring polyline
  Vec3 normal = Vec3::UnitX();   ///< inward unit normal, interpolated along the segment and renormalised
  Vec3 tangent = Vec3::UnitY();  ///< unit direction of the ring segment the sample lies on (direction of travel)
};

/// Why `ring` cannot be sampled, or "" when it can: fewer than 2 points, a
/// normal count that differs from the point count, non-finite positions or
/// normals, a zero normal ("bad ring: …"), or a closed length not above
/// `min_length` — e.g. all points equal ("degenerate ring: …").
std::string ringDefect(const rings::PlannedRing& ring, double min_length);

/// `count` samples evenly spaced by arc length along the closed polyline of
/// `ring`, the first at ring.points[0]. Normals are interpolated linearly
/// between the two ends of the segment and renormalised (when the two ends
/// are opposite, the nearer end's normal is used). Throws core::InputError
/// when ringDefect(ring, 0) is not empty or count < 1.
std::vector<RingSample> sampleRing(const rings::PlannedRing& ring, int count);

struct HandFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R_p = [x_p y_p z_p], orthonormal, det +1
  /// handFrame: n_next ∥ n_r (|n_next × n_r| < parallel_tolerance), z_p came
  /// from the tangent. ringFrame: the ring's plane was degenerate, the frame
  /// came from the normals (handFrame).
  bool degenerate = false;
};

/// Algorithm 1's frame: x_p = n_r; z_p = n_next × n_r; y_p = z_p × x_p; all
/// normalised. Degenerate case (|n_next × n_r| < parallel_tolerance, e.g. a
/// ring running straight over a flat patch): z_p = t × x_p with t the ring
/// tangent at p_r made orthogonal to x_p, so y_p = z_p × x_p = −t: y_p still
/// runs along the ring (in the opposite sense to the travel direction, the
/// sense Algorithm 1 itself gives where the inward normal turns forward along
/// the ring; Algorithm 1's fingertip offsets are a max and a min along ±y_p,
/// so the sense only swaps the fingers' labels). If t is also parallel to
/// x_p, any unit vector orthogonal to x_p is used for z_p.
/// `n_r` must be non-zero (it is normalised).
HandFrame handFrame(const Vec3& n_r, const Vec3& n_next, const Vec3& tangent, double parallel_tolerance = 1e-6);

/// The hand frame at sample k of the ring's samples P, from the ring's
/// geometry: y_p = the ring's tangent at P[k] (central difference of the
/// neighbouring samples); z_p = the normal of the least-squares plane of the
/// samples within a quarter of the ring on either side of k (half the ring),
/// made orthogonal to y_p; x_p = y_p × z_p, the signs chosen so that x_p
/// points from P[k] towards those samples' centroid (into the ring; the
/// approach). When those samples are (nearly) collinear the whole ring's plane
/// is used; when that is degenerate too, handFrame() from the normals
/// (`degenerate` = true). Requires P.size() >= 3.
HandFrame ringFrame(const std::vector<RingSample>& P, int k, double parallel_tolerance = 1e-6);

}  // namespace ropecage::grasp
