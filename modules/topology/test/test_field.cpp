#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ropecage/core/shapes.hpp"
#include "ropecage/topology/field.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh sphere(int s) {
  auto soup = core::shapes::icosphere(1.0, s);
  return core::SurfaceMesh(soup.points, soup.triangles);
}
}  // namespace

TEST(Field, SourcesAreTheLowestVertices) {
  const auto m = sphere(3);
  double ground = 0;
  const auto s = topology::groundVertices(m, Vec3::UnitZ(), 1e-6, &ground);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(ground, -1.0, 1e-9);
  EXPECT_NEAR(m.position(s[0]).z(), -1.0, 1e-9);
}

namespace {
/// Mean relative error against the exact geodesic distance on the unit
/// sphere from the south pole, acos(−z), over vertices away from the pole.
double meanRelativeError(const core::SurfaceMesh& m, const std::vector<double>& g) {
  double sum = 0;
  int n = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    const double exact = std::acos(std::clamp(-m.position(v).z(), -1.0, 1.0));
    if (exact < 0.1) continue;
    sum += (g[v] - exact) / exact;
    ++n;
  }
  return sum / n;
}
}  // namespace

TEST(Field, SteinerPointsApproachTheGeodesicDistance) {
  // Edge paths zig-zag; Steiner points cut across faces (Kanai & Suzuki).
  const auto m = sphere(4);
  topology::FieldOptions o;
  o.ground_tolerance = 1e-6;
  o.method = "edge_graph";
  const auto edge = topology::computeField(m, Vec3::UnitZ(), o);
  o.method = "steiner";
  double previous = meanRelativeError(m, edge.values);
  EXPECT_GT(previous, 0.04);  // measured: +6.3 %
  for (int k : {1, 2, 3, 5}) {
    o.steiner_points = k;
    const auto st = topology::computeField(m, Vec3::UnitZ(), o);
    const double err = meanRelativeError(m, st.values);
    EXPECT_LT(err, previous) << k << " Steiner points";
    previous = err;
    EXPECT_GT(st.graph_nodes, edge.graph_nodes);
    for (int v = 0; v < m.numVertices(); ++v) {
      EXPECT_LE(st.values[v], edge.values[v] + 1e-12);
      EXPECT_GE(st.values[v], (m.position(v) - Vec3(0, 0, -1)).norm() - 1e-9);  // never below the chord
    }
  }
  EXPECT_LT(previous, 0.005);  // 5 points: measured +0.15 %
}

TEST(Field, RejectsBadOptions) {
  const auto m = sphere(1);
  topology::FieldOptions o;
  o.method = "heat";
  try {
    topology::computeField(m, Vec3::UnitZ(), o);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "unknown back-end 'heat' (known: edge_graph, steiner)");
  }
  o.method = "steiner";
  o.steiner_points = 0;
  EXPECT_THROW(topology::computeField(m, Vec3::UnitZ(), o), core::InputError);
  o.steiner_points = 2;
  EXPECT_THROW(topology::computeField(m, Vec3::Zero(), o), core::InputError);
}
