#include "shapes.hpp"

namespace ropecage_test {

ropecage::core::Registry<Shape>& shapes() {
  static auto* r = new ropecage::core::Registry<Shape>("shape", {});
  return *r;
}

int& shapesPluginRegistrations() {
  static int n = 0;
  return n;
}

}  // namespace ropecage_test
