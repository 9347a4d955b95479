#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/linking.hpp"
#include "ropecage/rings/planner.hpp"
#include "ropecage/topology/field.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }
core::SurfaceMesh dataset(const std::string& name) {
  return build(core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/" + name + ".off").soup);
}

/// Every ring and alternate, in output order.
std::vector<const rings::PlannedRing*> allRings(const rings::PlanResult& r) {
  std::vector<const rings::PlannedRing*> out;
  for (const auto& ring : r.rings) {
    out.push_back(&ring);
    for (const auto& a : ring.alternates) out.push_back(&a);
  }
  return out;
}

/// Every ring: a closed geodesic by the certificate, and every point on the surface.
void expectValidRings(const core::SurfaceMesh& m, const rings::PlanResult& r, const std::string& what) {
  for (const auto* ring : allRings(r)) {
    EXPECT_TRUE(ring->converged) << what;
    EXPECT_TRUE(ring->certificate.faces_ok) << what;
    EXPECT_LT(ring->certificate.residual(), 1e-6) << what << " ring of length " << ring->length;
    ASSERT_EQ(ring->normals.size(), ring->points.size());
    for (size_t i = 0; i < ring->points.size(); ++i) {
      const auto& p = ring->points[i];
      if (p.onVertex()) {
        EXPECT_EQ(p.position, m.position(p.vertex));
      } else {
        ASSERT_GE(rings::findHalfedge(m, p.a, p.b), 0) << what << ": point not on an edge";
        EXPECT_GE(p.t, 0.0);
        EXPECT_LE(p.t, 1.0);
        EXPECT_LT((p.position - ((1 - p.t) * m.position(p.a) + p.t * m.position(p.b))).norm(), 1e-12);
      }
      EXPECT_NEAR(ring->normals[i].norm(), 1.0, 1e-9);
    }
    EXPECT_NEAR(ring->length, rings::closedLength(ring->points), 1e-12);
  }
}

/// Rank of a set of integer vectors (exact elimination in long double on small entries).
int rankOf(std::vector<std::vector<int>> rows) {
  std::vector<std::vector<long double>> a;
  for (const auto& r : rows) a.emplace_back(r.begin(), r.end());
  int rank = 0;
  const size_t cols = a.empty() ? 0 : a[0].size();
  for (size_t c = 0; c < cols && rank < static_cast<int>(a.size()); ++c) {
    size_t p = rank;
    while (p < a.size() && std::abs(a[p][c]) < 1e-9) ++p;
    if (p == a.size()) continue;
    std::swap(a[p], a[rank]);
    for (size_t i = 0; i < a.size(); ++i) {
      if (static_cast<int>(i) == rank) continue;
      const long double f = a[i][c] / a[rank][c];
      for (size_t k = 0; k < cols; ++k) a[i][k] -= f * a[rank][k];
    }
    ++rank;
  }
  return rank;
}

std::vector<std::vector<int>> linkingVectors(const rings::PlanResult& r) {
  std::vector<std::vector<int>> v;
  for (const auto& ring : r.rings)
    if (ring.cage == rings::CageKind::Linked) v.push_back(ring.linking);
  return v;
}

/// The ring pushed outward along its normals (for the Gauss integral).
std::vector<Vec3> pushedOut(const rings::PlannedRing& ring, double eps) {
  std::vector<Vec3> p;
  for (size_t i = 0; i < ring.points.size(); ++i) p.push_back(ring.points[i].position - eps * ring.normals[i]);
  return p;
}

/// Independent checks of what each ring claims: linking numbers against the
/// Gauss integral with the solid's cycles, separating against the cut test.
void expectClaimsHold(const core::SurfaceMesh& m, const rings::PlanResult& r, const std::string& what) {
  const auto cycles = r.homology.solidCycles();
  const double eps = 1e-4 * m.bbox().diagonal() / std::sqrt(static_cast<double>(m.numFaces()));
  const rings::CagingAnalyzer cut(m, r.field.values);
  for (const auto* ring : allRings(r)) {
    ASSERT_EQ(ring->linking.size(), cycles.size()) << what;
    for (size_t k = 0; k < cycles.size(); ++k)
      EXPECT_NEAR(topology::gaussLinkingIntegral(pushedOut(*ring, eps), cycles[k]), ring->linking[k], 1e-3)
          << what << " ring of length " << ring->length << ", cycle " << k;
    EXPECT_EQ(ring->cage == rings::CageKind::Linked,
              std::any_of(ring->linking.begin(), ring->linking.end(), [](int x) { return x != 0; }));
    if (ring->caging.simple) {
      EXPECT_EQ(cut.analyze(ring->sleeve, ring->points).separating, ring->caging.separating)
          << what << " ring of length " << ring->length;
    }
    if (ring->cage == rings::CageKind::Waist) {
      EXPECT_TRUE(ring->caging.separating);
      EXPECT_GE(ring->caging.escape_margin, 0.01 * ring->length);
    }
    if (ring->cage == rings::CageKind::None) EXPECT_FALSE(ring->cage_reason.empty());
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
  for (const auto* ring : allRings(res)) {
    if (std::abs(ring->length - 2 * M_PI * r) < 0.01 * 2 * M_PI * r) {
      ++necks;
      EXPECT_TRUE(ring->caging.separating);
      EXPECT_EQ(ring->cage, rings::CageKind::Waist);
      // Sliding off either side means passing a flange rim of length ≈ 2πR.
      EXPECT_NEAR(ring->caging.escape_margin, 2 * M_PI * (R - r), 0.1 * 2 * M_PI * (R - r));
    }
  }
  EXPECT_EQ(necks, 1) << "the neck ring, once (merged)";
  EXPECT_EQ(res.rings.front().rank, 0);
}

// Expectation changed by issue 12: non-separating is not caged. The upright
// torus' non-separating rings are the meridians (linked, ≈ 2πr) and the
// longitudes (not linked: cage None).
TEST(Planner, UprightTorusMeridiansAreLinkedLongitudesAreNot) {
  const double R = 1.0, r = 0.3;
  const auto m = build(core::shapes::torus(R, r, 96, 32, Vec3::UnitX()));
  const auto res = rings::planRings(m, Vec3::UnitZ());
  expectValidRings(m, res, "torus");
  expectClaimsHold(m, res, "torus");
  int linked = 0;
  for (const auto* ring : allRings(res)) {
    if (ring->caging.separating) continue;
    EXPECT_TRUE(std::isinf(ring->caging.escape_margin));
    if (ring->cage == rings::CageKind::Linked) {
      ++linked;
      EXPECT_NEAR(ring->length, 2 * M_PI * r, 0.02 * 2 * M_PI * r);
    } else {
      EXPECT_EQ(ring->cage, rings::CageKind::None);
      EXPECT_GT(ring->length, 2 * M_PI * (R - r) * 0.98) << "a longitude";
    }
  }
  EXPECT_GE(linked, 1);
  ASSERT_FALSE(res.rings.empty());
  EXPECT_EQ(res.rings.front().cage, rings::CageKind::Linked) << "linked cages rank first";
  // One cage for all meridians: the others are its alternates.
  int heads = 0;
  for (const auto& ring : res.rings) heads += ring.cage == rings::CageKind::Linked;
  EXPECT_EQ(heads, 1);
}

TEST(Planner, Genus2GivesTwoIndependentLinkedRings) {
  const auto m = build(core::shapes::genus2(40));
  ASSERT_EQ(m.genus(), 2);
  for (const Vec3 up : std::vector<Vec3>{Vec3::UnitZ(), Vec3::UnitY()}) {
    const auto res = rings::planRings(m, up);
    expectValidRings(m, res, "genus2");
    expectClaimsHold(m, res, "genus2");
    EXPECT_GE(rankOf(linkingVectors(res)), 2);
    int nonsep = 0;
    for (const auto* ring : allRings(res)) nonsep += !ring->caging.separating;
    EXPECT_GE(nonsep, 2);
  }
}

TEST(Planner, PlateWithAHoleCagesTheBridgeNotTheHoleWall) {
  const double a = 1.0, t = 0.2, r = 0.4;
  const auto m = build(core::shapes::plateWithHole(a, t, r, 64, 6, 4));
  const auto res = rings::planRings(m, Vec3::UnitZ());
  expectValidRings(m, res, "plate");
  expectClaimsHold(m, res, "plate");
  ASSERT_FALSE(res.rings.empty());
  const auto& best = res.rings.front();
  EXPECT_EQ(best.cage, rings::CageKind::Linked);
  EXPECT_NEAR(best.length, 2 * (a - r + t), 1e-9) << "the loop through the hole around the narrowest bridge";
  // The hole's wall circle is there, but no cage.
  const double wall = 64 * 2 * r * std::sin(M_PI / 64);
  bool wall_found = false;
  for (const auto* ring : allRings(res)) {
    if (std::abs(ring->length - wall) > 1e-6) continue;
    wall_found = true;
    EXPECT_EQ(ring->cage, rings::CageKind::None);
    EXPECT_FALSE(ring->caging.separating);
    EXPECT_NE(ring->cage_reason.find("not linked"), std::string::npos) << ring->cage_reason;
    EXPECT_EQ(ring->rank, -1);
  }
  EXPECT_TRUE(wall_found);
}

TEST(Planner, VaseKeepsBothWaistsInOneCage) {
  const auto m = build(core::shapes::vase(96, 64));
  const auto res = rings::planRings(m, Vec3::UnitZ());
  expectValidRings(m, res, "vase");
  std::vector<const rings::PlannedRing*> waists;
  for (const auto* ring : allRings(res))
    if (ring->cage == rings::CageKind::Waist) waists.push_back(ring);
  ASSERT_EQ(waists.size(), 2u);
  ASSERT_EQ(res.rings.size(), 1u) << "one split of the surface: one cage";
  const auto& neck = res.rings.front();
  EXPECT_NEAR(neck.length, 2 * M_PI * 0.13, 0.01 * 2 * M_PI * 0.13);
  EXPECT_NEAR(neck.caging.escape_margin, 2 * M_PI * (0.24375 - 0.13), 0.1 * 2 * M_PI * (0.24375 - 0.13));
  ASSERT_EQ(neck.alternates.size(), 1u);
  EXPECT_NEAR(neck.alternates[0].length, 2 * M_PI * 0.155, 0.01 * 2 * M_PI * 0.155) << "the body's waist";
  EXPECT_GT(neck.alternates[0].length, neck.length);
  EXPECT_EQ(neck.alternates[0].rank, -1);
}

TEST(Planner, RealMeshesOfGenusGGiveGIndependentLinkedRings) {
  const std::vector<std::pair<std::string, int>> meshes{{"pipe", 1},  {"knot1", 1},    {"eight", 2},
                                                        {"joint", 2}, {"femur", 2},    {"elephant", 3},
                                                        {"helmet", 3}, {"anchor", 4}, {"couplingdown", 9}};
  for (const auto& [name, genus] : meshes) {
    const auto m = dataset(name);
    ASSERT_EQ(m.genus(), genus) << name;
    const auto res = rings::planRings(m, Vec3::UnitZ());
    EXPECT_TRUE(res.flood.eulerHolds()) << name;
    expectValidRings(m, res, name);
    expectClaimsHold(m, res, name);
    EXPECT_GE(rankOf(linkingVectors(res)), genus) << name;
    ASSERT_EQ(res.homology.genus, genus);
    EXPECT_EQ(res.homology.solidCycles().size(), static_cast<size_t>(genus));
  }
}

TEST(Planner, RanksPutLinkedCagesFirstThenWaistsByRelativeMargin) {
  for (const std::string name : {"elephant", "femur", "cactus"}) {
    const auto m = dataset(name);
    const auto res = rings::planRings(m, Vec3::UnitZ());
    int expected = 0;
    bool waists = false, none = false;
    double last_ratio = std::numeric_limits<double>::infinity(), last_linked = 0;
    for (const auto& ring : res.rings) {
      if (ring.cage == rings::CageKind::None) {
        none = true;
        EXPECT_EQ(ring.rank, -1);
        continue;
      }
      EXPECT_FALSE(none) << name << ": cages come before the rings that are none";
      EXPECT_EQ(ring.rank, expected++) << name;
      if (ring.cage == rings::CageKind::Linked) {
        EXPECT_FALSE(waists) << name << ": linked before waists";
        EXPECT_GE(ring.length, last_linked);
        last_linked = ring.length;
      } else {
        waists = true;
        const double ratio = ring.caging.escape_margin / ring.length;
        EXPECT_LE(ratio, last_ratio) << name;
        last_ratio = ratio;
      }
      for (const auto& alt : ring.alternates) {
        EXPECT_EQ(alt.cage, ring.cage);
        EXPECT_GE(alt.length, ring.length) << "the shortest of a cage is the ring";
        EXPECT_EQ(alt.rank, -1);
        EXPECT_TRUE(alt.alternates.empty());
      }
    }
  }
}

namespace {
/// The planner's shortest linked ring (ring or alternate) of each class, by
/// its linking numbers (sign made canonical).
std::map<std::vector<int>, double> shortestLinked(const rings::PlanResult& res) {
  std::map<std::vector<int>, double> shortest;
  for (const auto* ring : allRings(res))
    if (ring->cage == rings::CageKind::Linked) {
      const auto k = rings::canonicalSign(ring->linking);
      if (!shortest.count(k) || ring->length < shortest[k]) shortest[k] = ring->length;
    }
  return shortest;
}

/// Greedy basis of classes given the shortest length of each: classes by
/// length, each kept when it is independent of those kept (length, class).
std::vector<std::pair<double, std::vector<int>>> greedyBasis(const std::map<std::vector<int>, double>& shortest) {
  std::vector<std::pair<double, std::vector<int>>> byLength, basis;
  for (const auto& [k, len] : shortest) byLength.push_back({len, k});
  std::sort(byLength.begin(), byLength.end());
  std::vector<std::vector<int>> rows;
  for (const auto& entry : byLength) {
    rows.push_back(entry.second);
    if (rankOf(rows) == static_cast<int>(rows.size()))
      basis.push_back(entry);
    else
      rows.pop_back();
  }
  return basis;
}
}  // namespace

TEST(Planner, LinkedRingsAreTheShortestOfTheirClass) {
  // Independent of the planner's choice of starts: loops from the
  // shortest-path tree of every vertex (Erickson–Whittlesey), the shortest
  // few of every linked class stretched; the greedy basis of those classes
  // must be in the output (as a ring or an alternate), within 0.1 %.
  for (const std::string name : {"eight", "helmet", "couplingdown"}) {
    const auto m = dataset(name);
    const auto res = rings::planRings(m, Vec3::UnitZ());
    auto planned = shortestLinked(res);
    topology::LoopSearchOptions o;
    o.max_classes = 1000;
    o.per_class = 3;
    o.max_linking = 1;
    for (int v = 0; v < m.numVertices(); ++v) o.roots.push_back(v);
    std::map<std::vector<int>, double> shortest;
    for (const auto& l : topology::shortLinkedLoops(m, res.homology, o)) {
      const auto s = rings::stretchRing(m, rings::pushedSleeve(m, l.loop.vertices, true), m.bbox().diagonal());
      ASSERT_FALSE(s.collapsed);
      const auto k = rings::canonicalSign(rings::classifyRing(m, res.homology, s.sleeve).linking);
      ASSERT_EQ(k, l.linking) << "stretching keeps the class";
      if (!shortest.count(k) || s.length < shortest[k]) shortest[k] = s.length;
    }
    const auto basis = greedyBasis(shortest);
    ASSERT_EQ(static_cast<int>(basis.size()), m.genus()) << name;
    for (const auto& [len, k] : basis) {
      ASSERT_TRUE(planned.count(k)) << name << ": a class of the greedy basis is missing";
      EXPECT_LE(planned[k], shortest[k] * (1 + 1e-3)) << name;
    }
  }
}

namespace {
/// The greedy basis of the planner's linked rings (and alternates), as
/// lengths, shortest first.
std::vector<double> greedyBasisLengths(const rings::PlanResult& res) {
  std::vector<double> lengths;
  for (const auto& [len, k] : greedyBasis(shortestLinked(res))) lengths.push_back(len);
  return lengths;
}
}  // namespace

TEST(Planner, TreesFromNearEveryHandleFindTheShortBasisOfAGenus9Casting) {
  // The casting subdivided ×16 (59k faces) is the same surface, so its
  // shortest basis is the bundled mesh's: the one the test above checks
  // against loops from every vertex. With 8 loop trees (roots_per_genus 0)
  // the planner found no ring of one basis class (0.7596 m, a near-tie of
  // two it has) and spanned with a 1.118 m ring instead; with two trees per
  // handle (18) it finds them all.
  auto soup = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/couplingdown.off").soup;
  const auto coarse = greedyBasisLengths(rings::planRings(build(soup), Vec3::UnitZ()));
  ASSERT_EQ(coarse.size(), 9u);
  for (int i = 0; i < 2; ++i) soup = core::shapes::subdivideMidpoint(soup);
  const auto m = build(soup);
  ASSERT_EQ(m.genus(), 9);
  const auto fine = greedyBasisLengths(rings::planRings(m, Vec3::UnitZ()));
  ASSERT_EQ(fine.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(fine[i], coarse[i], 1e-3 * coarse[i]) << "basis ring " << i;
  rings::PlannerOptions few;
  few.homology.roots_per_genus = 0;
  const auto eight = greedyBasisLengths(rings::planRings(m, Vec3::UnitZ(), few));
  ASSERT_EQ(eight.size(), 9u);
  double longest_gap = 0;
  for (int i = 0; i < 9; ++i) longest_gap = std::max(longest_gap, eight[i] / coarse[i] - 1);
  EXPECT_GT(longest_gap, 0.1) << "8 trees miss a basis class (the option is what finds it)";
}

TEST(Planner, OneAndTwoThreadsGiveTheSameRings) {
  for (const std::string name : {"elephant", "couplingdown", "femur"}) {
    const auto m = dataset(name);
    rings::PlannerOptions o1, o2;
    o1.threads = 1;
    o2.threads = 2;
    const auto a = rings::planRings(m, Vec3::UnitZ(), o1);
    const auto b = rings::planRings(m, Vec3::UnitZ(), o2);
    EXPECT_EQ(a.threads, 1);
    EXPECT_EQ(b.threads, 2);
    const auto ra = allRings(a), rb = allRings(b);
    ASSERT_EQ(ra.size(), rb.size()) << name;
    for (size_t i = 0; i < ra.size(); ++i) {
      EXPECT_EQ(ra[i]->length, rb[i]->length) << name;
      EXPECT_EQ(ra[i]->rank, rb[i]->rank);
      EXPECT_EQ(ra[i]->linking, rb[i]->linking);
      EXPECT_EQ(ra[i]->sleeve.portals, rb[i]->sleeve.portals);
      ASSERT_EQ(ra[i]->points.size(), rb[i]->points.size());
      for (size_t k = 0; k < ra[i]->points.size(); ++k) EXPECT_EQ(ra[i]->points[k].position, rb[i]->points[k].position);
      const double ma = ra[i]->caging.escape_margin, mb = rb[i]->caging.escape_margin;
      EXPECT_TRUE(ma == mb || (std::isnan(ma) && std::isnan(mb)));
      EXPECT_EQ(ra[i]->merged_isovalues, rb[i]->merged_isovalues);
    }
    EXPECT_EQ(a.merged, b.merged);
    EXPECT_EQ(a.collapsed, b.collapsed);
    EXPECT_EQ(a.stopped_early, b.stopped_early);
  }
}

TEST(Planner, EarlyStopsKeepTheCages) {
  // Stopping rings early (entering a sweep of their branch, or coming near a
  // converged ring) saves work but must not change the cages found.
  for (const auto& soup : {core::shapes::spool(1.0, 0.4, 2.0, 64, 96), core::shapes::vase(96, 64),
                           core::shapes::torus(1.0, 0.3, 96, 32, Vec3::UnitX())}) {
    const auto m = build(soup);
    rings::PlannerOptions full;
    full.early_sweep = false;
    full.early_merge = false;
    const auto a = rings::planRings(m, Vec3::UnitZ());
    const auto b = rings::planRings(m, Vec3::UnitZ(), full);
    EXPECT_GT(a.stopped_early, 0);
    EXPECT_EQ(b.stopped_early, 0);
    ASSERT_EQ(a.rings.size(), b.rings.size());
    for (size_t i = 0; i < a.rings.size(); ++i) {
      EXPECT_EQ(a.rings[i].cage, b.rings[i].cage);
      EXPECT_NEAR(a.rings[i].length, b.rings[i].length, 1e-6 * b.rings[i].length);
    }
  }
}

TEST(Planner, OutputRingsAreStrictLocalMinima) {
  // The unstable rings: flat rims and caps (spool, femur) pass the
  // certificate but shrink when disturbed. None of them is output.
  for (const auto& [name, up] : std::vector<std::pair<std::string, Vec3>>{{"spool", Vec3::UnitX()},
                                                                          {"femur", Vec3::UnitZ()}}) {
    const auto m = dataset(name);
    const auto res = rings::planRings(m, up);
    EXPECT_GT(res.unstable + res.descended, 0) << name;
    for (const auto* ring : allRings(res)) {
      if (!ring->converged) continue;
      rings::StretchResult s;
      s.sleeve = ring->sleeve;
      s.points = ring->points;
      s.length = ring->length;
      s.converged = true;
      const auto st = rings::settleRing(m, s, m.bbox().diagonal(), {});
      EXPECT_FALSE(st.collapsed) << name << " ring of length " << ring->length;
      EXPECT_EQ(st.descents, 0) << name << " ring of length " << ring->length;
      EXPECT_TRUE(ring->stable);
    }
  }
}

TEST(Planner, RejectsBadOptions) {
  const auto m = build(core::shapes::icosphere(1.0, 1));
  auto expectError = [&](rings::PlannerOptions o, const std::string& message) {
    try {
      rings::planRings(m, Vec3::UnitZ(), o);
      FAIL() << message;
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
  };
  rings::PlannerOptions o;
  o.isovalues = 0;
  expectError(o, "rings.isovalues must be >= 1 (got 0)");
  o = {};
  o.threads = -1;
  expectError(o, "rings.threads must be between 0 and 256 (got -1)");
  o = {};
  o.caging.min_escape_margin = -0.1;
  expectError(o, "caging.min_escape_margin must be finite and >= 0");
  o = {};
  o.homology.max_linking = 0;
  expectError(o, "homology.max_linking must be between 1 and 1000");
  o = {};
  o.stability.length_tolerance = 2;
  expectError(o, "stability.length_tolerance must be in [0, 1)");
  o = {};
  o.homology.explore_rows = -1;
  expectError(o, "homology.explore_rows must be between 0 and 10000");
  o = {};
  o.homology.roots_per_genus = 101;
  expectError(o, "homology.roots_per_genus must be between 0 and 100");
}

namespace {
/// A field back-end that computes the Steiner field but streams its vertices
/// wrongly (or not at all): the planner must notice and flood the whole field.
class BadStream final : public topology::FieldSolver {
 public:
  explicit BadStream(int mode) : mode_(mode), steiner_(topology::makeFieldSolver(topology::FieldOptions{})) {}
  std::vector<double> distances(const core::SurfaceMesh& m, const std::vector<int>& s, int* nodes) const override {
    return steiner_->distances(m, s, nodes);
  }
  std::vector<double> distancesInOrder(const core::SurfaceMesh& m, const std::vector<int>& s, int* nodes,
                                       topology::VertexSink& sink) const override {
    const auto d = steiner_->distances(m, s, nodes);
    if (mode_ == 1)  // every vertex, but in index order, not by distance
      for (int v = 0; v < m.numVertices(); ++v) sink.settled(v, d[v]);
    if (mode_ == 2)  // the first vertex twice
      for (int v : {0, 0}) sink.settled(v, d[v]);
    return d;  // mode 0: tells nothing
  }

 private:
  int mode_;
  std::unique_ptr<topology::FieldSolver> steiner_;
};
}  // namespace

TEST(Planner, ASolverThatStreamsWronglyOrNotAtAllGivesTheSameRings) {
  const char* names[] = {"test_streams_nothing", "test_streams_unordered", "test_streams_a_repeat"};
  for (int mode = 0; mode < 3; ++mode)
    topology::fieldSolvers().add(names[mode], [mode](const YAML::Node&) { return std::make_unique<BadStream>(mode); });
  const auto m = dataset("knot1");
  rings::PlannerOptions base;
  base.threads = 2;
  const auto a = rings::planRings(m, Vec3::UnitZ(), base);
  for (const char* name : names) {
    rings::PlannerOptions o = base;
    o.field.method = name;
    const auto b = rings::planRings(m, Vec3::UnitZ(), o);
    ASSERT_EQ(a.flood.points.size(), b.flood.points.size()) << name;
    for (size_t i = 0; i < a.flood.points.size(); ++i) {
      EXPECT_EQ(a.flood.points[i].vertex, b.flood.points[i].vertex) << name;
      EXPECT_EQ(a.flood.points[i].face, b.flood.points[i].face) << name;
    }
    const auto ra = allRings(a), rb = allRings(b);
    ASSERT_EQ(ra.size(), rb.size()) << name;
    for (size_t i = 0; i < ra.size(); ++i) {
      EXPECT_EQ(ra[i]->length, rb[i]->length) << name;
      EXPECT_EQ(ra[i]->linking, rb[i]->linking) << name;
    }
  }
}
