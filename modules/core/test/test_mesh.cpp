#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "ropecage/core/mesh.hpp"
#include "ropecage/testing/meshes.hpp"

using namespace ropecage::core;

namespace {

using ropecage::test::octahedron;
using ropecage::test::tetrahedron;



/// Unit cube [0,1]^3, vertex index x + 2y + 4z, two outward triangles per side.
TriangleSoup cube() {
  TriangleSoup s;
  for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  s.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return s;
}

SurfaceMesh make(const TriangleSoup& s) { return SurfaceMesh(s.points, s.triangles); }

void checkHalfedgeInvariants(const SurfaceMesh& m) {
  for (int h = 0; h < m.numHalfedges(); ++h) {
    const int t = m.twin(h);
    ASSERT_GE(t, 0);
    EXPECT_NE(t, h);
    EXPECT_EQ(m.twin(t), h);
    EXPECT_EQ(m.tail(t), m.head(h));
    EXPECT_EQ(m.head(t), m.tail(h));
    EXPECT_EQ(m.edge(h), m.edge(t));
    EXPECT_EQ(SurfaceMesh::next(SurfaceMesh::prev(h)), h);
    EXPECT_EQ(SurfaceMesh::faceOf(SurfaceMesh::next(h)), SurfaceMesh::faceOf(h));
    EXPECT_EQ(m.tail(SurfaceMesh::next(h)), m.head(h));
  }
  for (int e = 0; e < m.numEdges(); ++e) EXPECT_EQ(m.edge(m.edgeHalfedge(e)), e);
}

}  // namespace

TEST(SurfaceMesh, TetrahedronAdjacencyAndEuler) {
  const SurfaceMesh m = make(tetrahedron());
  EXPECT_EQ(m.numVertices(), 4);
  EXPECT_EQ(m.numFaces(), 4);
  EXPECT_EQ(m.numEdges(), 6);
  EXPECT_EQ(m.numHalfedges(), 12);
  checkHalfedgeInvariants(m);
  EXPECT_EQ(m.eulerCharacteristic(), 2);
  EXPECT_EQ(m.genus(), 0);
  EXPECT_EQ(m.countComponents(), 1);
  EXPECT_NEAR(m.signedVolume(), 1.0 / 6.0, 1e-15);
  for (int v = 0; v < 4; ++v) EXPECT_EQ(m.valence(v), 3);
}

TEST(SurfaceMesh, OctahedronRotateCCWCyclesAroundVertex) {
  const SurfaceMesh m = make(octahedron());
  EXPECT_EQ(m.numEdges(), 12);
  EXPECT_EQ(m.numVertices() - m.numEdges() + m.numFaces(), 2);
  EXPECT_EQ(m.genus(), 0);
  checkHalfedgeInvariants(m);
  EXPECT_GT(m.signedVolume(), 0);
  for (int v = 0; v < m.numVertices(); ++v) {
    EXPECT_EQ(m.valence(v), 4);
    const int h0 = m.vertexHalfedge(v);
    EXPECT_EQ(m.tail(h0), v);
    std::set<int> heads;
    int h = h0;
    int steps = 0;
    do {
      EXPECT_EQ(m.tail(h), v);
      heads.insert(m.head(h));
      h = m.rotateCCW(h);
      ++steps;
    } while (h != h0 && steps < 100);
    EXPECT_EQ(steps, 4);
    EXPECT_EQ(heads.size(), 4u);  // four distinct neighbours, each once
    EXPECT_EQ(heads.count(v ^ 1), 0u);  // the antipodal vertex is not a neighbour
  }
  // Counter-clockwise seen from outside: at +z, the turn from one neighbour
  // to the next has a positive component along +z.
  const int top = 4;
  const int h = m.vertexHalfedge(top);
  const Vec3 a = m.position(m.head(h)) - m.position(top);
  const Vec3 b = m.position(m.head(m.rotateCCW(h))) - m.position(top);
  EXPECT_GT(a.cross(b).z(), 0);
}

TEST(SurfaceMesh, CubeAngleSumsAndMeasures) {
  const SurfaceMesh m = make(cube());
  checkHalfedgeInvariants(m);
  EXPECT_EQ(m.numEdges(), 18);
  EXPECT_EQ(m.genus(), 0);
  for (int v = 0; v < 8; ++v) EXPECT_NEAR(m.angleSum(v), 1.5 * M_PI, 1e-12) << "vertex " << v;
  EXPECT_NEAR(m.signedVolume(), 1.0, 1e-12);
  double area = 0;
  for (int f = 0; f < m.numFaces(); ++f) area += m.faceArea(f);
  EXPECT_NEAR(area, 6.0, 1e-12);
  // Face 2 lies on z = 1 and points up.
  EXPECT_NEAR((m.faceNormal(2) - Vec3(0, 0, 1)).norm(), 0, 1e-12);
  const auto normals = m.vertexNormals();
  EXPECT_NEAR(normals[7].norm(), 1.0, 1e-12);
  EXPECT_GT(normals[7].dot(Vec3(1, 1, 1)), 0);
  const BoundingBox box = m.bbox();
  EXPECT_NEAR(box.diagonal(), std::sqrt(3.0), 1e-12);
}

TEST(SurfaceMesh, TwoOctahedraAreTwoComponents) {
  TriangleSoup a = octahedron(), b = octahedron(Vec3(5, 0, 0));
  for (Tri& t : b.triangles)
    for (int& v : t) v += 6;
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  a.triangles.insert(a.triangles.end(), b.triangles.begin(), b.triangles.end());
  const SurfaceMesh m = make(a);
  EXPECT_EQ(m.countComponents(), 2);
  EXPECT_EQ(m.eulerCharacteristic(), 4);
}

TEST(SurfaceMesh, ConstructorRejectsDefectsWithMessage) {
  TriangleSoup open = tetrahedron();
  open.triangles.pop_back();
  try {
    SurfaceMesh m(open.points, open.triangles);
    FAIL() << "open mesh accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a border edge: the mesh is not closed"), std::string::npos) << e.what();
  }
  TriangleSoup flipped = tetrahedron();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  try {
    SurfaceMesh m(flipped.points, flipped.triangles);
    FAIL() << "inconsistent orientation accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not consistently oriented"), std::string::npos) << e.what();
  }
  TriangleSoup bad = tetrahedron();
  bad.triangles[0][0] = 7;
  EXPECT_THROW(SurfaceMesh(bad.points, bad.triangles), InputError);
  EXPECT_THROW(SurfaceMesh({}, {}), InputError);
}
