#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/planner.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

/// Every ring: a closed geodesic by the certificate, and every point on the surface.
void expectValidRings(const core::SurfaceMesh& m, const rings::PlanResult& r, const std::string& what) {
  for (const auto& ring : r.rings) {
    EXPECT_TRUE(ring.converged) << what;
    EXPECT_TRUE(ring.certificate.faces_ok) << what;
    EXPECT_LT(ring.certificate.residual(), 1e-6) << what << " ring of length " << ring.length;
    EXPECT_LE(ring.length, ring.initial_length + 1e-9) << what;
    ASSERT_EQ(ring.normals.size(), ring.points.size());
    for (size_t i = 0; i < ring.points.size(); ++i) {
      const auto& p = ring.points[i];
      if (p.onVertex()) {
        EXPECT_EQ(p.position, m.position(p.vertex));
      } else {
        ASSERT_GE(rings::findHalfedge(m, p.a, p.b), 0) << what << ": point not on an edge";
        EXPECT_GE(p.t, 0.0);
        EXPECT_LE(p.t, 1.0);
        EXPECT_LT((p.position - ((1 - p.t) * m.position(p.a) + p.t * m.position(p.b))).norm(), 1e-12);
      }
      EXPECT_NEAR(ring.normals[i].norm(), 1.0, 1e-9);
    }
  }
}
}  // namespace

TEST(Planner, SphereGivesNoRing) {
  const auto m = build(core::shapes::icosphere(1.0, 3));
  const auto r = rings::planRings(m, Vec3::UnitZ());
  EXPECT_TRUE(r.flood.eulerHolds());
  EXPECT_GT(r.initial_rings, 40);
  EXPECT_EQ(r.rings.size(), 0u);
  EXPECT_EQ(r.collapsed, r.initial_rings);
}

TEST(Planner, SpoolGivesTheNeckRingWithinOnePercent) {
  const double R = 1.0, r = 0.4, h = 2.0;
  const auto m = build(core::shapes::spool(R, r, h, 64, 128));
  const auto res = rings::planRings(m, Vec3::UnitZ());
  expectValidRings(m, res, "spool");
  ASSERT_GE(res.rings.size(), 1u);
  int necks = 0;
  for (const auto& ring : res.rings) {
    if (std::abs(ring.length - 2 * M_PI * r) < 0.01 * 2 * M_PI * r) {
      ++necks;
      EXPECT_TRUE(ring.caging.separating);
      // Sliding off either side means passing a flange rim of length ≈ 2πR.
      EXPECT_NEAR(ring.caging.escape_margin, 2 * M_PI * (R - r), 0.1 * 2 * M_PI * (R - r));
    }
  }
  EXPECT_EQ(necks, 1) << "the neck ring, once (merged)";
}

TEST(Planner, UprightTorusGivesNonSeparatingTubeRings) {
  const double R = 1.0, r = 0.3;
  const auto m = build(core::shapes::torus(R, r, 96, 32, Vec3::UnitX()));
  const auto res = rings::planRings(m, Vec3::UnitZ());
  expectValidRings(m, res, "torus");
  int nonsep = 0;
  for (const auto& ring : res.rings) {
    if (ring.caging.separating) continue;
    ++nonsep;
    EXPECT_NEAR(ring.length, 2 * M_PI * r, 0.02 * 2 * M_PI * r);
    EXPECT_TRUE(std::isinf(ring.caging.escape_margin));
  }
  EXPECT_GE(nonsep, 1);
}

TEST(Planner, Genus2GivesAtLeastTwoNonSeparatingRings) {
  const auto m = build(core::shapes::genus2(40));
  ASSERT_EQ(m.genus(), 2);
  for (const Vec3 up : std::vector<Vec3>{Vec3::UnitZ(), Vec3::UnitY()}) {
    const auto res = rings::planRings(m, up);
    expectValidRings(m, res, "genus2");
    int nonsep = 0;
    for (const auto& ring : res.rings) nonsep += !ring.caging.separating;
    EXPECT_GE(nonsep, 2);
  }
}

TEST(Planner, RealMeshesOfGenusGGiveAtLeastGNonSeparatingRings) {
  const std::string dir = std::string(ROPECAGE_DATA_DIR) + "/meshes/";
  const std::vector<std::pair<std::string, int>> meshes{{"pipe", 1}, {"knot1", 1}, {"eight", 2},  {"joint", 2},
                                                        {"femur", 2}, {"elephant", 3}, {"anchor", 4}};
  for (const auto& [name, genus] : meshes) {
    const auto m = build(core::loadMesh(dir + name + ".off").soup);
    ASSERT_EQ(m.genus(), genus) << name;
    const auto res = rings::planRings(m, Vec3::UnitZ());
    EXPECT_TRUE(res.flood.eulerHolds()) << name;
    expectValidRings(m, res, name);
    int nonsep = 0;
    for (const auto& ring : res.rings) nonsep += !ring.caging.separating;
    EXPECT_GE(nonsep, genus) << name;
  }
}

TEST(Planner, RejectsBadOptions) {
  const auto m = build(core::shapes::icosphere(1.0, 1));
  rings::PlannerOptions o;
  o.isovalues = 0;
  try {
    rings::planRings(m, Vec3::UnitZ(), o);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "rings.isovalues must be >= 1 (got 0)");
  }
}
