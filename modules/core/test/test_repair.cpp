#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/core/repair.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/testing/meshes.hpp"

using namespace ropecage::core;

namespace {

using ropecage::test::openTube;

const std::string kMeshes = std::string(ROPECAGE_DATA_DIR) + "/meshes";

TriangleSoup load(const std::string& name) { return loadMesh(kMeshes + "/" + name).soup; }


double volume(const TriangleSoup& s) {
  double v = 0;
  for (const Tri& t : s.triangles) v += s.points[t[0]].dot(s.points[t[1]].cross(s.points[t[2]])) / 6;
  return v;
}

}  // namespace

TEST(Repair, MushroomHolesAreFilled) {
  const TriangleSoup in = load("mushroom.off");
  ASSERT_FALSE(validate(in).ok());
  RepairReport rep;
  const TriangleSoup out = repairMesh(in, RepairOptions{}, &rep);
  const ValidationReport r = validate(out);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_GE(rep.holes_filled, 1);
  EXPECT_GT(rep.faces_added, 0);
  EXPECT_GT(out.triangles.size(), in.triangles.size());
  EXPECT_FALSE(rep.log.empty());
  const SurfaceMesh m(out.points, out.triangles);
  EXPECT_GT(m.signedVolume(), 0);
}

TEST(Repair, CylinderDatasetBecomesAClosedGenusZeroSurface) {
  // cylinder.off is half a tube: one border loop (see test_validate).
  const TriangleSoup in = load("cylinder.off");
  ASSERT_EQ(validate(in).holes, 1);
  RepairReport rep;
  const TriangleSoup out = repairMesh(in, RepairOptions{}, &rep);
  const ValidationReport r = validate(out);
  ASSERT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(rep.holes_filled, 1) << rep.log;
  const SurfaceMesh m(out.points, out.triangles);
  EXPECT_EQ(m.countComponents(), 1);
  EXPECT_EQ(m.genus(), 0);
  EXPECT_GT(m.signedVolume(), 0);
}

TEST(Repair, OpenTubeGetsBothEndsFilled) {
  for (const bool fair : {true, false}) {
    SCOPED_TRACE(fair);
    const TriangleSoup in = openTube(16, 6);
    ASSERT_EQ(validate(in).holes, 2);
    RepairOptions opt;
    opt.fair_holes = fair;
    RepairReport rep;
    const TriangleSoup out = repairMesh(in, opt, &rep);
    ASSERT_TRUE(validate(out).ok()) << validate(out).summary();
    EXPECT_EQ(rep.holes_filled, 2) << rep.log;
    const SurfaceMesh m(out.points, out.triangles);
    EXPECT_EQ(m.genus(), 0);
    EXPECT_EQ(m.countComponents(), 1);
    EXPECT_EQ(static_cast<int>(out.triangles.size()), static_cast<int>(in.triangles.size()) + rep.faces_added);
    // The tube (radius 1, height 3) is now closed: its volume is near pi * 3.
    EXPECT_GT(m.signedVolume(), 2.5);
    EXPECT_LT(m.signedVolume(), 3.5 * M_PI);
  }
}

TEST(Repair, ClosedMeshKeepsGenusAndSize) {
  for (const char* name : {"pipe.off", "eight.off"}) {
    SCOPED_TRACE(name);
    const TriangleSoup in = load(name);
    const SurfaceMesh before(in.points, in.triangles);
    RepairReport rep;
    const TriangleSoup out = repairMesh(in, RepairOptions{}, &rep);
    EXPECT_TRUE(validate(out).ok());
    const SurfaceMesh after(out.points, out.triangles);
    EXPECT_EQ(after.genus(), before.genus());
    EXPECT_EQ(out.triangles.size(), in.triangles.size());
    EXPECT_EQ(out.points.size(), in.points.size());
    EXPECT_EQ(rep.holes_filled, 0);
    EXPECT_EQ(rep.degenerate_faces_removed, 0);
    EXPECT_NEAR(after.signedVolume(), std::abs(before.signedVolume()), 1e-9 * std::abs(before.signedVolume()));
  }
  EXPECT_EQ(SurfaceMesh(load("pipe.off").points, load("pipe.off").triangles).genus(), 1);
  EXPECT_EQ(SurfaceMesh(load("eight.off").points, load("eight.off").triangles).genus(), 2);
}

TEST(Repair, InvertedAndPartlyFlippedMeshIsReoriented) {
  TriangleSoup in = load("sphere.off");
  for (Tri& t : in.triangles) std::swap(t[1], t[2]);
  std::swap(in.triangles[5][1], in.triangles[5][2]);  // one face back the other way
  ASSERT_GT(validate(in).orientation_conflicts, 0);
  RepairReport rep;
  const TriangleSoup out = repairMesh(in, RepairOptions{}, &rep);
  EXPECT_TRUE(validate(out).ok());
  EXPECT_TRUE(rep.reoriented);
  EXPECT_GT(volume(out), 0);
  EXPECT_EQ(out.triangles.size(), in.triangles.size());
}

TEST(Repair, DuplicateDegenerateAndUnweldedInput) {
  TriangleSoup in = load("sphere.off");
  in.triangles.push_back(in.triangles[0]);          // duplicate
  in.triangles.push_back({3, 3, 4});                // repeated index
  // Unweld one face: give it its own copies of its corners.
  const Tri t = in.triangles[10];
  for (int k = 0; k < 3; ++k) {
    in.points.push_back(in.points[t[k]]);
    in.triangles[10][k] = static_cast<int>(in.points.size()) - 1;
  }
  RepairReport rep;
  const TriangleSoup out = repairMesh(in, RepairOptions{}, &rep);
  EXPECT_TRUE(validate(out).ok()) << validate(out).summary();
  EXPECT_EQ(rep.duplicate_faces_removed, 1);
  EXPECT_GE(rep.degenerate_faces_removed, 1);
  EXPECT_EQ(out.triangles.size(), 320u);
  EXPECT_EQ(out.points.size(), 162u);
}

TEST(Repair, KeepLargestComponent) {
  TriangleSoup in = load("sphere.off");
  const TriangleSoup small = load("pipe.off");
  const int off = static_cast<int>(in.points.size());
  for (const Vec3& p : small.points) in.points.push_back(p * 0.01 + Vec3(100, 0, 0));
  for (Tri t : small.triangles) {
    for (int& v : t) v += off;
    in.triangles.push_back(t);
  }
  RepairOptions opt;
  opt.keep_largest_component_only = true;
  RepairReport rep;
  const TriangleSoup out = repairMesh(in, opt, &rep);
  EXPECT_EQ(rep.components_removed, 1);
  EXPECT_EQ(out.triangles.size(), 320u);
  EXPECT_EQ(validate(out).components, 1);
}

TEST(Repair, FailsWithSummaryWhenHolesMayNotBeFilled) {
  const TriangleSoup in = load("cylinder.off");
  RepairOptions opt;
  opt.fill_holes = false;
  RepairReport rep;
  try {
    repairMesh(in, opt, &rep);
    FAIL() << "open result accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("repair could not fix: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("136 border edges in 1 hole"), std::string::npos) << msg;
  }
  opt.fill_holes = true;
  opt.max_hole_edges = 3;
  EXPECT_THROW(repairMesh(in, opt, &rep), InputError);
  EXPECT_EQ(rep.holes_filled, 0);
}
