#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/topology/homology.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

std::vector<Vec3> circle(const Vec3& centre, const Vec3& e1, const Vec3& e2, double radius, int n) {
  std::vector<Vec3> c;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    c.push_back(centre + radius * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  return c;
}

int lowestVertex(const core::SurfaceMesh& m) {
  int best = 0;
  for (int v = 1; v < m.numVertices(); ++v)
    if (m.position(v).z() < m.position(best).z()) best = v;
  return best;
}

/// Polyline of a vertex loop.
std::vector<Vec3> positions(const core::SurfaceMesh& m, const std::vector<int>& loop) {
  std::vector<Vec3> p;
  for (int v : loop) p.push_back(m.position(v));
  return p;
}

}  // namespace

TEST(Linking, HopfLinkIsOneAndUnlinkedCirclesAreZero) {
  const auto a = circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1.0, 64);
  const auto b = circle(Vec3(1, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 1.0, 48);  // through a's disk once
  const int lk = topology::linkingNumber(a, b);
  EXPECT_EQ(std::abs(lk), 1);
  EXPECT_NEAR(topology::gaussLinkingIntegral(a, b), lk, 1e-9) << "crossing count and Gauss integral agree in sign";
  // Reversing one curve flips the sign; the pairing is symmetric.
  auto rb = b;
  std::reverse(rb.begin(), rb.end());
  EXPECT_EQ(topology::linkingNumber(a, rb), -lk);
  EXPECT_EQ(topology::linkingNumber(b, a), lk);
  const auto far = circle(Vec3(3, 0, 0), Vec3::UnitX(), Vec3::UnitZ(), 1.0, 48);
  EXPECT_EQ(topology::linkingNumber(a, far), 0);
  EXPECT_NEAR(topology::gaussLinkingIntegral(a, far), 0.0, 1e-9);
}

TEST(Linking, TwoTurnsAroundACircleLinkTwice) {
  const auto a = circle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 1.0, 80);
  // A (2,1) torus curve around a's circle: winds twice around the core.
  std::vector<Vec3> b;
  for (int i = 0; i < 200; ++i) {
    const double t = 2 * M_PI * i / 200;
    const double phi = t, theta = 2 * t;
    const Vec3 radial(std::cos(phi), std::sin(phi), 0);
    b.push_back((1 + 0.3 * std::cos(theta)) * radial + 0.3 * std::sin(theta) * Vec3::UnitZ());
  }
  EXPECT_EQ(std::abs(topology::linkingNumber(a, b)), 2);
  EXPECT_NEAR(std::abs(topology::gaussLinkingIntegral(a, b)), 2.0, 1e-9);
}

TEST(Homology, SphereHasNoGenerators) {
  const auto m = build(core::shapes::icosphere(1.0, 2));
  const auto b = topology::computeHomology(m, 0);
  EXPECT_EQ(b.genus, 0);
  EXPECT_TRUE(b.generators.empty());
  EXPECT_TRUE(b.solid_basis.empty());
}

TEST(Homology, TorusBasisLinksTheMeridianAndNotTheLongitude) {
  const double R = 1.0, r = 0.3;
  const auto m = build(core::shapes::torus(R, r, 48, 24, Vec3::UnitZ()));
  const auto b = topology::computeHomology(m, lowestVertex(m));
  ASSERT_EQ(b.genus, 1);
  ASSERT_EQ(b.generators.size(), 2u);
  ASSERT_EQ(b.solid_basis.size(), 1u);
  // X_i · D_k = δ_ik: each primal loop has unit coefficients.
  for (int i = 0; i < 2; ++i) {
    const auto c = b.classOfWalk(m, b.primal_loops[i].vertices);
    for (int k = 0; k < 2; ++k) EXPECT_EQ(c[k], i == k ? 1 : 0);
  }
  // Vertex loops of the torus grid: major index i, minor j (v = i·24 + j).
  std::vector<int> meridian, longitude_outer, longitude_inner;
  for (int j = 0; j < 24; ++j) meridian.push_back(5 * 24 + j);
  for (int i = 0; i < 48; ++i) longitude_outer.push_back(i * 24 + 0);
  for (int i = 0; i < 48; ++i) longitude_inner.push_back(i * 24 + 12);
  const auto lm = b.linkingOf(b.classOfWalk(m, meridian));
  const auto lo = b.linkingOf(b.classOfWalk(m, longitude_outer));
  const auto li = b.linkingOf(b.classOfWalk(m, longitude_inner));
  EXPECT_EQ(std::abs(lm[0]), 1) << "the meridian goes around the tube: linked";
  EXPECT_EQ(lo[0], 0) << "the outer equator bounds a disk outside (with the hole): not linked";
  EXPECT_EQ(li[0], 0) << "the inner equator bounds a disk in the hole: not linked";
  // Independent check: the Gauss integral of the loops pushed outward against the solid's cycle.
  const auto vn = m.vertexNormals();
  auto pushed = [&](const std::vector<int>& loop) {
    std::vector<Vec3> p;
    for (int v : loop) p.push_back(m.position(v) + 1e-3 * vn[v]);
    return p;
  };
  const auto cycle = b.solidCycles()[0];
  EXPECT_NEAR(topology::gaussLinkingIntegral(pushed(meridian), cycle), lm[0], 1e-6);
  EXPECT_NEAR(topology::gaussLinkingIntegral(pushed(longitude_outer), cycle), 0.0, 1e-6);
  EXPECT_NEAR(topology::gaussLinkingIntegral(pushed(longitude_inner), cycle), 0.0, 1e-6);
  // The solid's cycle lies inside: its points are within the tube.
  for (const Vec3& p : cycle) EXPECT_LT(std::hypot(std::hypot(p.x(), p.y()) - R, p.z()), r);
}

TEST(Homology, LinkingMatrixMatchesTheGaussIntegral) {
  const auto m = build(core::shapes::genus2(36));
  const auto b = topology::computeHomology(m, lowestVertex(m));
  ASSERT_EQ(b.genus, 2);
  ASSERT_EQ(b.solid_basis.size(), 2u);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(topology::gaussLinkingIntegral(positions(m, b.primal_loops[i].vertices), b.dual_loops[k]),
                  b.linking_matrix[i][k], 1e-6)
          << i << ", " << k;
}

namespace {
/// Six classes, two loops each: what the loop-search tests ask for.
topology::LoopSearchOptions sixClassesTwoLoops() {
  topology::LoopSearchOptions o;
  o.max_classes = 6;
  o.per_class = 2;
  return o;
}
}  // namespace

TEST(Homology, LinkedLoopsOfAGenus2SurfaceSpanTwoClasses) {
  const auto m = build(core::shapes::genus2(36));
  const auto b = topology::computeHomology(m, lowestVertex(m));
  const topology::LoopSearchOptions o = sixClassesTwoLoops();
  const auto loops = topology::shortLinkedLoops(m, b, o);
  ASSERT_GE(loops.size(), 2u);
  // The first loops of the two smallest classes are independent linking vectors.
  std::vector<std::vector<int>> keys;
  for (const auto& l : loops)
    if (keys.empty() || keys.back() != l.linking) keys.push_back(l.linking);
  ASSERT_GE(keys.size(), 2u);
  EXPECT_NE(keys[0][0] * keys[1][1] - keys[0][1] * keys[1][0], 0);
  for (const auto& l : loops) {
    EXPECT_EQ(b.linkingOf(b.classOfWalk(m, l.loop.vertices)), l.linking);
    double len = 0;
    for (size_t i = 0; i < l.loop.vertices.size(); ++i)
      len += (m.position(l.loop.vertices[(i + 1) % l.loop.vertices.size()]) - m.position(l.loop.vertices[i])).norm();
    EXPECT_NEAR(len, l.loop.length, 1e-9);
  }
}

TEST(Homology, RejectsABadRoot) {
  const auto m = build(core::shapes::icosphere(1.0, 1));
  try {
    topology::computeHomology(m, 1000);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "homology: root vertex 1000 out of range");
  }
}

TEST(Homology, ALoopSearchFedRootByRootSkipsCoveredRootsAndStopsAtItsBudget) {
  const auto m = build(core::shapes::genus2(36));
  const auto b = topology::computeHomology(m, lowestVertex(m));
  topology::LoopSearchOptions o = sixClassesTwoLoops();
  o.max_roots = 2;
  o.cover_radius = 0.05 * m.bbox().diagonal();
  // Two vertices far apart (the lowest and the highest in x), and the first's neighbour.
  int lo = 0, hi = 0;
  for (int v = 0; v < m.numVertices(); ++v) {
    if (m.position(v).x() < m.position(lo).x()) lo = v;
    if (m.position(v).x() > m.position(hi).x()) hi = v;
  }
  const int near = m.head(m.vertexHalfedge(lo));
  ASSERT_LT((m.position(near) - m.position(lo)).norm(), o.cover_radius);
  topology::LinkedLoopSearch search(m, b, o);
  EXPECT_FALSE(search.addRoot(-1));
  EXPECT_FALSE(search.addRoot(m.numVertices()));
  EXPECT_TRUE(search.addRoot(lo));
  EXPECT_FALSE(search.addRoot(near)) << "within cover_radius of the first root";
  EXPECT_FALSE(search.done());
  EXPECT_TRUE(search.addRoot(hi));
  const int third = m.numVertices() / 2;
  EXPECT_FALSE(search.addRoot(third)) << "past max_roots";
  EXPECT_TRUE(search.done());
  // The same roots through shortLinkedLoops give the same loops.
  o.roots = {-1, lo, near, hi, third};
  const auto whole = topology::shortLinkedLoops(m, b, o);
  const auto fed = search.result();
  ASSERT_EQ(fed.size(), whole.size());
  for (size_t i = 0; i < fed.size(); ++i) {
    EXPECT_EQ(fed[i].loop.vertices, whole[i].loop.vertices);
    EXPECT_EQ(fed[i].linking, whole[i].linking);
  }
  // Roots add loops the basis' own tree does not give (or shorter ones).
  o.roots.clear();
  const auto basis_only = topology::shortLinkedLoops(m, b, o);
  double shortest_fed = 1e300, shortest_basis = 1e300;
  for (const auto& l : fed) shortest_fed = std::min(shortest_fed, l.loop.length);
  for (const auto& l : basis_only) shortest_basis = std::min(shortest_basis, l.loop.length);
  EXPECT_LE(shortest_fed, shortest_basis);
}

TEST(Homology, IndependentVectorsIsTheGreedyChoice) {
  // In order: (1,0) kept, (2,0) its multiple, (0,1) kept, (1,1) their sum.
  EXPECT_EQ(topology::independentVectors({{1, 0}, {2, 0}, {0, 1}, {1, 1}}), (std::vector<int>{0, 2}));
  // (1,1,0), (1,-1,0): independent; (2,0,0) their sum; (0,0,3) new; `want` caps the count.
  const std::vector<std::vector<int>> v{{1, 1, 0}, {1, -1, 0}, {2, 0, 0}, {0, 0, 3}};
  EXPECT_EQ(topology::independentVectors(v), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(topology::independentVectors(v, 2), (std::vector<int>{0, 1}));
  EXPECT_TRUE(topology::independentVectors({{0, 0}}).empty()) << "the zero vector is never independent";
  EXPECT_TRUE(topology::independentVectors({}).empty());
  EXPECT_THROW(topology::independentVectors({{1, 0}, {1}}), std::invalid_argument);
}
