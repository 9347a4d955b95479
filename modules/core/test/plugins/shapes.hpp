// A toy family for the plugin loader's tests: shapes with a corner count and
// a size, in a registry that lives in a shared library (libropecage_test_shapes)
// the test and its plugins both link, as ropecage's registries live in
// libropecage_<module>.so.
#pragma once

#include <memory>
#include <string>

#include "ropecage/core/plugin.hpp"

namespace ropecage_test {

struct Shape {
  virtual ~Shape() = default;
  virtual int corners() const = 0;
  virtual double size() const = 0;
};

/// The "shape" registry; no in-tree plugins.
ropecage::core::Registry<Shape>& shapes();

/// Registration calls of the good plugin so far (to see that loading twice registers once).
int& shapesPluginRegistrations();

}  // namespace ropecage_test
