#include <gtest/gtest.h>

#include <fstream>

#include "ropecage/grasp/gripper.hpp"

using namespace ropecage;

namespace {

const std::string kValid = R"(name: test
palm: {x: 0.03, y: 0.10, z: 0.04}
finger: {length: 0.08, width: 0.02, thickness: 0.01, max_opening: 0.08, curl: 0.05}
thresholds: {tau_g: 0.005, tau_f: 0.06, tau_tip: 0.005, samples_per_ring: 32}
)";

/// kValid with the first occurrence of `from` replaced by `to`.
std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string errorOf(const std::string& yaml) {
  try {
    grasp::gripperFromYaml(yaml);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Gripper, DefaultFileIsTheDefaultModel) {
  const auto g = grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/soft_two_finger.yaml");
  const grasp::GripperModel d;
  EXPECT_EQ(g.name, d.name);
  EXPECT_DOUBLE_EQ(g.palm.x, d.palm.x);
  EXPECT_DOUBLE_EQ(g.palm.y, d.palm.y);
  EXPECT_DOUBLE_EQ(g.palm.z, d.palm.z);
  EXPECT_DOUBLE_EQ(g.finger.length, d.finger.length);
  EXPECT_DOUBLE_EQ(g.finger.width, d.finger.width);
  EXPECT_DOUBLE_EQ(g.finger.thickness, d.finger.thickness);
  EXPECT_DOUBLE_EQ(g.finger.max_opening, d.finger.max_opening);
  EXPECT_DOUBLE_EQ(g.finger.curl, d.finger.curl);
  EXPECT_DOUBLE_EQ(g.thresholds.tau_g, d.thresholds.tau_g);
  EXPECT_DOUBLE_EQ(g.thresholds.tau_f, d.thresholds.tau_f);
  EXPECT_DOUBLE_EQ(g.thresholds.tau_tip, d.thresholds.tau_tip);
  EXPECT_EQ(g.thresholds.samples_per_ring, d.thresholds.samples_per_ring);
  EXPECT_NO_THROW(grasp::validateGripper(d));
}

TEST(Gripper, RopeFileLoads) {
  const auto g = grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/rope.yaml");
  EXPECT_EQ(g.name, "rope");
  EXPECT_DOUBLE_EQ(g.finger.thickness, 0.006);
  EXPECT_DOUBLE_EQ(g.finger.width, 0.006);
  EXPECT_LT(g.thresholds.tau_f, g.finger.length);
  // The back of the loop spans the opening and both sides.
  EXPECT_NEAR(g.palm.y, g.finger.max_opening + 2 * g.finger.thickness, 1e-12);
}

TEST(Gripper, ParsesEveryKey) {
  const auto g = grasp::gripperFromYaml(kValid);
  EXPECT_EQ(g.name, "test");
  EXPECT_DOUBLE_EQ(g.finger.length, 0.08);
  EXPECT_DOUBLE_EQ(g.thresholds.tau_f, 0.06);
  EXPECT_EQ(g.thresholds.samples_per_ring, 32);
}

TEST(Gripper, TauFMustBeSmallerThanTheFingerLength) {
  EXPECT_EQ(errorOf(with("tau_f: 0.06", "tau_f: 0.09")),
            "gripper: 'thresholds.tau_f' (0.09) must be smaller than 'finger.length' (0.08)");
  EXPECT_EQ(errorOf(with("tau_f: 0.06", "tau_f: 0.08")),
            "gripper: 'thresholds.tau_f' (0.08) must be smaller than 'finger.length' (0.08)");
}

TEST(Gripper, RejectsNonPositiveSizes) {
  EXPECT_EQ(errorOf(with("y: 0.10", "y: -0.1")), "gripper: 'palm.y' must be > 0 (got -0.1)");
  EXPECT_EQ(errorOf(with("width: 0.02", "width: 0")), "gripper: 'finger.width' must be > 0 (got 0)");
  EXPECT_EQ(errorOf(with("curl: 0.05", "curl: -1")), "gripper: 'finger.curl' must be > 0 (got -1)");
  EXPECT_EQ(errorOf(with("tau_g: 0.005", "tau_g: 0")), "gripper: 'thresholds.tau_g' must be > 0 (got 0)");
  EXPECT_EQ(errorOf(with("max_opening: 0.08", "max_opening: .inf")),
            "gripper: 'finger.max_opening' must be finite (got inf)");
  EXPECT_EQ(errorOf(with("samples_per_ring: 32", "samples_per_ring: 2")),
            "gripper: 'thresholds.samples_per_ring' must be >= 3 (got 2)");
}

TEST(Gripper, RejectsMissingKeys) {
  EXPECT_EQ(errorOf(with(", curl: 0.05", "")), "gripper: missing key 'finger.curl'");
  EXPECT_EQ(errorOf(with("name: test\n", "")), "gripper: missing key 'name'");
  EXPECT_EQ(errorOf(with("palm: {x: 0.03, y: 0.10, z: 0.04}\n", "")), "gripper: missing key 'palm'");
}

TEST(Gripper, RejectsUnknownKeys) {
  EXPECT_EQ(errorOf(with("curl: 0.05", "curl: 0.05, colour: red")),
            "gripper: unknown key 'finger.colour' (known: curl, length, max_opening, thickness, width)");
  EXPECT_EQ(errorOf(kValid + "fingers: 2\n"), "gripper: unknown key 'fingers' (known: finger, name, palm, thresholds)");
  EXPECT_EQ(errorOf(with("tau_tip", "tau_top")),
            "gripper: unknown key 'thresholds.tau_top' (known: samples_per_ring, tau_f, tau_g, tau_tip)");
}

TEST(Gripper, RejectsWrongTypes) {
  EXPECT_EQ(errorOf(with("length: 0.08", "length: long")), "gripper: 'finger.length' must be a number (got 'long')");
  EXPECT_EQ(errorOf(with("length: 0.08", "length: [1, 2]")),
            "gripper: 'finger.length' must be a number (got a sequence)");
  EXPECT_EQ(errorOf(with("samples_per_ring: 32", "samples_per_ring: 3.5")),
            "gripper: 'thresholds.samples_per_ring' must be an integer (got '3.5')");
  EXPECT_EQ(errorOf(with("palm: {x: 0.03, y: 0.10, z: 0.04}", "palm: 3")), "gripper: 'palm' must be a mapping (got '3')");
  EXPECT_EQ(errorOf("- a\n- b\n"), "gripper: '<string>' must be a mapping (name, palm, finger, thresholds)");
  EXPECT_EQ(errorOf(""), "gripper: '<string>' is empty");
  EXPECT_EQ(errorOf("palm: {x: 1"), errorOf("palm: {x: 1"));  // deterministic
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
    std::ofstream(path) << with("tau_f: 0.06", "tau_f: 0.09");
  }
  try {
    grasp::loadGripper(path);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "gripper: 'thresholds.tau_f' (0.09) must be smaller than 'finger.length' (0.08)");
  }
}
