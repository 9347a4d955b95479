#include <gtest/gtest.h>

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

TEST(Field, SteinerIsCloserToTheGeodesicThanTheEdgeGraph) {
  // On the unit sphere the geodesic distance from the south pole to the
  // north pole is π; edge paths zig-zag and overestimate.
  const auto m = sphere(4);
  topology::FieldOptions o;
  o.ground_tolerance = 1e-6;
  o.method = "edge_graph";
  const auto edge = topology::computeField(m, Vec3::UnitZ(), o);
  o.method = "steiner";
  o.steiner_points = 3;
  const auto st = topology::computeField(m, Vec3::UnitZ(), o);
  // Exact geodesic on the polyhedron is a little under π (inscribed).
  EXPECT_GT(edge.max_value, st.max_value);
  EXPECT_NEAR(st.max_value, M_PI, 0.02 * M_PI);
  EXPECT_GT(st.graph_nodes, edge.graph_nodes);
  // Every vertex: Steiner distance ≤ edge distance, and ≥ straight-line distance.
  const Vec3 south(0, 0, -1);
  for (int v = 0; v < m.numVertices(); ++v) {
    EXPECT_LE(st.values[v], edge.values[v] + 1e-12);
    EXPECT_GE(st.values[v], (m.position(v) - south).norm() - 1e-9);
  }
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
