#include <gtest/gtest.h>

#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/isocurve.hpp"

using namespace ropecage;
using core::Vec3;

TEST(Isocurve, HeightLevelsOfASphereAreSingleClosedLoops) {
  const auto s = core::shapes::icosphere(1.0, 3);
  const core::SurfaceMesh m(s.points, s.triangles);
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  for (double c : {-0.5, 0.0, 0.3, 0.9}) {
    const auto loops = rings::extractIsoLoops(m, z, c);
    ASSERT_EQ(loops.size(), 1u) << c;
    EXPECT_TRUE(rings::isValidSleeve(m, loops[0].sleeve));
    for (const auto& p : loops[0].points) EXPECT_NEAR(p.position.z(), c, 1e-12);
    const double r = std::sqrt(1 - c * c);
    EXPECT_NEAR(loops[0].length, 2 * M_PI * r, 0.05 * 2 * M_PI * r);
  }
}

TEST(Isocurve, IsovaluesOnVertexValuesStillGiveClosedLoops) {
  // c equal to vertex values (z = 0 hits the equator vertices exactly).
  const auto s = core::shapes::icosphere(1.0, 2);
  const core::SurfaceMesh m(s.points, s.triangles);
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = std::round(m.position(v).z() * 4) / 4;  // many exact ties
  for (double c : {-0.5, -0.25, 0.0, 0.25, 0.5}) {
    const auto loops = rings::extractIsoLoops(m, z, c);
    ASSERT_GE(loops.size(), 1u);
    for (const auto& l : loops) EXPECT_TRUE(rings::isValidSleeve(m, l.sleeve)) << c;
  }
}

TEST(Isocurve, MissedBranchesGetAnIsovalue) {
  // Critical values 0.30 and 0.31 fall between the uniform levels 0.25/0.5 (k=3).
  const auto c = rings::ringIsovalues(3, 1.0, {0.30, 0.31}, true);
  EXPECT_NE(std::find_if(c.begin(), c.end(), [](double x) { return std::abs(x - 0.305) < 1e-12; }), c.end());
  for (size_t i = 0; i + 1 < c.size(); ++i) EXPECT_LT(c[i], c[i + 1]);
  // Without the rule only the uniform ones.
  EXPECT_EQ(rings::ringIsovalues(3, 1.0, {0.30, 0.31}, false).size(), 3u);
}
