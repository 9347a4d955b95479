#include <gtest/gtest.h>

#include "ropecage/core/registry.hpp"
#include "ropecage/testing/errors.hpp"

using ropecage::core::InputError;
using ropecage::core::OptionReader;
using ropecage::core::Registry;

namespace {

const auto message = ropecage::test::inputErrorMessage;
struct Shape {
  virtual ~Shape() = default;
  virtual int corners() const = 0;
};
struct Polygon : Shape {
  explicit Polygon(int n) : n(n) {}
  int corners() const override { return n; }
  int n;
};

}  // namespace

TEST(Registry, CreatesByNameAndRejectsUnknownWithKnownListAndOrigins) {
  Registry<Shape> r("shape", {});
  r.add("triangle", [](const YAML::Node&) { return std::make_unique<Polygon>(3); });
  r.add("square", [](const YAML::Node&) { return std::make_unique<Polygon>(4); }, "/opt/square.so");
  EXPECT_EQ(r.create("square")->corners(), 4);
  EXPECT_EQ(r.create("triangle")->corners(), 3);
  EXPECT_EQ(r.names(), (std::vector<std::string>{"square", "triangle"}));
  EXPECT_EQ(message([&] { r.create("circle"); }),
            "shape: unknown back-end 'circle' (known: square (from /opt/square.so), triangle (from built in))");
  EXPECT_FALSE(r.contains("circle"));
  EXPECT_TRUE(r.contains("square"));
  try {
    r.add("square", [](const YAML::Node&) { return std::make_unique<Polygon>(4); });
    FAIL() << "no throw";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "shape 'square' registered twice (by /opt/square.so and by built in)");
  }
}

TEST(Registry, AFactoryValidatesItsOwnOptionsAndErrorsNameTheBackEndAndTheKey) {
  Registry<Shape> r("shape", {});
  r.add("polygon", [](const YAML::Node& options) {
    int corners = 3;
    OptionReader o(options);
    o.get("corners", corners);
    o.finish();
    o.check("corners", corners >= 3 && corners <= 1000, "in [3, 1000]", corners);
    return std::make_unique<Polygon>(corners);
  });
  EXPECT_EQ(r.create("polygon")->corners(), 3);  // no options: defaults
  EXPECT_EQ(r.create("polygon", YAML::Load("{corners: 6}"))->corners(), 6);
  EXPECT_EQ(message([&] { r.create("polygon", YAML::Load("{corner: 6}")); }),
            "shape 'polygon': unknown key 'corner' (known: corners)");
  EXPECT_EQ(message([&] { r.create("polygon", YAML::Load("{corners: many}"), "config: shapes"); }),
            "config: shapes: shape 'polygon': 'corners' has the wrong type");
  EXPECT_EQ(message([&] { r.create("polygon", YAML::Load("{corners: 2}")); }),
            "shape 'polygon': 'corners' must be in [3, 1000] (got 2)");
  EXPECT_EQ(message([&] { r.create("polygon", YAML::Load("[1, 2]")); }),
            "shape 'polygon': options must be a mapping of keys");
}

TEST(OptionReader, ABackEndWithoutOptionsRejectsEveryKey) {
  OptionReader none(YAML::Load("{steiner_points: 2}"));
  EXPECT_EQ(message([&] { none.finish(); }), "unknown key 'steiner_points' (this back-end takes no options)");
  OptionReader empty(YAML::Node{});
  EXPECT_NO_THROW(empty.finish());
}
