// Private: registration of the FCL collision checker (src/fcl_checker.cpp,
// the only translation unit that includes FCL).
#pragma once

#include "ropecage/grasp/collision.hpp"

namespace ropecage::grasp::detail {

/// Registers "fcl" in `registry`.
void addFclChecker(CollisionCheckerRegistry& registry);

}  // namespace ropecage::grasp::detail
