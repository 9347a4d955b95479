#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/certificate.hpp"
#include "ropecage/topology/field.hpp"
#include "ropecage/rings/isocurve.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/rings/stability.hpp"
#include "ropecage/topology/homology.hpp"
#include "../src/planner_steps.hpp"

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

TEST(Ring, DisplacedSleevesStepOneRowAtATimeToEachSide) {
  const auto m = build(core::shapes::spool(1.0, 0.4, 2.0, 32, 48));
  std::vector<int> ring;
  for (int v = 0; v < m.numVertices(); ++v)
    if (std::abs(m.position(v).z() - 1.0) < 1e-12) ring.push_back(v);
  std::sort(ring.begin(), ring.end(), [&](int a, int b) {
    return std::atan2(m.position(a).y(), m.position(a).x()) < std::atan2(m.position(b).y(), m.position(b).x());
  });
  const auto strip = rings::pushedSleeve(m, ring, true);
  auto meanZ = [&](const rings::Sleeve& s) {
    double z = 0;
    for (int h : s.portals) {
      const auto& f = m.face(core::SurfaceMesh::faceOf(h));
      z += (m.position(f[0]).z() + m.position(f[1]).z() + m.position(f[2]).z()) / 3;
    }
    return z / s.portals.size();
  };
  const double z0 = meanZ(strip);
  double dir[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    double last = z0;
    for (int rows = 1; rows <= 4; ++rows) {
      const auto s = rings::displacedSleeve(m, strip, side == 0, rows);
      ASSERT_TRUE(rings::isValidSleeve(m, s)) << side << " " << rows;
      EXPECT_EQ(s.portals.size(), 48u * 2) << "a band of the 48-segment revolution";
      const double z = meanZ(s);
      const double step = z - last;
      EXPECT_GT(std::abs(step), 1e-3) << "each row moves on";
      if (rows == 1) dir[side] = step;
      EXPECT_GT(step * dir[side], 0) << "the same way every row";
      last = z;
    }
  }
  EXPECT_LT(dir[0] * dir[1], 0) << "left and right go opposite ways";
  EXPECT_EQ(rings::displacedSleeve(m, strip, true, 1).portals,
            rings::pushedSleeve(m, rings::leftChain(m, strip), true).portals);
}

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

namespace {
/// A torus (axis z, R = 1) whose tube narrows at twelve necks φ = π + jπ/6,
/// the deepest at φ = π: minor radius r0·(1 − a·cos 12(φ − π) − b·cos(φ − π)).
core::SurfaceMesh wavyTorus(double r0, double a, double b) {
  auto s = core::shapes::torus(1.0, r0, 192, 48);
  for (auto& p : s.points) {
    const double phi = std::atan2(p.y(), p.x());
    const Vec3 c(std::cos(phi), std::sin(phi), 0.0);
    const double f = 1 - a * std::cos(12 * (phi - M_PI)) - b * std::cos(phi - M_PI);
    p = c + (p - c) * f;
  }
  return build(s);
}
}  // namespace

TEST(Stability, TheDisplacementSearchReachesTheDeepestNeckOfAWavyTube) {
  // Each neck's meridian is a strict local minimum (the stability test keeps
  // it); the neighbouring neck, half a ring length away, is 0.29 % shorter.
  // Displaced 2, 4, 8, 16 rows to each side, the ring at φ = π + π/6 comes
  // back as the meridian at φ = π: 2π·r0·(1 − a − b), to discretisation.
  const double r0 = 0.3, a = 0.05, b = 0.02;
  const auto m = wavyTorus(r0, a, b);
  const auto basis = topology::computeHomology(m, 0);
  ASSERT_EQ(basis.genus, 1);
  const double diag = m.bbox().diagonal();
  const double phi0 = M_PI + M_PI / 6;
  std::vector<double> g(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) {
    const double d = std::atan2(m.position(v).y(), m.position(v).x()) - phi0;
    g[v] = std::atan2(std::sin(d), std::cos(d));
  }
  rings::Sleeve start;
  for (const auto& l : rings::extractIsoLoops(m, g, 1e-3)) {
    const Vec3 p = l.points[0].position;
    const double d = std::atan2(p.y(), p.x()) - phi0;
    if (std::abs(std::atan2(std::sin(d), std::cos(d))) < 0.1) start = l.sleeve;  // not the seam at φ0 + π
  }
  ASSERT_FALSE(start.portals.empty());
  rings::PlannerOptions o;
  const auto settled = rings::settleRing(m, rings::stretchRing(m, start, diag, o.stretch), diag, o.stretch, o.stability);
  ASSERT_TRUE(settled.stable);
  const double deepest = 2 * M_PI * r0 * (1 - a - b);
  const double local = 2 * M_PI * r0 * (1 - a - b * std::cos(M_PI / 6));
  EXPECT_NEAR(settled.ring.length, local, 2e-3 * local) << "the stability test stays at its own neck";

  auto run = [&](int rows, int threads) {
    rings::detail::Candidate c;
    c.ring = settled.ring;
    std::vector<rings::detail::Candidate> rs{c};
    std::vector<int> descents{0};
    std::vector<char> stable{1};
    rings::detail::StepStats st;
    rings::PlannerOptions po = o;
    po.homology.explore_rows = rows;
    rings::detail::exploreLinkedClasses(m, basis, rs, descents, stable, po, diag, threads, st);
    EXPECT_EQ(rs.size(), descents.size());
    EXPECT_EQ(rs.size(), stable.size());
    EXPECT_EQ(st.explored, static_cast<int>(rs.size()) - 1);
    return rs;
  };
  const auto found = run(64, 2);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[1].ring.length, deepest, 1e-3 * deepest);
  EXPECT_LT(found[1].ring.length, settled.ring.length * (1 - 1e-3));
  EXPECT_LT(rings::certify(m, found[1].ring.points).residual(), 1e-6);
  EXPECT_TRUE(rings::classifyRing(m, basis, found[1].ring.sleeve).linked());
  const auto one = run(64, 1);  // the same on one thread
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[1].ring.length, found[1].ring.length);
  EXPECT_EQ(run(0, 2).size(), 1u) << "explore_rows 0: off";
  EXPECT_EQ(run(4, 2).size(), 1u) << "4 rows do not reach the next neck";
}
