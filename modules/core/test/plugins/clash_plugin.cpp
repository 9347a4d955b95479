// Registers "pentagon" and "square", which the good plugin registers too: loading
// it after the good one must fail and add nothing (not even "pentagon").
#include "shapes.hpp"

namespace {
struct Pentagon final : ropecage_test::Shape {
  int corners() const override { return 5; }
  double size() const override { return 1; }
};
}  // namespace

ROPECAGE_PLUGIN(registrar) {
  registrar.add(ropecage_test::shapes(), "pentagon", [](const YAML::Node&) { return std::make_unique<Pentagon>(); });
  registrar.add(ropecage_test::shapes(), "square", [](const YAML::Node&) { return std::make_unique<Pentagon>(); });
}
