// ropecage/grasp/rope.hpp — a rope as a caging "gripper" (Kwok et al., ICRA
// 2016, §V: a loose loop that converges to the stretched ring when pulled).
//
// Model, in hand coordinates (u along x_p, v along y_p; gripper.hpp): the
// hand holds the rope's tail; the loop is knotted at T = (−t, 0) and pulled
// tight around the ring: its centre line is the convex hull of the ring's
// outline and T, grown by the rope's radius — the shape of a rope of that
// length tightened around the ring towards the hand. t is chosen so that the
// loop has the length loopLength() picks: tightened between the ring's
// length L and the escape width W of the ring, ℓ = L + play·(W − L)
// (W = +inf for a linked ring: ℓ = L·(1 + play)); never shorter than the
// hull itself. The tail runs straight from the knot to the hand, whose front
// face is the stand-off behind the knot; the rope must be long enough for
// the loop and the tail (`rope.length`).
// Collision parts: the hand (a box) and the tail (body parts). The loop is
// no collision part — it lies on the object by design — but the section
// test checks it: it must enclose the ring's piece and cross nothing.
#pragma once

#include <memory>

#include <yaml-cpp/yaml.h>

#include "ropecage/grasp/gripper.hpp"

namespace ropecage::grasp {

/// YAML sections `rope` and `hand` (metres unless said otherwise).
struct RopeParams {
  struct Rope {
    double length = 0.56;     ///< whole rope, loop and tail (> 0)
    double diameter = 0.006;  ///< (> 0)
    /// Where the loop is tightened to, between the ring's length (0) and its
    /// escape width (1), in [0, 2]; values ≥ 1 leave a loose loop that does not cage.
    double play = 0.25;
  } rope;
  struct Hand {
    double x = 0.03;  ///< the hand holding the tail: depth along x_p (> 0)
    double y = 0.04;  ///< span along y_p (> 0)
    double z = 0.03;  ///< height along z_p (> 0)
  } hand;
};

/// Throws core::InputError naming the first invalid value by its key.
std::shared_ptr<const Gripper> makeRope(const RopeParams& params);

namespace detail {
/// The kind's factory (registered by the in-tree plugin ropecage_grippers.so):
/// the gripper file's mapping without the common keys; every key required.
std::unique_ptr<Gripper> ropeFromYaml(const YAML::Node& own);
}  // namespace detail

}  // namespace ropecage::grasp
