#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ropecage/core/plugin.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/topology/field.hpp"
#include "ropecage/testing/errors.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

const auto message = ropecage::test::inputErrorMessage;
core::SurfaceMesh sphere(int s) {
  auto soup = core::shapes::icosphere(1.0, s);
  return core::SurfaceMesh(soup.points, soup.triangles);
}
}  // namespace

TEST(Field, TheSolversComeFromTheirInTreePluginLoadedOnFirstUse) {
  const auto m = sphere(1);
  topology::FieldOptions o;
  o.method = "edge_graph";
  EXPECT_GT(topology::computeField(m, Vec3::UnitZ(), o).max_value, 0);
  const std::string plugin = core::inTreePluginDir() + "/ropecage_field_solvers.so";
  const auto entries = topology::fieldSolvers().entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].name, "edge_graph");
  EXPECT_EQ(entries[0].origin, plugin);
  EXPECT_EQ(entries[1].name, "steiner");
  EXPECT_EQ(entries[1].origin, plugin);
  for (const auto& p : core::loadedPlugins())  // nothing else was needed, so nothing else was opened
    EXPECT_EQ(p.path, plugin);
  EXPECT_EQ(topology::makeFieldSolver(topology::FieldOptions{})->options()["steiner_points"].as<int>(), 2);
}

TEST(Field, ReadsItsConfigSectionAndHandsTheSolverItsOwnKeys) {
  const auto o = topology::readFieldOptions(YAML::Load("{method: steiner, steiner_points: 3, ground_tolerance: 0.01}"));
  EXPECT_EQ(o.method, "steiner");
  EXPECT_EQ(o.ground_tolerance, 0.01);
  EXPECT_EQ(topology::makeFieldSolver(o)->options()["steiner_points"].as<int>(), 3);
  EXPECT_FALSE(o.solver_options["method"]);
  EXPECT_EQ(message([] { topology::readFieldOptions(YAML::Load("{method: steiner, steiner_pts: 3}")); }),
            "config: field: field_solver 'steiner': unknown key 'steiner_pts' (known: steiner_points)");
  EXPECT_EQ(message([] { topology::readFieldOptions(YAML::Load("{ground_tolerance: low}")); }),
            "config: 'field.ground_tolerance' has the wrong type");
}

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
    o.solver_options = YAML::Load("{steiner_points: " + std::to_string(k) + "}");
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
    const std::string plugin = core::inTreePluginDir() + "/ropecage_field_solvers.so";
    EXPECT_EQ(e.what(), "field_solver: unknown back-end 'heat' (known: edge_graph (from " + plugin +
                            "), steiner (from " + plugin + "))");
  }
  o.method = "steiner";
  o.solver_options = YAML::Load("{steiner_points: 0}");
  EXPECT_EQ(message([&] { topology::computeField(m, Vec3::UnitZ(), o); }),
            "field: field_solver 'steiner': 'steiner_points' must be in [1, 64] (use method 'edge_graph' for none) "
            "(got 0)");
  o.solver_options = YAML::Load("{steiner_point: 3}");
  EXPECT_EQ(message([&] { topology::computeField(m, Vec3::UnitZ(), o); }),
            "field: field_solver 'steiner': unknown key 'steiner_point' (known: steiner_points)");
  o.method = "edge_graph";
  o.solver_options = YAML::Load("{steiner_points: 2}");
  EXPECT_EQ(message([&] { topology::computeField(m, Vec3::UnitZ(), o); }),
            "field: field_solver 'edge_graph': unknown key 'steiner_points' (this back-end takes no options)");
  o.method = "steiner";
  o.solver_options = YAML::Node();
  EXPECT_THROW(topology::computeField(m, Vec3::Zero(), o), core::InputError);
}

namespace {
/// Records what a solver tells its sink.
struct Recorder final : topology::VertexSink {
  std::vector<std::pair<int, double>> seen;
  void settled(int v, double d) override { seen.emplace_back(v, d); }
};
}  // namespace

TEST(Field, BothSolversTellEveryVertexOnceInAscendingOrderWithItsValue) {
  auto soup = core::shapes::genus2(16);
  const core::SurfaceMesh m(soup.points, soup.triangles);
  for (const char* method : {"steiner", "edge_graph"}) {
    topology::FieldOptions o;
    o.method = method;
    Recorder rec;
    const auto f = topology::computeField(m, Vec3(0.3, 1, 0.2), o, &rec);
    EXPECT_EQ(f.values, topology::computeField(m, Vec3(0.3, 1, 0.2), o).values) << method;
    ASSERT_EQ(rec.seen.size(), static_cast<size_t>(m.numVertices())) << method;
    std::vector<char> once(m.numVertices(), 0);
    for (size_t i = 0; i < rec.seen.size(); ++i) {
      const auto [v, d] = rec.seen[i];
      ASSERT_GE(v, 0);
      ASSERT_LT(v, m.numVertices());
      EXPECT_FALSE(once[v]) << method << ": vertex " << v << " told twice";
      once[v] = 1;
      EXPECT_EQ(d, f.values[v]) << method << ": vertex " << v;
      if (i > 0) EXPECT_LE(rec.seen[i - 1].second, d) << method << ": position " << i;
    }
  }
}
