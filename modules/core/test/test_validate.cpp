#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/testing/meshes.hpp"

using namespace ropecage::core;

namespace {

using ropecage::test::octahedron;
using ropecage::test::tetrahedron;
using ropecage::test::openTube;

const std::string kMeshes = std::string(ROPECAGE_DATA_DIR) + "/meshes";




void append(TriangleSoup& a, const TriangleSoup& b) {
  const int off = static_cast<int>(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Tri t : b.triangles) {
    for (int& v : t) v += off;
    a.triangles.push_back(t);
  }
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(Validate, ClosedSphereIsOk) {
  const ValidationReport r = validate(loadMesh(kMeshes + "/sphere.off").soup);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.summary(), "closed orientable 2-manifold");
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.vertices, 162);
  EXPECT_EQ(r.faces, 320);
  EXPECT_EQ(r.border_edges, 0);
  EXPECT_EQ(r.holes, 0);
}

TEST(Validate, ClosedGenusMeshesAreOk) {
  for (const char* name : {"pipe.off", "eight.off"}) {
    const ValidationReport r = validate(loadMesh(kMeshes + "/" + name).soup);
    EXPECT_TRUE(r.ok()) << name << ": " << r.summary();
    EXPECT_EQ(r.components, 1) << name;
  }
}

TEST(Validate, MushroomHasHoles) {
  const ValidationReport r = validate(loadMesh(kMeshes + "/mushroom.off").soup);
  EXPECT_FALSE(r.ok());
  EXPECT_GT(r.border_edges, 0);
  EXPECT_GT(r.holes, 0);
  EXPECT_TRUE(contains(r.summary(), "border edges in")) << r.summary();
}

TEST(Validate, CylinderDatasetIsADiskWithOneHole) {
  // datasets/meshes/cylinder.off is half of a tube (a trough, x in [0, 3],
  // z >= 0): one border loop of 136 edges, Euler characteristic 1.
  const ValidationReport r = validate(loadMesh(kMeshes + "/cylinder.off").soup);
  EXPECT_EQ(r.holes, 1) << r.summary();
  EXPECT_EQ(r.border_edges, 136);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.non_manifold_vertices, 0);
  EXPECT_EQ(r.orientation_conflicts, 0);
  EXPECT_EQ(r.summary(), "136 border edges in 1 hole");
}

TEST(Validate, OpenTubeHasExactlyTwoHoles) {
  const TriangleSoup tube = openTube(12, 5);
  const ValidationReport r = validate(tube);
  EXPECT_EQ(r.holes, 2) << r.summary();
  EXPECT_EQ(r.border_edges, 24);
  EXPECT_EQ(r.summary(), "24 border edges in 2 holes");
  EXPECT_EQ(r.components, 1);
}

TEST(Validate, HolesTouchingAtAVertexAreCountedSeparately) {
  // Remove two octahedron faces that share only the +z vertex: two triangular
  // holes pinched at +z, which becomes a non-manifold vertex (two fans).
  TriangleSoup s = octahedron();
  std::vector<Tri> kept;
  for (const Tri& t : s.triangles) {
    std::array<int, 3> u = t;
    std::sort(u.begin(), u.end());
    if (u == std::array<int, 3>{0, 2, 4} || u == std::array<int, 3>{1, 3, 4}) continue;
    kept.push_back(t);
  }
  ASSERT_EQ(kept.size(), 6u);
  s.triangles = kept;
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.border_edges, 6);
  EXPECT_EQ(r.holes, 2);
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_EQ(r.summary(), "6 border edges in 2 holes; 1 non-manifold vertex");
}

TEST(Validate, SingleTriangleUsesSingularHole) {
  TriangleSoup s;
  s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  s.triangles = {{0, 1, 2}};
  EXPECT_EQ(validate(s).summary(), "3 border edges in 1 hole");
  s.points.emplace_back(7, 7, 7);
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.summary(), "3 border edges in 1 hole");  // unreferenced vertices are no defect
}

TEST(Validate, TwoTetrahedraSharingAVertex) {
  TriangleSoup s = tetrahedron(Vec3::Zero());
  TriangleSoup t = tetrahedron(Vec3::Zero());
  for (Vec3& p : t.points) p = -p;  // mirrored through the shared vertex (origin)
  const int off = 4;
  append(s, t);
  // Glue: replace the second tetrahedron's copy of the origin by vertex 0.
  for (int f = 4; f < 8; ++f)
    for (int& v : s.triangles[f])
      if (v == off) v = 0;
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.non_manifold_vertices, 1) << r.summary();
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.border_edges, 0);
  EXPECT_EQ(r.orientation_conflicts, 0);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.components, 2);  // connected through edges only
  EXPECT_EQ(r.summary(), "1 non-manifold vertex");
  EXPECT_FALSE(r.ok());
}

TEST(Validate, ThreeTrianglesOnOneEdge) {
  TriangleSoup s;
  s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0), Vec3(0.5, 0, 1)};
  s.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_EQ(r.border_edges, 6);
  EXPECT_TRUE(contains(r.summary(), "; 1 non-manifold edge")) << r.summary();
  EXPECT_EQ(r.components, 1);
}

TEST(Validate, FlippedFaceGivesOrientationConflicts) {
  TriangleSoup s = octahedron();
  std::swap(s.triangles[3][1], s.triangles[3][2]);
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.orientation_conflicts, 3);
  EXPECT_EQ(r.border_edges, 0);
  EXPECT_EQ(r.summary(), "3 edges with inconsistent orientation");
}

TEST(Validate, DegenerateAndDuplicateFaces) {
  TriangleSoup s = octahedron();
  s.triangles.push_back({0, 0, 2});                        // repeated index
  s.triangles.push_back({s.triangles[0][2], s.triangles[0][1], s.triangles[0][0]});  // duplicate (reversed)
  const ValidationReport r = validate(s);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_EQ(r.duplicate_faces, 1);
  EXPECT_EQ(r.non_manifold_edges, 0);  // the copies are left out of the edge analysis
  EXPECT_EQ(r.summary(), "1 degenerate face; 1 duplicate face");

  TriangleSoup flat;  // zero-area triangle with distinct indices
  flat.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)};
  flat.triangles = {{0, 1, 2}, {0, 1, 3}};
  const ValidationReport f = validate(flat);
  EXPECT_EQ(f.degenerate_faces, 1);
  EXPECT_TRUE(contains(f.summary(), "1 degenerate face")) << f.summary();

  TriangleSoup invalid = octahedron();
  invalid.triangles.push_back({0, 1, 99});
  const ValidationReport i = validate(invalid);
  EXPECT_EQ(i.invalid_faces, 1);
  EXPECT_FALSE(i.ok());

  const ValidationReport e = validate(TriangleSoup{});
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.summary(), "no faces");
}

TEST(Validate, TwoDisjointOctahedraAreTwoComponents) {
  TriangleSoup s = octahedron();
  append(s, octahedron(Vec3(5, 0, 0)));
  const ValidationReport r = validate(s);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.components, 2);
}

TEST(SplitComponents, LargestFirstWithIdMaps) {
  TriangleSoup s = tetrahedron(Vec3(10, 0, 0));
  append(s, octahedron(Vec3(5, 0, 0)));
  append(s, octahedron(Vec3(-5, 0, 0), 2));
  const auto comps = splitComponents(s);
  ASSERT_EQ(comps.size(), 3u);
  EXPECT_EQ(comps[0].soup.triangles.size(), 8u);
  EXPECT_EQ(comps[1].soup.triangles.size(), 8u);
  EXPECT_EQ(comps[2].soup.triangles.size(), 4u);
  EXPECT_EQ(comps[0].face_ids.front(), 4);  // the first octahedron (stable among equal sizes)
  EXPECT_EQ(comps[1].face_ids.front(), 12);
  for (const Component& c : comps) {
    EXPECT_TRUE(validate(c.soup).ok());
    ASSERT_EQ(c.vertex_ids.size(), c.soup.points.size());
    for (std::size_t v = 0; v < c.vertex_ids.size(); ++v) EXPECT_EQ(c.soup.points[v], s.points[c.vertex_ids[v]]);
    for (std::size_t f = 0; f < c.face_ids.size(); ++f)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(c.vertex_ids[c.soup.triangles[f][k]], s.triangles[c.face_ids[f]][k]);
  }
  EXPECT_EQ(comps[2].soup.points.size(), 4u);
}

TEST(OrientOutward, FlipsInvertedMeshOnce) {
  TriangleSoup s = octahedron();
  EXPECT_FALSE(orientOutward(s));
  for (Tri& t : s.triangles) std::swap(t[0], t[1]);
  const TriangleSoup inverted = s;
  EXPECT_TRUE(orientOutward(s));
  EXPECT_FALSE(orientOutward(s));
  double vol = 0;
  for (const Tri& t : s.triangles) vol += s.points[t[0]].dot(s.points[t[1]].cross(s.points[t[2]])) / 6;
  EXPECT_NEAR(vol, 4.0 / 3.0, 1e-12);
  EXPECT_NE(s.triangles, inverted.triangles);
}
