#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/certificate.hpp"
#include "ropecage/rings/isocurve.hpp"
#include "ropecage/rings/stretch.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
std::vector<double> heights(const core::SurfaceMesh& m) {
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  return z;
}
}  // namespace

TEST(Stretch, LoopOnASpoolFlankSlidesToTheNeck) {
  const double R = 1.0, r = 0.4, h = 2.0;
  const int segments = 96;
  const auto s = core::shapes::spool(R, r, h, 48, segments);
  const core::SurfaceMesh m(s.points, s.triangles);
  const auto z = heights(m);
  for (double c : {0.55, 0.8, 1.37}) {
    const auto loops = rings::extractIsoLoops(m, z, c);
    ASSERT_EQ(loops.size(), 1u);
    const auto res = rings::stretchRing(m, loops[0].sleeve, m.bbox().diagonal());
    ASSERT_FALSE(res.collapsed) << res.collapse_reason;
    EXPECT_TRUE(res.converged);
    EXPECT_LE(res.length, loops[0].length + 1e-12);
    const double neck = 2 * segments * r * std::sin(M_PI / segments);  // inscribed polygon
    EXPECT_NEAR(res.length, neck, 0.01 * 2 * M_PI * r) << "from z = " << c;
    for (const auto& p : res.points) EXPECT_NEAR(p.position.z(), h / 2, 0.02 * h);
    const auto cert = rings::certify(m, res.points);
    EXPECT_TRUE(cert.faces_ok);
    EXPECT_LT(cert.residual(), 1e-6);
  }
}

TEST(Stretch, CancelEndsTheStretchBeforeTheNextRound) {
  const auto s = core::shapes::spool(1.0, 0.4, 2.0, 48, 96);
  const core::SurfaceMesh m(s.points, s.triangles);
  const auto loops = rings::extractIsoLoops(m, heights(m), 0.55);
  ASSERT_EQ(loops.size(), 1u);
  const double diag = m.bbox().diagonal();
  const auto whole = rings::stretchRing(m, loops[0].sleeve, diag);
  ASSERT_TRUE(whole.converged);
  ASSERT_GT(whole.rounds, 3) << "a stretch long enough to cut short";
  EXPECT_FALSE(whole.stopped);

  std::atomic<bool> cancel{true};
  const auto none = rings::stretchRing(m, loops[0].sleeve, diag, {}, {}, &cancel);
  EXPECT_TRUE(none.stopped);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(none.rounds, 0);
  EXPECT_TRUE(none.points.empty()) << "cut short before any strip was measured";

  // Set after the second round's measurement (by the stop callback, which
  // itself never stops): the third round does not start.
  cancel = false;
  int asked = 0;
  const auto cut = rings::stretchRing(
      m, loops[0].sleeve, diag, {},
      [&](const rings::StretchResult&) {
        if (++asked == 2) cancel = true;
        return false;
      },
      &cancel);
  EXPECT_TRUE(cut.stopped);
  EXPECT_FALSE(cut.converged);
  EXPECT_EQ(cut.rounds, 2);
  EXPECT_EQ(asked, 2);
  EXPECT_GT(cut.length, whole.length) << "not yet at the neck";
}

TEST(Stretch, EveryLoopOnASphereCollapses) {
  const auto s = core::shapes::icosphere(1.0, 3);
  const core::SurfaceMesh m(s.points, s.triangles);
  const auto z = heights(m);
  for (double c : {-0.7, -0.2, 0.0, 0.45, 0.9}) {
    const auto loops = rings::extractIsoLoops(m, z, c);
    ASSERT_EQ(loops.size(), 1u);
    const auto res = rings::stretchRing(m, loops[0].sleeve, m.bbox().diagonal());
    EXPECT_TRUE(res.collapsed) << "z = " << c << " length " << res.length;
  }
}

TEST(Stretch, TorusMeridianStaysAMeridian) {
  const double R = 1.0, r = 0.3;
  const auto s = core::shapes::torus(R, r, 96, 32, Vec3::UnitX());
  const core::SurfaceMesh m(s.points, s.triangles);
  const auto z = heights(m);
  // Level z = 0 cuts the upright torus in two meridians.
  const auto loops = rings::extractIsoLoops(m, z, 0.0123);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& l : loops) {
    const auto res = rings::stretchRing(m, l.sleeve, m.bbox().diagonal());
    ASSERT_FALSE(res.collapsed);
    EXPECT_NEAR(res.length, 2 * M_PI * r, 0.02 * 2 * M_PI * r);
    EXPECT_LT(rings::certify(m, res.points).residual(), 1e-6);
  }
}

TEST(Stretch, RejectsAnInvalidStrip) {
  const auto s = core::shapes::icosphere(1.0, 1);
  const core::SurfaceMesh m(s.points, s.triangles);
  EXPECT_THROW(rings::stretchRing(m, rings::Sleeve{{0, 5, 17}}, 1.0), std::invalid_argument);
}

TEST(Certificate, DetectsABentRing) {
  // A height loop on the spool's flank is not a geodesic: the certificate must say so.
  const auto s = core::shapes::spool(1.0, 0.4, 2.0, 32, 64);
  const core::SurfaceMesh m(s.points, s.triangles);
  const auto loops = rings::extractIsoLoops(m, heights(m), 0.6);
  ASSERT_EQ(loops.size(), 1u);
  const auto c = rings::certify(m, loops[0].points);
  EXPECT_TRUE(c.faces_ok);
  EXPECT_GT(c.residual(), 1e-3);
}
