#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/reconstruct/surface.hpp"

using namespace ropecage;
using core::TriangleSoup;
using core::Vec3;

namespace {

core::SurfaceMesh build(const TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

/// Faces of `s` with every vertex at height z.
std::vector<int> facesAtHeight(const TriangleSoup& s, double z) {
  std::vector<int> out;
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    bool all = true;
    for (int v : s.triangles[f]) all = all && std::abs(s.points[v].z() - z) < 1e-12;
    if (all) out.push_back(static_cast<int>(f));
  }
  return out;
}

}  // namespace

TEST(Cut, SphereCutGivesAFlatCapAndTheCapVolume) {
  const auto sphere = core::shapes::icosphere(1.0, 4);
  const double h = 0.3;
  const auto cut = reconstruct::cutBelowPlane(sphere, Vec3::UnitZ(), h);
  const auto report = core::validate(cut.mesh);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(cut.loops, 1);
  EXPECT_GT(cut.faces_removed, 0);
  EXPECT_GT(cut.faces_split, 0);
  EXPECT_GT(cut.cap_faces, 0);
  for (const Vec3& p : cut.mesh.points) EXPECT_GE(p.z(), h - 1e-12);
  const auto mesh = build(cut.mesh);
  EXPECT_EQ(mesh.genus(), 0);
  const auto cap = facesAtHeight(cut.mesh, h);
  EXPECT_EQ(static_cast<int>(cap.size()), cut.cap_faces);
  for (int f : cap) EXPECT_LT((mesh.faceNormal(f) - Vec3(0, 0, -1)).norm(), 1e-9) << "cap faces point down (outward)";
  // Spherical cap above z = h: π (R − h)² (2R + h) / 3, up to the icosphere's facets.
  const double exact = M_PI * (1 - h) * (1 - h) * (2 + h) / 3;
  EXPECT_NEAR(mesh.signedVolume(), exact, 0.01 * exact);
}

TEST(Cut, FlatTorusCutThroughTheMiddleGetsAnAnnulusCap) {
  const auto torus = core::shapes::torus(1.0, 0.3, 64, 24, Vec3::UnitZ());
  const auto cut = reconstruct::cutBelowPlane(torus, Vec3::UnitZ(), 0.01);
  const auto report = core::validate(cut.mesh);
  ASSERT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(cut.loops, 2) << "outer and inner circle";
  const auto mesh = build(cut.mesh);
  EXPECT_EQ(mesh.countComponents(), 1);
  EXPECT_EQ(mesh.genus(), 1);
  // No cap face covers the hole in the middle.
  for (int f : facesAtHeight(cut.mesh, 0.01)) {
    const auto& t = cut.mesh.triangles[f];
    const Vec3 c = (cut.mesh.points[t[0]] + cut.mesh.points[t[1]] + cut.mesh.points[t[2]]) / 3;
    EXPECT_GT(std::hypot(c.x(), c.y()), 0.69);
    EXPECT_LT(std::hypot(c.x(), c.y()), 1.31);
  }
  EXPECT_GT(mesh.signedVolume(), 0);
}

TEST(Cut, ACutBelowTheSurfaceChangesNothingAndOneAboveIsAnError) {
  const auto sphere = core::shapes::icosphere(1.0, 2);
  const auto same = reconstruct::cutBelowPlane(sphere, Vec3::UnitZ(), -1.5);
  EXPECT_EQ(same.mesh.points, sphere.points);
  EXPECT_EQ(same.mesh.triangles, sphere.triangles);
  EXPECT_EQ(same.faces_removed, 0);
  EXPECT_EQ(same.loops, 0);
  try {
    reconstruct::cutBelowPlane(sphere, Vec3::UnitZ(), 1.5);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "cut: nothing of the surface is above the cut plane");
  }
  // Any direction: cut along −x keeps x ≤ 0.2.
  const auto side = reconstruct::cutBelowPlane(sphere, -Vec3::UnitX(), -0.2);
  EXPECT_TRUE(core::validate(side.mesh).ok());
  for (const Vec3& p : side.mesh.points) EXPECT_LE(p.x(), 0.2 + 1e-12);
}

TEST(Trim, RemovesTheVerticesBelowTheQuantile) {
  auto grid = core::shapes::icosphere(1.0, 3);  // 642 vertices
  std::vector<double> density(grid.points.size());
  for (std::size_t i = 0; i < density.size(); ++i) density[i] = grid.points[i].z() + 1e-9 * static_cast<double>(i);  // low at the bottom, no ties
  int faces = 0;
  auto trimmed = grid;
  const int removed = reconstruct::trimByDensity(trimmed, density, 0.1, &faces);
  EXPECT_EQ(removed, 64);
  EXPECT_GT(faces, 0);
  EXPECT_EQ(trimmed.triangles.size(), grid.triangles.size() - faces);
  double lo = 1;
  for (const Vec3& p : trimmed.points) lo = std::min(lo, p.z());
  EXPECT_GT(lo, -0.85);
  auto untouched = grid;
  EXPECT_EQ(reconstruct::trimByDensity(untouched, density, 0.0), 0);
  EXPECT_EQ(reconstruct::trimByDensity(untouched, {}, 0.5), 0);
  EXPECT_THROW(reconstruct::trimByDensity(untouched, {1.0, 2.0}, 0.5), core::InputError);
}

TEST(AlphaWrap, ClosesAnOpenSurfaceAtTheOffset) {
  auto sphere = core::shapes::icosphere(1.0, 4);
  TriangleSoup open = sphere;
  open.triangles.clear();
  for (const auto& t : sphere.triangles)
    if (sphere.points[t[0]].z() > -0.5 && sphere.points[t[1]].z() > -0.5 && sphere.points[t[2]].z() > -0.5)
      open.triangles.push_back(t);
  ASSERT_FALSE(core::validate(open).ok());
  const double offset = 0.02;
  const auto wrap = reconstruct::alphaWrap(open, {}, 0.1, offset);
  const auto report = core::validate(wrap);
  ASSERT_TRUE(report.ok()) << report.summary();
  const auto mesh = build(wrap);
  EXPECT_EQ(mesh.countComponents(), 1);
  EXPECT_EQ(mesh.genus(), 0);
  EXPECT_GT(mesh.signedVolume(), 0) << "outward";
  const auto d = reconstruct::distancesToSurface(wrap.points, open);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  EXPECT_NEAR(mean, offset, 0.3 * offset);
}

TEST(AlphaWrap, WrapsPointsAndRejectsNothing) {
  const auto sphere = core::shapes::icosphere(1.0, 4);
  const auto pts = reconstruct::sampleSurface(sphere, 3000, 5);
  const auto wrap = reconstruct::alphaWrap({}, pts, 0.2, 0.02);
  EXPECT_TRUE(core::validate(wrap).ok());
  EXPECT_EQ(build(wrap).genus(), 0);
  try {
    reconstruct::alphaWrap({}, {}, 0.2, 0.02);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "alpha wrap: nothing to wrap (no faces, no points)");
  }
  EXPECT_THROW(reconstruct::alphaWrap(sphere, {}, 0.0, 0.02), core::InputError);
}

TEST(Distance, PointToTriangleByHand) {
  TriangleSoup tri;
  tri.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  tri.triangles = {{0, 1, 2}};
  const auto d = reconstruct::distancesToSurface({Vec3(0.2, 0.2, 0.5), Vec3(0.5, -1, 0), Vec3(-3, -4, 0), Vec3(1, 1, 0)}, tri);
  EXPECT_NEAR(d[0], 0.5, 1e-12);             // above the interior
  EXPECT_NEAR(d[1], 1.0, 1e-12);             // beyond an edge
  EXPECT_NEAR(d[2], 5.0, 1e-12);             // beyond a vertex
  EXPECT_NEAR(d[3], std::sqrt(0.5), 1e-12);  // beyond the hypotenuse
}

TEST(Distance, ChamferOfConcentricSpheresIsTheirGap) {
  const auto a = core::shapes::icosphere(1.0, 4);
  const auto b = core::shapes::icosphere(1.01, 4);
  EXPECT_NEAR(reconstruct::chamferDistance(a, b, 5000), 0.01, 0.0005);
  EXPECT_LT(reconstruct::chamferDistance(a, a, 5000), 1e-12);
  const auto far = core::shapes::translate(a, Vec3(3, 0, 0));
  EXPECT_GT(reconstruct::chamferDistance(a, far, 2000), 1.0);
}
