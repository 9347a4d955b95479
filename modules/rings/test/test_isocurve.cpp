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

TEST(Isocurve, LoopSetMatchesTheLoopsLevelByLevel) {
  const auto s = core::shapes::torus(1.0, 0.3, 48, 24, Vec3::UnitX());
  const core::SurfaceMesh m(s.points, s.triangles);
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  std::vector<double> levels;
  for (int i = 1; i < 40; ++i) levels.push_back(-1.3 + 2.6 * i / 40);
  const auto set = rings::extractIsoLoopSet(m, z, levels);
  size_t k = 0;
  for (double c : levels) {
    const auto loops = rings::extractIsoLoops(m, z, c);
    for (const auto& l : loops) {
      ASSERT_LT(k, set.loops.size());
      EXPECT_EQ(set.loops[k].isovalue, c);
      EXPECT_EQ(set.loops[k].sleeve.portals, l.sleeve.portals);
      EXPECT_NEAR(set.loops[k].length, l.length, 1e-12 * l.length);
      EXPECT_TRUE(set.loops[k].points.empty());
      ++k;
    }
  }
  EXPECT_EQ(k, set.loops.size());
}

TEST(Isocurve, LoopsOfOneBranchShareAnArc) {
  // Upright torus, height field: below the hole one loop per level (the
  // bottom branch), beside the hole two (the two arms), above it one again.
  const double R = 1.0, r = 0.3;
  const auto s = core::shapes::torus(R, r, 48, 24, Vec3::UnitX());
  const core::SurfaceMesh m(s.points, s.triangles);
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  std::vector<double> levels;
  for (int i = 1; i < 40; ++i) levels.push_back(-1.3 + 2.6 * i / 40);
  const auto set = rings::extractIsoLoopSet(m, z, levels);
  std::vector<int> bottom, arm_arcs, top;
  for (size_t i = 0; i < set.loops.size(); ++i) {
    const double c = set.loops[i].isovalue;
    if (c < -(R - r) - 0.05) bottom.push_back(set.arc[i]);
    else if (c > R - r + 0.05) top.push_back(set.arc[i]);
    else if (std::abs(c) < R - r - 0.05) arm_arcs.push_back(set.arc[i]);
  }
  ASSERT_FALSE(bottom.empty());
  ASSERT_FALSE(top.empty());
  for (int a : bottom) EXPECT_EQ(a, bottom.front());
  for (int a : top) EXPECT_EQ(a, top.front());
  EXPECT_NE(bottom.front(), top.front());
  std::sort(arm_arcs.begin(), arm_arcs.end());
  arm_arcs.erase(std::unique(arm_arcs.begin(), arm_arcs.end()), arm_arcs.end());
  EXPECT_EQ(arm_arcs.size(), 2u) << "two arms, one arc each";
  for (int a : arm_arcs) {
    EXPECT_NE(a, bottom.front());
    EXPECT_NE(a, top.front());
  }
}
