// ropecage_grippers.so — the in-tree gripper kinds as a plugin, registered
// into grasp::gripperModels() when loaded (the kinds themselves are part of
// libropecage_grasp: makeSoftTwoFinger(), makeRope()).
#include "ropecage/core/plugin.hpp"
#include "ropecage/grasp/gripper.hpp"
#include "ropecage/grasp/rope.hpp"
#include "ropecage/grasp/soft_two_finger.hpp"

ROPECAGE_PLUGIN(registrar) {
  using namespace ropecage::grasp;
  registrar.add(gripperModels(), "soft_two_finger", [](const YAML::Node& own) { return detail::softTwoFingerFromYaml(own); });
  registrar.add(gripperModels(), "rope", [](const YAML::Node& own) { return detail::ropeFromYaml(own); });
}
