#include <gtest/gtest.h>

#include <malloc.h>

#include <thread>

#include "ropecage/core/plugin.hpp"
#include "ropecage/core/repair.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/reconstruct/reconstructor.hpp"
#include "ropecage/reconstruct/surface.hpp"
#include "ropecage/testing/errors.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

const auto message = ropecage::test::inputErrorMessage;

/// Exact oriented samples of a sphere of radius r at c.
reconstruct::OrientedPoints spherePoints(double r, const Vec3& c, int n) {
  const auto sphere = core::shapes::icosphere(r, 5, c);
  reconstruct::OrientedPoints in;
  in.points = reconstruct::sampleSurface(sphere, n, 3);
  for (const Vec3& p : in.points) in.normals.push_back((p - c).normalized());
  return in;
}


}  // namespace

TEST(BackendRegistry, LoadsOnlyThePluginOfTheBackEndAskedFor) {
  const std::string dir = core::inTreePluginDir();
  const auto pcl = reconstruct::reconstructors().create("pcl_poisson");
  for (const auto& p : core::loadedPlugins()) EXPECT_NE(p.path, dir + "/ropecage_open3d_poisson.so");
  EXPECT_EQ(pcl->name(), "pcl_poisson");
}

TEST(BackendRegistry, KnowsBothPoissonBackEndsAndRejectsOthersNamingTheirPlugins) {
  const std::string dir = core::inTreePluginDir();
  EXPECT_EQ(message([] { reconstruct::reconstructors().create("meshlab"); }),
            "reconstructor: unknown back-end 'meshlab' (known: open3d_poisson (from " + dir +
                "/ropecage_open3d_poisson.so), pcl_poisson (from " + dir + "/ropecage_pcl_poisson.so))");
  EXPECT_EQ(reconstruct::reconstructors().names(), (std::vector<std::string>{"open3d_poisson", "pcl_poisson"}));
}

TEST(BackendRegistry, EachBackEndValidatesItsOwnOptions) {
  EXPECT_EQ(message([] { reconstruct::makeReconstructor("pcl_poisson", YAML::Load("{dept: 8}")); }),
            "poisson: reconstructor 'pcl_poisson': unknown key 'dept' (known: depth, point_weight, samples_per_node, "
            "scale, threads)");
  EXPECT_EQ(message([] { reconstruct::makeReconstructor("open3d_poisson", YAML::Load("{samples_per_node: 2}")); }),
            "poisson: reconstructor 'open3d_poisson': unknown key 'samples_per_node' (known: depth, scale, threads)");
  EXPECT_EQ(message([] { reconstruct::makeReconstructor("open3d_poisson", YAML::Load("{depth: 0}"), ""); }),
            "reconstructor 'open3d_poisson': 'depth' must be in [1, 12] (got 0)");
  EXPECT_EQ(message([] { reconstruct::makeReconstructor("pcl_poisson", YAML::Load("{threads: 1000}"), ""); }),
            "reconstructor 'pcl_poisson': 'threads' must be in [1, 64] (got 1000)");
  EXPECT_EQ(message([] { reconstruct::makeReconstructor("pcl_poisson", YAML::Load("{scale: big}"), ""); }),
            "reconstructor 'pcl_poisson': 'scale' has the wrong type");
}

class Backend : public ::testing::TestWithParam<std::string> {};

TEST_P(Backend, ReconstructsASphereFromExactOrientedSamples) {
  const auto backend = reconstruct::reconstructors().create(GetParam());
  EXPECT_EQ(backend->name(), GetParam());
  const Vec3 c(0.1, -0.2, 0.3);
  const auto in = spherePoints(0.05, c, 6000);
  const auto out = backend->reconstruct(in);
  ASSERT_GT(out.mesh.triangles.size(), 1000u);
  if (backend->providesDensities())
    EXPECT_EQ(out.densities.size(), out.mesh.points.size());
  else
    EXPECT_TRUE(out.densities.empty());
  const auto truth = core::shapes::icosphere(0.05, 5, c);
  const double diag = core::boundingBox(truth.points).diagonal();
  EXPECT_LT(reconstruct::chamferDistance(out.mesh, truth, 5000), 0.002 * diag);
  core::RepairReport rep;
  const auto repaired = core::repairMesh(out.mesh, {}, &rep);
  EXPECT_TRUE(core::validate(repaired).ok());
  EXPECT_EQ(core::SurfaceMesh(repaired.points, repaired.triangles).genus(), 0);
}

TEST_P(Backend, RejectsUnusableInput) {
  const auto backend = reconstruct::reconstructors().create(GetParam());
  auto in = spherePoints(0.05, Vec3::Zero(), 100);
  in.normals.pop_back();
  EXPECT_EQ(message([&] { backend->reconstruct(in); }), GetParam() + ": 100 points but 99 normals");
  in = spherePoints(0.05, Vec3::Zero(), 5);
  EXPECT_EQ(message([&] { backend->reconstruct(in); }), GetParam() + ": too few points (5, need at least 10)");
  in = spherePoints(0.05, Vec3::Zero(), 100);
  in.normals[7] = Vec3::Zero();
  EXPECT_EQ(message([&] { backend->reconstruct(in); }),
            GetParam() + ": point 7 has a non-finite position or a zero normal");
}

TEST_P(Backend, IsDeterministicAndSafeFromSeveralThreads) {
  const auto backend = reconstruct::reconstructors().create(GetParam(), YAML::Load("{depth: 6}"));
  const auto a = spherePoints(0.05, Vec3::Zero(), 3000), b = spherePoints(0.04, Vec3(0.1, 0, 0), 3000);
  const auto ra = backend->reconstruct(a), rb = backend->reconstruct(b);
  reconstruct::SurfaceResult ta, tb;
  std::thread t1([&] { ta = backend->reconstruct(a); });
  std::thread t2([&] { tb = backend->reconstruct(b); });
  t1.join();
  t2.join();
  EXPECT_EQ(ta.mesh.triangles, ra.mesh.triangles);
  EXPECT_EQ(ta.mesh.points, ra.mesh.points);
  EXPECT_EQ(tb.mesh.triangles, rb.mesh.triangles);
  EXPECT_EQ(tb.mesh.points, rb.mesh.points);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, Backend, ::testing::Values("pcl_poisson", "open3d_poisson"),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// PCL 1.13's Poisson lost a B-spline dot table on every call
// (BSplineData::clearDotTables frees the DV and DD tables only together with
// VV; fixed upstream in PCL 1.14, PointCloudLibrary/pcl#5832): 260 KB a frame
// at depth 7, about 0.9 GB an hour for a stage at 1 frame/s. The plugin
// replaces the leaking call; repeated reconstructions must not grow the heap.
// (Under ASan mallinfo2 does not see the heap; LeakSanitizer checks it there.)
TEST(PclPoisson, RepeatedReconstructionsDoNotGrowTheHeap) {
  const auto pcl = reconstruct::makeReconstructor("pcl_poisson", YAML::Load("{depth: 7}"));
  const auto in = spherePoints(0.05, Vec3::Zero(), 3000);
  pcl->reconstruct(in);  // warm-up: PCL's and our one-time allocations
  pcl->reconstruct(in);
  const std::size_t before = mallinfo2().uordblks;
  for (int k = 0; k < 3; ++k) pcl->reconstruct(in);
  const std::size_t after = mallinfo2().uordblks;
  // The leak was (2^(depth+1) − 1)² floats per call: 3 × 260 100 bytes here.
  EXPECT_LT(after, before + 64 * 1024) << "heap in use grew by " << (after - before) << " bytes over 3 calls";
}
