#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "ropecage/core/shapes.hpp"
#include "ropecage/report/decimate.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

double area(const core::TriangleSoup& s) {
  double a = 0;
  for (const auto& t : s.triangles) a += 0.5 * (s.points[t[1]] - s.points[t[0]]).cross(s.points[t[2]] - s.points[t[0]]).norm();
  return a;
}

// Signed volume (divergence theorem): positive for an outward-oriented closed surface.
double volume(const core::TriangleSoup& s) {
  double v = 0;
  for (const auto& t : s.triangles) v += s.points[t[0]].dot(s.points[t[1]].cross(s.points[t[2]])) / 6.0;
  return v;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(Cluster, SmallSoupIsReturnedAsIs) {
  const auto s = core::shapes::icosphere(1.0, 2);  // 320 faces
  report::ClusterOptions o;
  o.max_triangles = 320;
  const auto r = report::clusterVertices(s, o);
  EXPECT_FALSE(r.decimated);
  EXPECT_EQ(r.passes, 0);
  EXPECT_EQ(r.mesh.triangles, s.triangles);
  EXPECT_EQ(r.mesh.points, s.points);
}

TEST(Cluster, SphereKeepsItsShapeWithinTheCubeSize) {
  const double R = 0.3;
  const auto s = core::shapes::icosphere(R, 5, Vec3(1, -2, 0.5));  // 20480 faces
  report::ClusterOptions o;
  o.max_triangles = 2000;
  const auto r = report::clusterVertices(s, o);
  ASSERT_TRUE(r.decimated);
  EXPECT_LE(r.mesh.triangles.size(), 2000u);
  EXPECT_GE(r.mesh.triangles.size(), 500u) << "clustered far more than asked";
  EXPECT_GT(r.cell, 0);
  // Every output vertex is the mean of input vertices in one cube of side h,
  // all on the sphere: it is within h·√3 of the sphere.
  for (const auto& p : r.mesh.points) EXPECT_LE(std::abs((p - Vec3(1, -2, 0.5)).norm() - R), r.cell * std::sqrt(3.0));
  // Area and (signed) volume stay close: orientation is kept, nothing folds over.
  const double A = 4 * M_PI * R * R, V = 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_NEAR(area(r.mesh), A, 0.08 * A);
  const auto shifted = core::shapes::translate(r.mesh, -Vec3(1, -2, 0.5));
  EXPECT_NEAR(volume(shifted), V, 0.10 * V);
  // No degenerate triangle, no vertex set twice, every vertex used.
  std::set<std::array<int, 3>> seen;
  std::vector<bool> used(r.mesh.points.size(), false);
  for (const auto& t : r.mesh.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    auto k = t;
    std::sort(k.begin(), k.end());
    EXPECT_TRUE(seen.insert(k).second) << "triangle over the same three vertices twice";
    for (int v : t) used[v] = true;
  }
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; }));
}

TEST(Cluster, GrowsTheCubeUntilTheTargetIsMet) {
  const auto s = core::shapes::torus(0.4, 0.1, 128, 64, Vec3::UnitZ());  // 16384 faces
  for (int target : {8000, 3000, 600}) {
    report::ClusterOptions o;
    o.max_triangles = target;
    const auto r = report::clusterVertices(s, o);
    EXPECT_LE(r.mesh.triangles.size(), static_cast<size_t>(target)) << target;
    EXPECT_GE(r.mesh.triangles.size(), static_cast<size_t>(target / 4)) << target;
  }
}

TEST(Cluster, IsDeterministic) {
  const auto s = core::shapes::icosphere(1.0, 4);
  report::ClusterOptions o;
  o.max_triangles = 1000;
  const auto a = report::clusterVertices(s, o), b = report::clusterVertices(s, o);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
}

TEST(Cluster, RejectsBadInputNamingIt) {
  core::TriangleSoup s;
  s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 3}};
  EXPECT_EQ(message([&] { report::clusterVertices(s); }),
            "clusterVertices: triangle 0 has vertex index 3 out of range (3 vertices)");
  s.triangles = {{0, 1, 2}};
  s.points[1].y() = std::nan("");
  EXPECT_EQ(message([&] { report::clusterVertices(s); }), "clusterVertices: vertex 1 has a non-finite coordinate");
  s.points[1].y() = 0;
  report::ClusterOptions o;
  o.max_triangles = 0;
  EXPECT_EQ(message([&] { report::clusterVertices(s, o); }),
            "clusterVertices: max_triangles must be in [1, 50000000] (got 0)");
  o = {};
  o.growth = 1.0;
  EXPECT_EQ(message([&] { report::clusterVertices(s, o); }), "clusterVertices: growth must be in (1, 4] (got 1.000000)");
  o = {};
  o.max_passes = 0;
  EXPECT_EQ(message([&] { report::clusterVertices(s, o); }), "clusterVertices: max_passes must be in [1, 100] (got 0)");
  EXPECT_TRUE(report::clusterVertices(core::TriangleSoup{}).mesh.triangles.empty());
}
