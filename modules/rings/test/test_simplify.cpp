#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/rings/planner.hpp"
#include "ropecage/rings/simplify.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }
core::SurfaceMesh subdivided(const std::string& name, int times) {
  auto s = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/" + name + ".off").soup;
  for (int i = 0; i < times; ++i) s = core::shapes::subdivideMidpoint(s);
  return build(s);
}
}  // namespace

TEST(Simplify, KeepsTheTopologyAndConnectedRegions) {
  for (const auto& soup : {core::shapes::genus2(48), core::shapes::pretzel(3, 56)}) {
    const auto fine = build(soup);
    rings::SimplifyOptions o;
    o.target_faces = fine.numFaces() / 10;
    const auto s = rings::simplifyMesh(fine, o);
    EXPECT_TRUE(s.reached_target);
    EXPECT_LE(s.mesh.numFaces(), o.target_faces);
    EXPECT_EQ(s.mesh.genus(), fine.genus());
    EXPECT_EQ(s.mesh.countComponents(), 1);
    EXPECT_GT(s.mesh.signedVolume(), 0.8 * fine.signedVolume()) << "the shape, roughly";
    ASSERT_EQ(static_cast<int>(s.fine_of.size()), s.mesh.numVertices());
    for (int c = 0; c < s.mesh.numVertices(); ++c) {
      EXPECT_EQ(s.coarse_of[s.fine_of[c]], c);
      EXPECT_EQ(s.mesh.position(c), fine.position(s.fine_of[c]));
    }
    // Every region is connected through fine edges inside it.
    std::vector<int> seen(fine.numVertices(), 0), stack;
    int reached = 0;
    for (int c = 0; c < s.mesh.numVertices(); ++c) {
      stack.assign(1, s.fine_of[c]);
      seen[s.fine_of[c]] = 1;
      while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        ++reached;
        const int h0 = fine.vertexHalfedge(v);
        int h = h0;
        do {
          const int w = fine.head(h);
          if (!seen[w] && s.coarse_of[w] == c) {
            seen[w] = 1;
            stack.push_back(w);
          }
          h = fine.rotateCCW(h);
        } while (h != h0);
      }
    }
    EXPECT_EQ(reached, fine.numVertices());
  }
}

TEST(Simplify, LiftedRingsKeepTheirClass) {
  // Every linked ring of the coarse torus, lifted to the fine torus, is
  // linked there too (with the fine mesh's own basis), and stretches to a meridian.
  const double R = 1.0, r = 0.3;
  const auto fine = build(core::shapes::torus(R, r, 192, 64, Vec3::UnitX()));
  rings::SimplifyOptions o;
  o.target_faces = fine.numFaces() / 12;
  const auto s = rings::simplifyMesh(fine, o);
  const auto coarse_plan = rings::planRings(s.mesh, Vec3::UnitZ());
  const auto fine_basis = topology::computeHomology(fine, 0);
  int tried = 0;
  for (const auto& ring : coarse_plan.rings) {
    if (ring.cage != rings::CageKind::Linked) continue;
    const auto walk = rings::liftWalk(fine, s, rings::leftChain(s.mesh, ring.sleeve));
    ASSERT_FALSE(walk.empty());
    const auto sleeve = rings::pushedSleeve(fine, walk, true);
    ASSERT_TRUE(rings::isValidSleeve(fine, sleeve));
    EXPECT_TRUE(rings::classifyRing(fine, fine_basis, sleeve).linked());
    const auto st = rings::stretchRing(fine, sleeve, fine.bbox().diagonal());
    EXPECT_NEAR(st.length, 2 * M_PI * r, 0.01 * 2 * M_PI * r);
    ++tried;
  }
  EXPECT_GE(tried, 1);
}

TEST(Planner, TheCoarsePathFindsTheSameCages) {
  // elephant ×16 (88 928 faces): planned directly, and through a 12k-face simplification.
  const auto m = subdivided("elephant", 2);
  rings::PlannerOptions direct, coarse;
  direct.coarse.above_faces = 0;
  coarse.coarse.above_faces = 50000;
  coarse.coarse.faces = 12000;
  const auto a = rings::planRings(m, Vec3::UnitZ(), direct);
  const auto b = rings::planRings(m, Vec3::UnitZ(), coarse);
  EXPECT_EQ(a.coarse_faces, 0);
  EXPECT_GT(b.coarse_faces, 0);
  EXPECT_LE(b.coarse_faces, 12000);
  // The linked cages of a greedy basis (shortest first, each independent of
  // the shorter ones): the same classes on both paths, each within 0.1 % of
  // the direct path's length; every ring certified on the fine mesh. (The
  // coarse path can end a class on a neighbouring local minimum, measured
  // 0.17 % longer here without the displacement search of
  // homology.explore_rows: checked below.)
  auto linked = [](const rings::PlanResult& r) {
    std::map<std::vector<int>, double> v;
    for (const auto& ring : r.rings) {
      EXPECT_LT(ring.certificate.residual(), 1e-6);
      if (ring.cage == rings::CageKind::Linked) v[rings::canonicalSign(ring.linking)] = ring.length;
    }
    return v;
  };
  const auto la = linked(a), lb = linked(b);
  std::vector<std::pair<double, std::vector<int>>> order;
  for (const auto& [k, len] : la) order.push_back({len, k});
  std::sort(order.begin(), order.end());
  ASSERT_GE(order.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {  // genus 3: the three shortest are independent here
    const auto& k = order[i].second;
    ASSERT_TRUE(lb.count(k));
    EXPECT_LE(lb.at(k), order[i].first * (1 + 1e-3));
  }
  EXPECT_GE(b.explored, 1);
  // Without the search, that class's ring is the neighbouring local minimum.
  coarse.homology.explore_rows = 0;
  const auto c = rings::planRings(m, Vec3::UnitZ(), coarse);
  EXPECT_EQ(c.explored, 0);
  const auto lc = linked(c);
  double worst = 0;
  for (size_t i = 0; i < 3; ++i) worst = std::max(worst, lc.at(order[i].second) / order[i].first - 1);
  EXPECT_GT(worst, 1e-3);
  int wa = 0, wb = 0;
  for (const auto& ring : a.rings) wa += ring.cage == rings::CageKind::Waist;
  for (const auto& ring : b.rings) wb += ring.cage == rings::CageKind::Waist;
  EXPECT_NEAR(wa, wb, 2) << "waists: about the same";
}

TEST(Simplify, RejectsBadOptions) {
  const auto m = build(core::shapes::icosphere(1.0, 2));
  rings::SimplifyOptions o;
  o.target_faces = 2;
  EXPECT_THROW(rings::simplifyMesh(m, o), core::InputError);
}
