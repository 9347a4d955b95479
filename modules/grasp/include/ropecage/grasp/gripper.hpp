// ropecage/grasp/gripper.hpp — grippers that close a loop around a ring
// (Kwok et al., "Rope Caging and Grasping", ICRA 2016, §IV and §V: a
// two-finger soft gripper and a rope), behind one interface.
//
// A gripper kind implements `Gripper`: given the ring seen in the hand plane
// and a stand-off, it closes — it returns the *hand loop* (the closed curve
// the hand forms around the ring: palm front, both fingers curled to their
// touching tips; or the rope's loop pulled tight towards the hand), the
// loop's length, and its collision parts — or says why it cannot. Kinds are
// made by name from a gripper YAML file (`type: soft_two_finger | rope`)
// through the plugin registry `gripperModels()`; no central enum: a new kind
// is a plugin that registers itself (docs/plugins.md).
//
// Hand frame (u, v, w) = coordinates along (x_p, y_p, z_p) with the ring
// sample p_r at the origin: x_p the approach (towards the ring, in the ring's
// local plane, perpendicular to its tangent), y_p the ring's tangent (the
// fingers open and close along it), z_p = x_p × y_p the normal of the loop
// plane. The hand loop lies in the plane w = 0.
//
// The file: every key is required; unknown keys, wrong types and invalid
// values throw core::InputError naming the key, e.g. "gripper: 'finger.curl'
// must be > 0 (got 0)". Common sections: `type`, `name`, `placement`
// (sampling and the stand-off search), `reach` (approach cone and the wrist),
// `ranking` (non-maximum suppression); the kind's own sections follow
// (soft_two_finger.hpp, rope.hpp). configs/gripper/*.yaml document every key.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "ropecage/grasp/collision.hpp"
#include "ropecage/grasp/section.hpp"

namespace YAML {
class Node;
}

namespace ropecage::grasp {

/// The ring as the hand sees it: its samples projected into the hand plane.
struct RingOutline {
  std::vector<Vec2> points;  ///< (u, v) of the ring's samples; p_r = (0, 0)
  double depth = 0;          ///< max u: how deep the ring reaches along x_p (metres)
  double v_min = 0, v_max = 0;  ///< extent along y_p (metres)
  double length = 0;         ///< the ring's 3-D length (metres)
};

/// A closed hand, in hand coordinates.
struct Closure {
  /// "" when the hand closes; else why not, "category: detail"
  /// ("gripper cannot close: needs opening 0.05 m > max_opening 0.04 m").
  std::string failure;
  /// The failure comes from the stand-off (the fingers or the rope do not
  /// reach past the ring from this far): larger stand-offs fail too.
  bool beyond_reach = false;
  double standoff = 0;       ///< the hand's front face is at u = −standoff
  double back = 0;           ///< u of the hand's back face: the wrist starts there and runs towards −u
  std::vector<Vec2> loop;    ///< the hand loop, a counter-clockwise polygon in (u, v) (first point not repeated)
  double loop_length = 0;    ///< its perimeter (metres)
  std::array<Vec2, 2> tips{Vec2::Zero(), Vec2::Zero()};  ///< fingertips (soft) / where the rope leaves the ring (rope)
  double tip_depth = 0;      ///< u of the loop's far side (the fingertips)
  std::vector<Part> parts;   ///< collision parts in hand coordinates (body parts: `Part::body`)
  double loop_width = 0;     ///< size of the loop's parts across the loop plane (finger width, rope diameter)
  double loop_thickness = 0; ///< their size in the loop plane (finger thickness, rope diameter)
};

/// A gripper kind.
class Gripper {
 public:
  virtual ~Gripper() = default;
  /// The kind's name, the `type` of its YAML file ("soft_two_finger", "rope").
  virtual std::string type() const = 0;
  /// Every dimension, by YAML key in file order ("palm.x" → 0.03), for the output.
  virtual std::vector<std::pair<std::string, double>> parameters() const = 0;
  /// How far the closed hand reaches forward from its front face (metres):
  /// the finger length, half the rope.
  virtual double reach() const = 0;
  /// The loop length the gripper closes to around a ring of `ring_length`
  /// that a loop shorter than `escape_width` cages (+inf: a linked ring,
  /// any length cages). NaN: the loop follows from the placement (fixed fingers).
  virtual double loopLength(double ring_length, double escape_width) const = 0;
  /// Closes the hand around `ring` with its front face `standoff` behind
  /// p_r (for the rope: behind the rope's knot), to `loop_length` when the
  /// kind chooses it (loopLength), else ignoring it.
  virtual Closure close(const RingOutline& ring, double standoff, double loop_length) const = 0;
};

/// Sampling and the stand-off search (YAML section `placement`).
struct PlacementOptions {
  int samples_per_ring = 32;    ///< evenly spaced (by arc length) samples per ring, in [3, 1024]
  double min_standoff = 0.003;  ///< first stand-off tried (metres, ≥ 0)
  double standoff_step = 0.004; ///< stand-off increment (metres, > 0)
  double max_standoff = 0.05;   ///< last stand-off tried (metres, ≥ min_standoff; at most 256 steps)
};

/// Reachability (YAML section `reach`).
struct ReachOptions {
  /// The approach x_p may point at most this much upward (degrees above the
  /// horizontal, in [−90, 90]): no grasp from below.
  double max_approach_up_deg = 10;
  double wrist_radius = 0.03;   ///< the wrist / arm: a cylinder behind the hand along −x_p (metres, > 0)
  double wrist_length = 0.15;   ///< its length (metres, > 0)
};

/// Non-maximum suppression of accepted grasps (YAML section `ranking`).
struct RankingOptions {
  double nms_distance = 0.01;   ///< hand positions closer than this (metres, ≥ 0) …
  double nms_angle_deg = 15;    ///< … and orientations closer than this (degrees, in [0, 180]) are one grasp
};

/// A gripper file: the kind's model plus the common settings.
/// Default = configs/gripper/soft_two_finger.yaml.
struct GripperModel {
  GripperModel();  ///< the default soft two-finger gripper
  std::string name = "soft_two_finger";
  /// The kind's model; immutable and shared so that the model stays a copyable value.
  std::shared_ptr<const Gripper> hand;
  PlacementOptions placement;
  ReachOptions reach;
  RankingOptions ranking;
  std::string type() const { return hand ? hand->type() : ""; }
};

/// Throws core::InputError naming the first invalid value by its YAML key,
/// e.g. "gripper: 'placement.samples_per_ring' must be in [3, 1024] (got 2)",
/// or "gripper: no hand model" when `hand` is null. (A kind validates its own
/// dimensions when it is made.)
void validateGripper(const GripperModel& gripper);

/// Loads a gripper YAML file (see the header comment). The result is validated.
GripperModel loadGripper(const std::string& path);
/// The same from YAML text; `source` names it in messages about the text itself.
GripperModel gripperFromYaml(const std::string& text, const std::string& source = "<string>");

/// The gripper kinds: a plugin family ("gripper_model", core/registry.hpp).
/// The in-tree kinds "soft_two_finger" and "rope" live in the plugin
/// ropecage_grippers.so, loaded the first time a gripper is made. A kind's
/// factory gets the gripper file's mapping without the common keys
/// (gripperCommonKeys()) and reads its own keys strictly, with messages in
/// the file's terms ("gripper: 'finger.width' must be > 0 (got 0)").
core::Registry<Gripper>& gripperModels();

/// The keys every gripper file has, whatever its kind: type, name,
/// placement, reach, ranking (a kind lists them with its own when it rejects
/// an unknown key).
const std::set<std::string>& gripperCommonKeys();

}  // namespace ropecage::grasp
