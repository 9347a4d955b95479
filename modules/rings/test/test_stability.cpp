#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/certificate.hpp"
#include "ropecage/topology/field.hpp"
#include "ropecage/rings/isocurve.hpp"
#include "ropecage/rings/stability.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }
std::vector<double> heights(const core::SurfaceMesh& m) {
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  return z;
}
}  // namespace

TEST(Ring, PushedSleeveOfALatitudeIsTheStripBesideIt) {
  const auto m = build(core::shapes::spool(1.0, 0.4, 2.0, 32, 48));
  // The latitude ring of vertices at the neck (z = 1): vertices in ring order.
  std::vector<int> ring;
  for (int v = 0; v < m.numVertices(); ++v)
    if (std::abs(m.position(v).z() - 1.0) < 1e-12) ring.push_back(v);
  ASSERT_EQ(ring.size(), 48u);
  std::sort(ring.begin(), ring.end(), [&](int a, int b) {
    return std::atan2(m.position(a).y(), m.position(a).x()) < std::atan2(m.position(b).y(), m.position(b).x());
  });
  for (bool left : {true, false}) {
    const auto s = rings::pushedSleeve(m, ring, left);
    ASSERT_TRUE(rings::isValidSleeve(m, s));
    // The strip lies on one side of the neck: its faces are all above or all below it.
    int above = 0, below = 0;
    for (int h : s.portals) {
      const auto& f = m.face(core::SurfaceMesh::faceOf(h));
      const double zc = (m.position(f[0]).z() + m.position(f[1]).z() + m.position(f[2]).z()) / 3;
      (zc > 1.0 ? above : below)++;
    }
    EXPECT_TRUE(above == 0 || below == 0);
    // Its left chain (pushed left) or right chain (pushed right) is the ring itself.
    const auto chain = left ? rings::rightChain(m, s) : rings::leftChain(m, s);
    EXPECT_EQ(chain.size(), ring.size());
  }
  // Not a closed walk through edges: empty.
  EXPECT_TRUE(rings::pushedSleeve(m, {ring[0], ring[10], ring[20]}, true).portals.empty());
}

TEST(Stability, TheSpoolNeckIsAStrictLocalMinimum) {
  const auto m = build(core::shapes::spool(1.0, 0.4, 2.0, 48, 64));
  const auto loops = rings::extractIsoLoops(m, heights(m), 0.8);
  ASSERT_EQ(loops.size(), 1u);
  const auto s = rings::stretchRing(m, loops[0].sleeve, m.bbox().diagonal());
  ASSERT_TRUE(s.converged);
  const auto r = rings::settleRing(m, s, m.bbox().diagonal(), {});
  EXPECT_TRUE(r.stable);
  EXPECT_FALSE(r.collapsed);
  EXPECT_EQ(r.descents, 0);
  for (double d : r.displaced_length) EXPECT_GE(d, s.length * (1 - 1e-6)) << "both displaced copies come back";
}

TEST(Stability, TheRingOnTheSpoolsFlatRimIsNoLocalMinimum) {
  // datasets/meshes/spool.off standing on x: the isocurve just above the
  // ground runs along the flange's rim through vertices that are exactly flat
  // (angle π on both sides), so it passes the certificate without a single
  // push (the 3.14 ring). Displaced, it slides down to the neck.
  const auto soup = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/spool.off").soup;
  const auto m = build(soup);
  const auto field = topology::computeField(m, Vec3::UnitX());
  const double diag = m.bbox().diagonal();
  int found = 0;
  for (double c : {0.02 * field.max_value, 0.04 * field.max_value}) {
    for (const auto& l : rings::extractIsoLoops(m, field.values, c)) {
      const auto s = rings::stretchRing(m, l.sleeve, diag);
      if (s.collapsed || s.rounds > 0 || s.length < 3.0) continue;
      ++found;
      EXPECT_LT(rings::certify(m, s.points).residual(), 1e-6) << "first-order optimal";
      const auto r = rings::settleRing(m, s, diag, {});
      EXPECT_TRUE(r.collapsed || r.descents > 0);
      if (!r.collapsed) {
        EXPECT_TRUE(r.stable);
        EXPECT_LT(r.ring.length, 0.5 * s.length) << "it ends on the neck";
      }
    }
  }
  EXPECT_GE(found, 1) << "the flat-rim ring is there";
}

TEST(Stability, DisabledKeepsTheRing) {
  const auto m = build(core::shapes::spool(1.0, 0.4, 2.0, 32, 48));
  const auto loops = rings::extractIsoLoops(m, heights(m), 0.7);
  const auto s = rings::stretchRing(m, loops[0].sleeve, m.bbox().diagonal());
  rings::StabilityOptions o;
  o.enabled = false;
  const auto r = rings::settleRing(m, s, m.bbox().diagonal(), {}, o);
  EXPECT_TRUE(r.stable);
  EXPECT_EQ(r.ring.length, s.length);
}

TEST(Stability, ACancelledTestSaysSoAndDecidesNothing) {
  const auto m = build(core::shapes::spool(1.0, 0.4, 2.0, 48, 64));
  const auto s = rings::stretchRing(m, rings::extractIsoLoops(m, heights(m), 0.8)[0].sleeve, m.bbox().diagonal());
  std::atomic<bool> cancel{true};
  const auto r = rings::settleRing(m, s, m.bbox().diagonal(), {}, {}, &cancel);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.stable);
  EXPECT_FALSE(r.collapsed);
  cancel = false;
  const auto done = rings::settleRing(m, s, m.bbox().diagonal(), {}, {}, &cancel);
  EXPECT_FALSE(done.cancelled);
  EXPECT_TRUE(done.stable);
}
