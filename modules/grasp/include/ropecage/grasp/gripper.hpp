// ropecage/grasp/gripper.hpp — the gripper model used to turn rings into
// caging grasps (paper §IV and Algorithm 1, Kwok et al., "Rope Caging and
// Grasping", ICRA 2016).
//
// The paper's soft gripper (two silicone fingers bent by cables, a back
// board) comes without dimensions, so everything is configuration:
// configs/gripper/soft_two_finger.yaml (the default, = GripperModel{}) and
// configs/gripper/rope.yaml (a rope as a thin closed loop).
//
// Hand frame (Algorithm 1): x_p = the ring's inward normal at the sample
// (the approach direction), y_p along the ring (the direction in which the
// fingers open and close), z_p = x_p × y_p (across the ring). Sizes below
// are given along these axes.
//
//   * palm: a box (x = depth along x_p, y = span along y_p, z = height along
//     z_p) whose front face is centred on the hand position p_g.
//   * fingers: two identical fingers mounted on the palm's front face at
//     y = ±(max_opening + thickness)/2 (centre lines), straight along x_p
//     when open (so max_opening is the free space between their inner faces).
//     thickness is their size along y_p (in the finger plane), width along
//     z_p. Closing curls the distal part of each finger inwards; curl is the
//     largest inward travel of a fingertip (metres, perpendicular to the open
//     finger) the actuation can produce.
//   * thresholds (Algorithm 1): tau_g, gap between hand and ring
//     (p_g = p_r − tau_g·x_p); tau_f, depth of the fingertips past the ring
//     point (f_i = p_r + tau_f·x_p + tau_i·y_p), smaller than finger.length;
//     tau_tip, how far inside the ring's extent along y_p the fingertips close
//     (tau_0 = max (p − p_r)·y_p − tau_tip, tau_1 = min (p − p_r)·y_p + tau_tip);
//     samples_per_ring, the number of evenly spaced samples per ring.
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::grasp {

struct PalmModel {
  double x = 0.03;  ///< depth along the approach direction x_p (metres)
  double y = 0.10;  ///< span along y_p, the finger-opening direction (metres)
  double z = 0.04;  ///< height along z_p (metres)
};

struct FingerModel {
  double length = 0.09;       ///< finger length along its centre line (metres)
  double width = 0.02;        ///< size along z_p (metres)
  double thickness = 0.01;    ///< size along y_p, in the finger plane (metres)
  double max_opening = 0.08;  ///< free space between the open fingers' inner faces (metres)
  double curl = 0.05;         ///< largest inward travel of a fingertip when closed (metres)
};

struct GraspThresholds {
  double tau_g = 0.005;     ///< gap between hand and ring: p_g = p_r − tau_g·x_p (metres)
  double tau_f = 0.06;      ///< fingertip depth past the ring point, < finger.length (metres)
  double tau_tip = 0.005;   ///< fingertips close this far inside the ring's extent along y_p (metres)
  int samples_per_ring = 32;  ///< evenly spaced (by arc length) samples per ring, >= 3
};

/// Defaults = configs/gripper/soft_two_finger.yaml.
struct GripperModel {
  std::string name = "soft_two_finger";
  PalmModel palm;
  FingerModel finger;
  GraspThresholds thresholds;
};

/// Throws core::InputError naming the first invalid value by its YAML key,
/// e.g. "gripper: 'thresholds.tau_f' (0.09) must be smaller than
/// 'finger.length' (0.08)" or "gripper: 'palm.x' must be > 0 (got 0)".
void validateGripper(const GripperModel& gripper);

/// Loads a gripper YAML file (keys: name; palm.{x,y,z};
/// finger.{length,width,thickness,max_opening,curl};
/// thresholds.{tau_g,tau_f,tau_tip,samples_per_ring}). Every key is required;
/// missing keys, unknown keys, wrong types and invalid values throw
/// core::InputError naming the key. The result is validated.
GripperModel loadGripper(const std::string& path);

/// The same from YAML text; `source` names it in messages about the text itself.
GripperModel gripperFromYaml(const std::string& text, const std::string& source = "<string>");

}  // namespace ropecage::grasp
