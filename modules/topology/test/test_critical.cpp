#include <gtest/gtest.h>

#include <filesystem>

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
