// ropecage/grasp/soft_two_finger.hpp — the two-finger soft gripper of the
// paper's experiments (Kwok et al., ICRA 2016, §IV: two silicone-rubber
// fingers, each bent by a cable, on a back board). The paper gives no
// dimensions; configs/gripper/soft_two_finger.yaml holds the defaults.
//
// Model, in hand coordinates (u along x_p, v along y_p; gripper.hpp):
//   * palm: a box palm.x (along u) × palm.y (along v) × palm.z (along w)
//     whose front face is centred on (−s, 0, 0), s the stand-off;
//   * fingers: mounted on the palm front at v = ±B, B = (max_opening +
//     thickness)/2 (centre lines; max_opening is the free space between the
//     open fingers), thickness along v, width along w;
//   * closed: the fingertips meet behind the ring — their centres at
//     u = depth + tip_margin (the ring's depth along x_p plus the margin),
//     v = v_c ± thickness/2 with v_c the middle of the ring's extent along
//     y_p, so the tips touch and the loop is closed. Each finger runs
//     straight from its base (−s, ±B) to its knuckle (u_k, ±B), then curls
//     along a quarter ellipse centred at (u_k, tip v) with semi-axes
//     (tip u − u_k, d) to its tip, d = |B − tip v| the tip's inward travel,
//     u_k = max(−s, tip u − d) (a quarter circle when the straight part is
//     long enough);
//   * the hand loop: palm front from (−s, −B) … finger 1 … the tips … finger
//     0 … back to (−s, B): counter-clockwise, through the fingers' centre lines.
// The hand cannot close when the ring does not pass between the open fingers
// (2·max(|v_min|, |v_max|) > max_opening), when a tip must travel further
// than `curl`, or when a finger would need to be longer than `length` (at
// larger stand-offs that is the reach limit).
// Collision parts: the palm (body), per finger one box around the straight
// part and four around chords of the curl (loop parts).
#pragma once

#include <memory>

#include <yaml-cpp/yaml.h>

#include "ropecage/grasp/gripper.hpp"

namespace ropecage::grasp {

/// YAML sections `palm` and `finger` (metres; every value finite and > 0).
struct SoftTwoFingerParams {
  struct Palm {
    double x = 0.03;  ///< depth along x_p
    double y = 0.10;  ///< span along y_p, ≥ max_opening + 2·thickness (the fingers sit on it)
    double z = 0.04;  ///< height along z_p
  } palm;
  struct Finger {
    double length = 0.09;       ///< along the centre line
    double width = 0.02;        ///< along z_p, across the loop plane
    double thickness = 0.01;    ///< along y_p, in the loop plane
    double max_opening = 0.08;  ///< free space between the open fingers' inner faces
    double curl = 0.05;         ///< largest inward travel of a fingertip when closed
    double tip_margin = 0.008;  ///< the tips' centres this far past the ring's far side (depth along x_p)
  } finger;
};

/// Throws core::InputError naming the first invalid value by its key
/// ("gripper: 'finger.width' must be > 0 (got 0)").
std::shared_ptr<const Gripper> makeSoftTwoFinger(const SoftTwoFingerParams& params);

namespace detail {
/// The kind's factory (registered by the in-tree plugin ropecage_grippers.so):
/// the gripper file's mapping without the common keys; every key required.
std::unique_ptr<Gripper> softTwoFingerFromYaml(const YAML::Node& own);
/// The kind's own keys for `params` (what softTwoFingerFromYaml reads).
YAML::Node softTwoFingerYaml(const SoftTwoFingerParams& params);
}  // namespace detail

}  // namespace ropecage::grasp
