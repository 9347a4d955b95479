#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "ropecage/grasp/gripper.hpp"
#include "ropecage/grasp/rope.hpp"
#include "ropecage/grasp/soft_two_finger.hpp"

using namespace ropecage;
using grasp::Vec2;

namespace {

const std::string kCommon = R"(placement: {samples_per_ring: 32, min_standoff: 0.003, standoff_step: 0.004, max_standoff: 0.05}
reach: {max_approach_up_deg: 10, wrist_radius: 0.03, wrist_length: 0.15}
ranking: {nms_distance: 0.01, nms_angle_deg: 15}
)";
const std::string kSoft = R"(type: soft_two_finger
name: test
palm: {x: 0.03, y: 0.10, z: 0.04}
finger: {length: 0.08, width: 0.02, thickness: 0.01, max_opening: 0.08, curl: 0.05, tip_margin: 0.008}
)" + kCommon;
const std::string kRope = R"(type: rope
name: lasso
rope: {length: 0.5, diameter: 0.006, play: 0.25}
hand: {x: 0.03, y: 0.04, z: 0.03}
)" + kCommon;

/// `text` with the first occurrence of `from` replaced by `to`.
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}
std::string with(const std::string& from, const std::string& to) { return with(kSoft, from, to); }

std::string errorOf(const std::string& yaml) {
  try {
    grasp::gripperFromYaml(yaml);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

/// A circle of radius r through the origin, centred at (r, 0): the neck of a spool seen by the hand.
grasp::RingOutline circleOutline(double r, int n = 64) {
  grasp::RingOutline o;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    o.points.push_back(Vec2(r - r * std::cos(a), r * std::sin(a)));
  }
  o.depth = 2 * r;
  o.v_min = -r;
  o.v_max = r;
  o.length = 2 * M_PI * r;
  return o;
}

}  // namespace

TEST(Gripper, DefaultFilesAreTheDefaultModels) {
  const auto g = grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/soft_two_finger.yaml");
  const grasp::GripperModel d;
  EXPECT_EQ(g.type(), "soft_two_finger");
  EXPECT_EQ(g.name, d.name);
  EXPECT_EQ(g.hand->parameters(), d.hand->parameters());
  EXPECT_EQ(g.placement.samples_per_ring, d.placement.samples_per_ring);
  EXPECT_DOUBLE_EQ(g.placement.min_standoff, d.placement.min_standoff);
  EXPECT_DOUBLE_EQ(g.placement.standoff_step, d.placement.standoff_step);
  EXPECT_DOUBLE_EQ(g.placement.max_standoff, d.placement.max_standoff);
  EXPECT_DOUBLE_EQ(g.reach.max_approach_up_deg, d.reach.max_approach_up_deg);
  EXPECT_DOUBLE_EQ(g.reach.wrist_radius, d.reach.wrist_radius);
  EXPECT_DOUBLE_EQ(g.reach.wrist_length, d.reach.wrist_length);
  EXPECT_DOUBLE_EQ(g.ranking.nms_distance, d.ranking.nms_distance);
  EXPECT_DOUBLE_EQ(g.ranking.nms_angle_deg, d.ranking.nms_angle_deg);
  EXPECT_NO_THROW(grasp::validateGripper(d));
  const auto rope = grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/rope.yaml");
  EXPECT_EQ(rope.type(), "rope");
  EXPECT_EQ(rope.hand->parameters(), grasp::makeRope({})->parameters());
}

TEST(Gripper, KindsAreMadeByName) {
  std::vector<std::string> kinds;
  for (const auto& e : grasp::gripperModels().entries()) {
    kinds.push_back(e.name);
    EXPECT_NE(e.origin.find("ropecage_grippers.so"), std::string::npos) << e.origin << ": an in-tree plugin";
  }
  EXPECT_EQ(kinds, (std::vector<std::string>{"rope", "soft_two_finger"}));
  const auto soft = grasp::gripperFromYaml(kSoft);
  EXPECT_EQ(soft.type(), "soft_two_finger");
  EXPECT_EQ(soft.name, "test");
  EXPECT_DOUBLE_EQ(soft.hand->reach(), 0.08);
  EXPECT_TRUE(std::isnan(soft.hand->loopLength(0.1, 0.2)));
  const auto rope = grasp::gripperFromYaml(kRope);
  EXPECT_EQ(rope.type(), "rope");
  EXPECT_EQ(rope.name, "lasso");
  EXPECT_DOUBLE_EQ(rope.hand->reach(), 0.25);
  // The rope tightens between the ring's length and its escape width.
  EXPECT_DOUBLE_EQ(rope.hand->loopLength(0.1, 0.3), 0.1 + 0.25 * 0.2);
  EXPECT_DOUBLE_EQ(rope.hand->loopLength(0.1, std::numeric_limits<double>::infinity()), 0.1 * 1.25);
  EXPECT_EQ(errorOf(with("type: soft_two_finger", "type: gecko")),
            "gripper: unknown type 'gecko' (known: rope, soft_two_finger)");
  EXPECT_EQ(errorOf(with("type: soft_two_finger\n", "")), "gripper: missing key 'type' (one of: rope, soft_two_finger)");
}

TEST(Gripper, RejectsBadValuesByKey) {
  EXPECT_EQ(errorOf(with("y: 0.10", "y: -0.1")), "gripper: 'palm.y' must be > 0 (got -0.1)");
  EXPECT_EQ(errorOf(with("width: 0.02", "width: 0")), "gripper: 'finger.width' must be > 0 (got 0)");
  EXPECT_EQ(errorOf(with("curl: 0.05", "curl: -1")), "gripper: 'finger.curl' must be > 0 (got -1)");
  EXPECT_EQ(errorOf(with("max_opening: 0.08", "max_opening: .inf")),
            "gripper: 'finger.max_opening' must be finite (got inf)");
  EXPECT_EQ(errorOf(with("y: 0.10", "y: 0.09")),
            "gripper: 'palm.y' (0.09) must be >= 'finger.max_opening' + 2 × 'finger.thickness' (0.1): the fingers "
            "are mounted on the palm");
  EXPECT_EQ(errorOf(with("samples_per_ring: 32", "samples_per_ring: 2")),
            "gripper: 'placement.samples_per_ring' must be in [3, 1024] (got 2)");
  EXPECT_EQ(errorOf(with("samples_per_ring: 32", "samples_per_ring: 100000")),
            "gripper: 'placement.samples_per_ring' must be in [3, 1024] (got 100000)");
  EXPECT_EQ(errorOf(with("standoff_step: 0.004", "standoff_step: 0.00001")),
            "gripper: 'placement.max_standoff' − 'placement.min_standoff' must be at most 256 × "
            "'placement.standoff_step' (got 4700 steps)");
  EXPECT_EQ(errorOf(with("max_standoff: 0.05", "max_standoff: 0.001")),
            "gripper: 'placement.max_standoff' (0.001) must be >= 'placement.min_standoff' (0.003)");
  EXPECT_EQ(errorOf(with("max_approach_up_deg: 10", "max_approach_up_deg: 100")),
            "gripper: 'reach.max_approach_up_deg' must be in [-90, 90] (got 100)");
  EXPECT_EQ(errorOf(with("wrist_radius: 0.03", "wrist_radius: 0")), "gripper: 'reach.wrist_radius' must be > 0 (got 0)");
  EXPECT_EQ(errorOf(with("nms_angle_deg: 15", "nms_angle_deg: 200")),
            "gripper: 'ranking.nms_angle_deg' must be in [0, 180] (got 200)");
  EXPECT_EQ(errorOf(with(kRope, "play: 0.25", "play: 3")), "gripper: 'rope.play' must be in [0, 2] (got 3)");
  EXPECT_EQ(errorOf(with(kRope, "diameter: 0.006", "diameter: 0")), "gripper: 'rope.diameter' must be > 0 (got 0)");
}

TEST(Gripper, RejectsMissingUnknownAndMistypedKeys) {
  EXPECT_EQ(errorOf(with(", curl: 0.05", "")), "gripper: missing key 'finger.curl'");
  EXPECT_EQ(errorOf(with("name: test\n", "")), "gripper: missing key 'name'");
  EXPECT_EQ(errorOf(with("palm: {x: 0.03, y: 0.10, z: 0.04}\n", "")), "gripper: missing key 'palm'");
  EXPECT_EQ(errorOf(with(kRope, "hand: {x: 0.03, y: 0.04, z: 0.03}\n", "")), "gripper: missing key 'hand'");
  EXPECT_EQ(errorOf(with("curl: 0.05", "curl: 0.05, colour: red")),
            "gripper: unknown key 'finger.colour' (known: curl, length, max_opening, thickness, tip_margin, width)");
  EXPECT_EQ(errorOf(kSoft + "fingers: 2\n"),
            "gripper: unknown key 'fingers' (known: finger, name, palm, placement, ranking, reach, type)");
  // A rope has no fingers.
  EXPECT_EQ(errorOf(kRope + "finger: {length: 1}\n"),
            "gripper: unknown key 'finger' (known: hand, name, placement, ranking, reach, rope, type)");
  EXPECT_EQ(errorOf(with("nms_distance", "nms_dist")),
            "gripper: unknown key 'ranking.nms_dist' (known: nms_angle_deg, nms_distance)");
  // A key that is not a scalar (fuzz_yaml's finding, fuzz/regress/yaml/found_gripper_key_not_scalar.yaml).
  EXPECT_EQ(errorOf(kSoft + "? [a, b]\n: 1\n").rfind("gripper: '<string>' has a value of the wrong kind: ", 0), 0u)
      << errorOf(kSoft + "? [a, b]\n: 1\n");
  EXPECT_EQ(errorOf(with("length: 0.08", "length: long")), "gripper: 'finger.length' must be a number (got 'long')");
  EXPECT_EQ(errorOf(with("length: 0.08", "length: [1, 2]")),
            "gripper: 'finger.length' must be a number (got a sequence)");
  EXPECT_EQ(errorOf(with("samples_per_ring: 32", "samples_per_ring: 3.5")),
            "gripper: 'placement.samples_per_ring' must be an integer (got '3.5')");
  EXPECT_EQ(errorOf(with("palm: {x: 0.03, y: 0.10, z: 0.04}", "palm: 3")), "gripper: 'palm' must be a mapping (got '3')");
  EXPECT_EQ(errorOf(with("type: soft_two_finger", "type: [a]")), "gripper: 'type' must be a string (got a sequence)");
  EXPECT_EQ(errorOf("- a\n- b\n"),
            "gripper: '<string>' must be a mapping (type, name, placement, reach, ranking, …)");
  EXPECT_EQ(errorOf(""), "gripper: '<string>' is empty");
  EXPECT_EQ(errorOf("palm: {x: 1").rfind("gripper: '<string>' is not valid YAML: ", 0), 0u);
}

TEST(Gripper, FileErrorsNameTheFile) {
  try {
    grasp::loadGripper("/nonexistent/gripper.yaml");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "gripper: cannot read '/nonexistent/gripper.yaml'");
  }
  const std::string path = ::testing::TempDir() + "grasp_bad_gripper.yaml";
  {
    std::ofstream(path) << with("thickness: 0.01", "thickness: .nan");
  }
  try {
    grasp::loadGripper(path);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "gripper: 'finger.thickness' must be finite (got nan)");
  }
}

// The soft hand around a 4 cm neck (the spool of test_planner): fingertips
// at the neck's depth plus the margin, touching; a closed counter-clockwise
// loop around the whole circle; the reasons when it cannot close.
TEST(SoftTwoFinger, ClosesAroundANeckWithTouchingTips) {
  const grasp::GripperModel g;
  const double r = 0.02, s = 0.005;
  const auto ring = circleOutline(r);
  const grasp::Closure c = g.hand->close(ring, s, NAN);
  ASSERT_EQ(c.failure, "");
  EXPECT_DOUBLE_EQ(c.standoff, s);
  EXPECT_DOUBLE_EQ(c.back, -s - 0.03);
  EXPECT_DOUBLE_EQ(c.tip_depth, 2 * r + 0.008);
  EXPECT_NEAR((c.tips[0] - c.tips[1]).norm(), 0.01, 1e-12) << "tips touch: their centres one thickness apart";
  EXPECT_NEAR(c.tips[0].x(), 2 * r + 0.008, 1e-12);
  EXPECT_GT(grasp::signedArea(c.loop), 0);
  EXPECT_NEAR(c.loop_length, grasp::polylineLength(c.loop, true), 1e-12);
  for (const Vec2& q : ring.points) EXPECT_TRUE(grasp::insidePolygon(c.loop, q));
  // Nothing of the loop comes closer to the neck than the palm front (s): the curl clears it.
  EXPECT_NEAR(grasp::distanceBetween(c.loop, true, ring.points, true), s, 1e-12);
  // Palm front: the loop's back edge at u = −s spans both finger bases.
  double umin = 1;
  for (const Vec2& q : c.loop) umin = std::min(umin, q.x());
  EXPECT_DOUBLE_EQ(umin, -s);
  std::vector<std::string> names;
  for (const auto& p : c.parts) names.push_back(p.name + (p.body ? "*" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"palm*", "finger0.proximal", "finger0.distal1", "finger0.distal2",
                                             "finger0.distal3", "finger0.distal4", "finger1.proximal",
                                             "finger1.distal1", "finger1.distal2", "finger1.distal3",
                                             "finger1.distal4"}));
}

TEST(SoftTwoFinger, SaysWhyItCannotClose) {
  grasp::SoftTwoFingerParams p;
  p.finger.max_opening = 0.035;
  p.palm.y = 0.06;
  EXPECT_EQ(grasp::makeSoftTwoFinger(p)->close(circleOutline(0.02), 0.005, NAN).failure,
            "gripper cannot close: needs opening 0.04 m > max_opening 0.035 m");
  p = {};
  p.finger.curl = 0.03;  // tips travel (0.08 + 0.01)/2 − 0.005 = 0.04
  EXPECT_EQ(grasp::makeSoftTwoFinger(p)->close(circleOutline(0.02), 0.005, NAN).failure,
            "gripper cannot close: fingertips must curl 0.04 m > curl 0.03 m");
  p = {};
  // Quarter circle of radius 0.04 after a straight part of s + (0.048 − 0.04): 0.0628 + 0.013 = 0.0758.
  const auto c = grasp::makeSoftTwoFinger(p)->close(circleOutline(0.02), 0.005, NAN);
  EXPECT_EQ(c.failure, "");
  p.finger.length = 0.075;
  const auto short_fingers = grasp::makeSoftTwoFinger(p)->close(circleOutline(0.02), 0.005, NAN);
  EXPECT_EQ(short_fingers.failure, "gripper cannot close: fingers need length 0.0758 m > finger.length 0.075 m");
  EXPECT_TRUE(short_fingers.beyond_reach);
}

// The rope around the same neck: its loop has the asked length, lies a rope
// radius off the neck, and is knotted behind p_r towards the hand.
TEST(Rope, TightensToTheAskedLengthAroundTheRing) {
  const auto rope = grasp::makeRope({});
  const auto ring = circleOutline(0.02);
  const double want = rope->loopLength(ring.length, 0.28);
  EXPECT_NEAR(want, ring.length + 0.25 * (0.28 - ring.length), 1e-15);
  const auto c = rope->close(ring, 0.01, want);
  ASSERT_EQ(c.failure, "");
  EXPECT_NEAR(c.loop_length, want, 2e-3 * want);
  EXPECT_GT(grasp::signedArea(c.loop), 0);
  EXPECT_NEAR(grasp::distanceBetween(c.loop, true, ring.points, true), 0.003, 2e-4);
  for (const Vec2& q : ring.points) EXPECT_TRUE(grasp::insidePolygon(c.loop, q));
  double umin = 1;
  for (const Vec2& q : c.loop) umin = std::min(umin, q.x());
  EXPECT_LT(umin, -0.003) << "the knot pulls the loop behind p_r";
  EXPECT_NEAR(c.standoff, -umin + 0.01, 1e-9) << "the hand is the stand-off behind the knot";
  ASSERT_EQ(c.parts.size(), 2u);
  EXPECT_EQ(c.parts[0].name, "hand");
  EXPECT_EQ(c.parts[1].name, "rope.tail");
  EXPECT_TRUE(c.parts[0].body && c.parts[1].body);
  // A loop asked shorter than the ring's hull is the hull.
  const auto tight = rope->close(ring, 0.01, 0.01);
  EXPECT_NEAR(tight.loop_length, ring.length + 2 * M_PI * 0.003, 1e-3);
  grasp::RopeParams p;
  p.rope.length = 0.1;
  const auto short_rope = grasp::makeRope(p)->close(ring, 0.01, want);
  EXPECT_EQ(short_rope.failure, "gripper cannot close: rope too short: loop 0.164 m + tail 0.013 m > rope.length 0.1 m");
  EXPECT_TRUE(short_rope.beyond_reach);
}
