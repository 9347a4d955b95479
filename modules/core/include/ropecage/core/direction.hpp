// ropecage/core/direction.hpp — directions given on command lines and in
// configs: x, y, z, -x, -y, -z (or +x, …) or a vector "a,b,c".
#pragma once

#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

/// The unit direction `text` names. Throws InputError "<what> must be one of
/// x, y, z, -x, -y, -z or a non-zero vector 'a,b,c' (got '…')".
Vec3 parseDirection(const std::string& text, const std::string& what = "--up");

}  // namespace ropecage::core
