#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/shapes.hpp"
#include "ropecage/grasp/section.hpp"

using namespace ropecage;
using core::Vec3;
using grasp::Vec2;

namespace {

core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

std::vector<Vec2> circle(const Vec2& c, double r, int n = 64) {
  std::vector<Vec2> p;
  for (int k = 0; k < n; ++k) p.push_back(c + r * Vec2(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
  return p;
}

}  // namespace

TEST(Section, SphereThroughItsCentreIsOneCounterClockwiseCircle) {
  const double r = 0.5;
  const auto mesh = build(core::shapes::icosphere(r, 4));
  const grasp::MeshSlicer slicer(mesh);
  // Plane z = 0.1 (normal e1 × e2 = +z): a circle of radius sqrt(r² − 0.1²).
  const Vec3 o(0, 0, 0.1);
  const auto s = slicer.slice(o, Vec3::UnitX(), Vec3::UnitY(), o);
  ASSERT_EQ(s.chains.size(), 1u);
  const auto& c = s.chains[0];
  EXPECT_TRUE(c.closed);
  EXPECT_EQ(static_cast<int>(c.points.size()), s.faces);
  const double rc = std::sqrt(r * r - 0.01);
  for (const Vec2& p : c.points) EXPECT_NEAR(p.norm(), rc, 2e-3);  // chord sagitta of the 5k-face sphere
  EXPECT_GT(c.area, 0) << "outer boundary: counter-clockwise";
  EXPECT_NEAR(c.area, M_PI * rc * rc, 0.01 * M_PI * rc * rc);
  // The opposite normal (e1, e2 swapped) mirrors the curve: still counter-clockwise in its own frame.
  const auto m = slicer.slice(o, Vec3::UnitY(), Vec3::UnitX(), o);
  ASSERT_EQ(m.chains.size(), 1u);
  EXPECT_NEAR(m.chains[0].area, c.area, 1e-12);
  // A plane that misses the sphere: nothing.
  EXPECT_TRUE(slicer.slice(Vec3(0, 0, 0.6), Vec3::UnitX(), Vec3::UnitY(), Vec3::Zero()).chains.empty());
}

TEST(Section, TorusSectionsHaveTheirKnownPiecesAndHoles) {
  const double R = 0.1, r = 0.03;
  const auto mesh = build(core::shapes::torus(R, r, 96, 48, Vec3::UnitZ()));
  const grasp::MeshSlicer slicer(mesh);
  // Through the axis (plane y = 0): two tube circles, both outer boundaries.
  auto s = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ(), Vec3::Zero());
  ASSERT_EQ(s.chains.size(), 2u);
  for (const auto& c : s.chains) {
    EXPECT_TRUE(c.closed);
    EXPECT_NEAR(c.area, M_PI * r * r, 0.01 * M_PI * r * r);
    EXPECT_NEAR(std::abs(c.box.center().x()), R, 1e-3);
  }
  // Across the axis (plane z = 0): an annulus, outer R + r counter-clockwise, inner R − r clockwise.
  s = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::Zero());
  ASSERT_EQ(s.chains.size(), 2u);
  const auto& outer = s.chains[0].area > 0 ? s.chains[0] : s.chains[1];
  const auto& inner = s.chains[0].area > 0 ? s.chains[1] : s.chains[0];
  EXPECT_NEAR(outer.area, M_PI * (R + r) * (R + r), 0.01 * M_PI * (R + r) * (R + r));
  EXPECT_NEAR(inner.area, -M_PI * (R - r) * (R - r), 0.01 * M_PI * (R - r) * (R - r));
  // A ball around one tube only: one closed circle; a small ball on the annulus: open pieces.
  s = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ(), Vec3(R, 0, 0), 1.5 * r);
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_TRUE(s.chains[0].closed);
  s = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3(R + r, 0, 0), 0.5 * r);
  ASSERT_EQ(s.chains.size(), 1u);
  EXPECT_FALSE(s.chains[0].closed);
  EXPECT_EQ(s.chains[0].area, 0);
}

TEST(Section, LoopEvidenceCountsWhatTheLoopHolds) {
  const double R = 0.1, r = 0.03;
  const auto mesh = build(core::shapes::torus(R, r, 96, 48, Vec3::UnitZ()));
  const grasp::MeshSlicer slicer(mesh);
  const auto s = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitZ(), Vec3::Zero());
  const Vec2 ring_point(R + r, 0);  // on the right tube
  // Around the right tube only.
  auto ev = grasp::classifyLoop(s, circle(Vec2(R, 0), 1.5 * r), ring_point);
  EXPECT_TRUE(ev.ring_piece_closed);
  EXPECT_TRUE(ev.ring_piece_enclosed);
  EXPECT_EQ(ev.enclosed_pieces, 1);
  EXPECT_EQ(ev.crossed, 0);
  EXPECT_NEAR(ev.ring_distance, 0, 1e-3);
  // Around both tubes: one other piece.
  ev = grasp::classifyLoop(s, circle(Vec2(0, 0), R + 2 * r), ring_point);
  EXPECT_TRUE(ev.ring_piece_enclosed);
  EXPECT_EQ(ev.enclosed_pieces, 2);
  // Through the right tube: crosses it, encloses nothing.
  ev = grasp::classifyLoop(s, circle(Vec2(R + r, 0), r), ring_point);
  EXPECT_FALSE(ev.ring_piece_enclosed);
  EXPECT_EQ(ev.crossed, 1);
  EXPECT_EQ(ev.enclosed_pieces, 0);
  // Around the left tube: the ring's piece is not enclosed.
  ev = grasp::classifyLoop(s, circle(Vec2(-R, 0), 1.5 * r), ring_point);
  EXPECT_FALSE(ev.ring_piece_enclosed);
  EXPECT_EQ(ev.enclosed_pieces, 1);
  // A ring point on the annulus's hole: its piece is the outer boundary.
  const auto a = slicer.slice(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), Vec3::Zero());
  ev = grasp::classifyLoop(a, circle(Vec2::Zero(), R + 2 * r), Vec2(R - r, 0));
  ASSERT_GE(ev.ring_piece, 0);
  EXPECT_GT(a.chains[ev.ring_piece].area, 0);
  EXPECT_NE(ev.ring_piece, ev.ring_chain);
  EXPECT_TRUE(ev.ring_piece_enclosed);
  EXPECT_EQ(ev.enclosed_pieces, 1);
}

TEST(Section, PolygonHelpers) {
  const std::vector<Vec2> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(grasp::signedArea(square), 1.0);
  EXPECT_DOUBLE_EQ(grasp::polylineLength(square, true), 4.0);
  EXPECT_DOUBLE_EQ(grasp::polylineLength(square, false), 3.0);
  EXPECT_TRUE(grasp::insidePolygon(square, Vec2(0.5, 0.5)));
  EXPECT_FALSE(grasp::insidePolygon(square, Vec2(1.5, 0.5)));
  std::vector<Vec2> cloud = square;
  cloud.insert(cloud.end(), {{0.5, 0.5}, {0.2, 0.7}, {1, 0.5}, {0, 0}});
  const auto hull = grasp::convexHull(cloud);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_DOUBLE_EQ(grasp::signedArea(hull), 1.0);
  EXPECT_DOUBLE_EQ(grasp::distanceToPolyline(square, true, Vec2(0.5, 2)), 1.0);
  EXPECT_DOUBLE_EQ(grasp::distanceBetween(square, true, {{3, 0}, {3, 1}}, false), 2.0);
  EXPECT_DOUBLE_EQ(grasp::distanceBetween(square, true, {{0.5, 0.5}, {2, 0.5}}, false), 0.0);
}
