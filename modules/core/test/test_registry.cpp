#include <gtest/gtest.h>

#include "ropecage/core/registry.hpp"

namespace {
struct Shape {
  virtual ~Shape() = default;
  virtual int corners() const = 0;
};
struct Triangle : Shape {
  int corners() const override { return 3; }
};
struct Square : Shape {
  int corners() const override { return 4; }
};
}  // namespace

TEST(Registry, CreatesByNameAndRejectsUnknownWithKnownList) {
  ropecage::core::Registry<Shape> r;
  r.add("triangle", [] { return std::make_unique<Triangle>(); });
  r.add("square", [] { return std::make_unique<Square>(); });
  EXPECT_EQ(r.create("square")->corners(), 4);
  EXPECT_EQ(r.create("triangle")->corners(), 3);
  try {
    r.create("circle");
    FAIL() << "no throw";
  } catch (const ropecage::core::InputError& e) {
    EXPECT_STREQ(e.what(), "unknown back-end 'circle' (known: square, triangle)");
  }
  EXPECT_THROW(r.add("square", [] { return std::make_unique<Square>(); }), std::logic_error);
}
