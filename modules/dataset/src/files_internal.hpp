// Helpers shared by the dataset module's file translation units (not installed).
#pragma once

#include <string>

#include "ropecage/dataset/types.hpp"

namespace ropecage::dataset::detail {

/// Writes `text` to `path` (binary, truncating); throws core::InputError.
void writeText(const std::string& path, const std::string& text);
/// The per-frame YAML sidecar of a depth frame.
std::string frameYaml(const DepthFrame& frame);

}  // namespace ropecage::dataset::detail
