// A good plugin: "triangle" and "square", each with one option `size` (> 0).
#include "shapes.hpp"

namespace {

struct Polygon final : ropecage_test::Shape {
  Polygon(int n, double s) : n_(n), s_(s) {}
  int corners() const override { return n_; }
  double size() const override { return s_; }
  int n_;
  double s_;
};

std::unique_ptr<ropecage_test::Shape> make(int corners, const YAML::Node& options) {
  double size = 1.0;
  ropecage::core::OptionReader r(options);
  r.get("size", size);
  r.finish();
  r.check("size", size > 0, "> 0", size);
  return std::make_unique<Polygon>(corners, size);
}

}  // namespace

ROPECAGE_PLUGIN(registrar) {
  ++ropecage_test::shapesPluginRegistrations();
  registrar.add(ropecage_test::shapes(), "triangle", [](const YAML::Node& o) { return make(3, o); });
  registrar.add(ropecage_test::shapes(), "square", [](const YAML::Node& o) { return make(4, o); });
}
