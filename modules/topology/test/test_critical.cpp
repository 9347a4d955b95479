#include <gtest/gtest.h>

#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/topology/critical.hpp"
#include "ropecage/topology/field.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

topology::FloodResult flood(const core::SurfaceMesh& m, const Vec3& up) {
  const auto f = topology::computeField(m, up);
  return topology::floodCriticalPoints(m, f.values, f.sources);
}
}  // namespace

TEST(Flood, SphereHasOneTailAndNoSaddle) {
  const auto m = build(core::shapes::icosphere(1.0, 3));
  const auto r = flood(m, Vec3::UnitZ());
  EXPECT_TRUE(r.eulerHolds()) << r.flood_euler << " vs " << r.mesh_euler;
  EXPECT_EQ(r.ground_euler, 1);
  EXPECT_EQ(r.tails - r.splits - r.merges + r.minima, 1);
  EXPECT_GE(r.tails, 1);
}

TEST(Flood, UprightTorusHasASplitAndAMerge) {
  // Standing on its rim: the flood splits into two arms, merges at the top.
  const auto m = build(core::shapes::torus(1.0, 0.3, 64, 24, Vec3::UnitX()));
  const auto r = flood(m, Vec3::UnitZ());
  EXPECT_TRUE(r.eulerHolds());
  EXPECT_EQ(r.mesh_euler, 0);
  EXPECT_GE(r.splits, 1);
  EXPECT_GE(r.merges, 1);
  EXPECT_EQ(r.final_loops, 0);
}

TEST(Flood, Genus2SurfaceSatisfiesEuler) {
  const auto m = build(core::shapes::genus2(24));
  ASSERT_EQ(m.genus(), 2);
  for (const Vec3 up : std::vector<Vec3>{Vec3::UnitZ(), Vec3::UnitX(), Vec3(0.3, 1, 0.2).normalized()}) {
    const auto r = flood(m, up);
    EXPECT_TRUE(r.eulerHolds()) << r.flood_euler << " vs " << r.mesh_euler;
    EXPECT_EQ(r.mesh_euler, -2);
  }
}

TEST(Flood, EulerHoldsOnEveryClosedDatasetMesh) {
  const std::string dir = std::string(ROPECAGE_DATA_DIR) + "/meshes/";
  for (const char* name : {"spool", "handle", "dragknob", "cactus", "hand", "sphere", "pipe", "knot1", "eight", "joint",
                           "femur", "elephant", "anchor", "camel"}) {
    const auto loaded = core::loadMesh(dir + name + ".off");
    const auto m = build(loaded.soup);
    for (const Vec3 up : std::vector<Vec3>{Vec3::UnitZ(), Vec3::UnitY(), -Vec3::UnitX()}) {
      const auto r = flood(m, up);
      EXPECT_TRUE(r.eulerHolds()) << name << ": " << r.flood_euler << " vs " << r.mesh_euler;
      EXPECT_EQ(r.final_loops, 0) << name;
    }
  }
}

TEST(Flood, RejectsMismatchedField) {
  const auto m = build(core::shapes::icosphere(1.0, 1));
  EXPECT_THROW(topology::floodCriticalPoints(m, {1.0, 2.0}, {0}), core::InputError);
  EXPECT_THROW(topology::floodCriticalPoints(m, std::vector<double>(m.numVertices(), 0.0), {}), core::InputError);
}

namespace {
bool samePoints(const topology::FloodResult& a, const topology::FloodResult& b) {
  if (a.points.size() != b.points.size()) return false;
  for (size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    if (p.vertex != q.vertex || p.face != q.face || p.value != q.value || p.kind != q.kind) return false;
  }
  return true;
}
/// Feeds a Flooder as the solver settles the vertices (as the planner does, on one thread here).
struct FeedFlooder final : topology::VertexSink {
  topology::Flooder& f;
  explicit FeedFlooder(topology::Flooder& flooder) : f(flooder) {}
  void settled(int v, double d) override { f.add(v, d); }
};
}  // namespace

TEST(Flood, FedInTheSolversOrderItEqualsTheWholeFieldFlood) {
  const auto m = build(core::shapes::genus2(24));
  const Vec3 up = Vec3(0.3, 1, 0.2).normalized();
  topology::Flooder flooder(m, topology::groundVertices(m, up, topology::FieldOptions{}.ground_tolerance));
  FeedFlooder feed(flooder);
  const auto f = topology::computeField(m, up, {}, &feed);
  ASSERT_EQ(flooder.added(), m.numVertices());
  EXPECT_TRUE(flooder.ordered());
  const auto streamed = flooder.finish();
  const auto whole = topology::floodCriticalPoints(m, f.values, f.sources);
  EXPECT_TRUE(streamed.eulerHolds());
  EXPECT_GE(streamed.splits + streamed.merges, 4);  // genus 2: at least 2g saddles
  EXPECT_TRUE(samePoints(streamed, whole));
  EXPECT_EQ(streamed.ground_faces, whole.ground_faces);
  EXPECT_EQ(streamed.flood_euler, whole.flood_euler);
  EXPECT_EQ(streamed.final_loops, 0);
  // Flooding order: ascending values, each event at its face's highest vertex.
  for (size_t i = 0; i < streamed.points.size(); ++i) {
    const auto& p = streamed.points[i];
    if (i > 0) EXPECT_LE(streamed.points[i - 1].value, p.value);
    EXPECT_EQ(p.value, f.values[p.vertex]);
    for (int v : m.face(p.face)) EXPECT_TRUE(f.values[v] < p.value || (f.values[v] == p.value && v <= p.vertex));
  }
}

TEST(Flood, AFlooderSaysWhenItsVerticesCameOutOfOrder) {
  const auto m = build(core::shapes::icosphere(1.0, 2));
  const auto f = topology::computeField(m, Vec3::UnitZ());
  std::vector<int> order(m.numVertices());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return f.values[a] < f.values[b]; });
  std::swap(order[order.size() / 2], order[order.size() / 2 + 1]);  // two vertices out of order
  topology::Flooder flooder(m, f.sources);
  for (int v : order) flooder.add(v, f.values[v]);
  EXPECT_FALSE(flooder.ordered());
}

TEST(Flood, AFlooderRejectsMisuse) {
  const auto m = build(core::shapes::icosphere(1.0, 1));
  EXPECT_THROW(topology::Flooder(m, {}), core::InputError);
  EXPECT_THROW(topology::Flooder(m, {m.numVertices()}), core::InputError);
  topology::Flooder flooder(m, {0});
  EXPECT_TRUE(flooder.accepts(0));
  flooder.add(0, 0.0);
  EXPECT_FALSE(flooder.accepts(0)) << "added already";
  EXPECT_FALSE(flooder.accepts(-1));
  EXPECT_FALSE(flooder.accepts(m.numVertices()));
  EXPECT_TRUE(flooder.accepts(1));
  EXPECT_THROW(flooder.add(0, 0.0), std::invalid_argument);
  EXPECT_THROW(flooder.add(-1, 0.0), std::invalid_argument);
  EXPECT_THROW(flooder.finish(), std::logic_error);
}
