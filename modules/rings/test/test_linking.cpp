#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/caging.hpp"
#include "ropecage/rings/isocurve.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/rings/stretch.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

int lowest(const core::SurfaceMesh& m) {
  int best = 0;
  for (int v = 1; v < m.numVertices(); ++v)
    if (m.position(v).z() < m.position(best).z()) best = v;
  return best;
}

std::vector<double> coordinate(const core::SurfaceMesh& m, int axis) {
  std::vector<double> f(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) f[v] = m.position(v)[axis];
  return f;
}

/// The ring pushed outward along its normals, for the Gauss integral.
std::vector<Vec3> pushedOut(const core::SurfaceMesh& m, const std::vector<rings::SurfacePoint>& pts) {
  const auto vn = m.vertexNormals();
  std::vector<Vec3> p;
  for (const auto& q : pts) {
    const Vec3 n = q.onVertex() ? vn[q.vertex] : Vec3((1 - q.t) * vn[q.a] + q.t * vn[q.b]);
    p.push_back(q.position + 1e-4 * n.normalized());
  }
  return p;
}

}  // namespace

TEST(Linking, TorusMeridianIsLinkedLongitudeAndInnerEquatorAreNot) {
  const double R = 1.0, r = 0.3;
  const auto m = build(core::shapes::torus(R, r, 64, 24, Vec3::UnitZ()));
  const auto basis = topology::computeHomology(m, lowest(m));
  ASSERT_EQ(basis.genus, 1);
  const double diag = m.bbox().diagonal();
  // x = 0.01 cuts the flat torus in two meridians; z = 0.01 in the outer and inner equators.
  const auto meridians = rings::extractIsoLoops(m, coordinate(m, 0), 0.01);
  const auto equators = rings::extractIsoLoops(m, coordinate(m, 2), 0.01);
  ASSERT_EQ(meridians.size(), 2u);
  ASSERT_EQ(equators.size(), 2u);
  for (const auto& l : meridians) {
    const auto s = rings::stretchRing(m, l.sleeve, diag);
    ASSERT_FALSE(s.collapsed);
    EXPECT_NEAR(s.length, 2 * M_PI * r, 0.02 * 2 * M_PI * r);
    const auto c = rings::classifyRing(m, basis, s.sleeve);
    EXPECT_TRUE(c.simple);
    EXPECT_FALSE(c.separating());
    EXPECT_TRUE(c.linked());
    ASSERT_EQ(c.linking.size(), 1u);
    EXPECT_EQ(std::abs(c.linking[0]), 1);
    EXPECT_NEAR(topology::gaussLinkingIntegral(pushedOut(m, s.points), basis.solidCycles()[0]), c.linking[0], 1e-6);
  }
  for (const auto& l : equators) {
    const auto c = rings::classifyRing(m, basis, l.sleeve);
    EXPECT_TRUE(c.simple);
    EXPECT_FALSE(c.separating()) << "an equator goes around the hole";
    EXPECT_FALSE(c.linked()) << "an equator bounds a disk in the air (outer: with the hole; inner: in the hole)";
    EXPECT_EQ(c.linking[0], 0);
    EXPECT_NEAR(topology::gaussLinkingIntegral(pushedOut(m, l.points), basis.solidCycles()[0]), 0.0, 1e-6);
  }
}

TEST(Linking, SeparatingByHomologyAgreesWithTheCutTest) {
  // Every isocurve of the pretzel: class 0 exactly when cutting separates.
  const auto m = build(core::shapes::pretzel(3, 48));
  const auto basis = topology::computeHomology(m, lowest(m));
  ASSERT_EQ(basis.genus, 3);
  int separating = 0, not_separating = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const auto f = coordinate(m, axis);
    const rings::CagingAnalyzer analyzer(m, f);
    const double lo = *std::min_element(f.begin(), f.end()), hi = *std::max_element(f.begin(), f.end());
    for (int i = 1; i < 24; ++i) {
      for (const auto& l : rings::extractIsoLoops(m, f, lo + (hi - lo) * i / 24)) {
        const auto c = rings::classifyRing(m, basis, l.sleeve);
        if (!c.simple) continue;
        const auto cut = analyzer.analyze(l.sleeve, l.points);
        EXPECT_EQ(c.separating(), cut.separating) << "axis " << axis << " level " << i;
        (c.separating() ? separating : not_separating)++;
      }
    }
  }
  EXPECT_GT(separating, 5) << "levels near the ends cut off caps";
  EXPECT_GT(not_separating, 5) << "levels across the holes go around the tubes";
}

TEST(Linking, PlateHoleWallIsNotLinkedTheBridgeLoopIs) {
  const double a = 1.0, t = 0.2, r = 0.4;
  const auto m = build(core::shapes::plateWithHole(a, t, r, 64, 6, 4));
  const auto basis = topology::computeHomology(m, lowest(m));
  ASSERT_EQ(basis.genus, 1);
  // z = t/2 cuts the hole's wall and the outer wall: both go around the hole, neither is linked.
  const auto walls = rings::extractIsoLoops(m, coordinate(m, 2), 0.5 * t + 1e-3);
  ASSERT_EQ(walls.size(), 2u);
  for (const auto& l : walls) {
    const auto c = rings::classifyRing(m, basis, l.sleeve);
    EXPECT_FALSE(c.separating());
    EXPECT_FALSE(c.linked()) << "a rope along the wall slides out along the hole's axis";
  }
  // y = 0.001 cuts the plate in two loops through the hole, around the two bridges at x > 0 and x < 0.
  const auto bridges = rings::extractIsoLoops(m, coordinate(m, 1), 1e-3);
  ASSERT_EQ(bridges.size(), 2u);
  for (const auto& l : bridges) {
    const auto s = rings::stretchRing(m, l.sleeve, m.bbox().diagonal());
    const auto c = rings::classifyRing(m, basis, s.sleeve);
    EXPECT_TRUE(c.linked());
    EXPECT_NEAR(s.length, 2 * (a - r + t), 1e-9) << "the rectangle around the bridge";
    EXPECT_NEAR(topology::gaussLinkingIntegral(pushedOut(m, s.points), basis.solidCycles()[0]), c.linking[0], 1e-6);
  }
}

TEST(Linking, CanonicalSignMakesTheFirstNonZeroPositive) {
  EXPECT_EQ(rings::canonicalSign({0, -1, 2}), (std::vector<int>{0, 1, -2}));
  EXPECT_EQ(rings::canonicalSign({0, 3, -2}), (std::vector<int>{0, 3, -2}));
  EXPECT_EQ(rings::canonicalSign({0, 0}), (std::vector<int>{0, 0}));
}
