#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/cloud/simulate.hpp"
#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"

using namespace ropecage;
using core::Vec3;

namespace {
cloud::PinholeIntrinsics smallCamera() {
  cloud::PinholeIntrinsics K;
  K.width = 160;
  K.height = 120;
  K.fx = K.fy = 150;
  K.cx = 79.5;
  K.cy = 59.5;
  return K;
}
}  // namespace

TEST(CloudSimulate, LookAtPutsTheTargetOnTheOpticalAxisWithImageDownBeingWorldDown) {
  const Vec3 eye(1, 2, 3), target(0.2, -0.1, 0.5);
  const auto pose = cloud::lookAt(eye, target);
  EXPECT_LT((pose.translation() - eye).norm(), 1e-12);
  const Vec3 in_sensor = pose.inverse() * target;
  EXPECT_NEAR(in_sensor.x(), 0, 1e-12);
  EXPECT_NEAR(in_sensor.y(), 0, 1e-12);
  EXPECT_NEAR(in_sensor.z(), (target - eye).norm(), 1e-12);
  EXPECT_LT(pose.linear().col(1).dot(Vec3::UnitZ()), 0);  // sensor +y points down
  EXPECT_NEAR(pose.linear().determinant(), 1.0, 1e-12);
}

TEST(CloudSimulate, DepthOfAFacingPlaneIsItsDistance) {
  const auto K = smallCamera();
  const auto table = cloud::tableTop(Vec3(0, 0, 0), 2.0, 2);
  const auto pose = cloud::lookAt(Vec3(0, 0, 0.8), Vec3(0, 0, 0), Vec3::UnitY());
  const auto depth = cloud::renderDepth(table, K, pose);
  ASSERT_EQ(depth.size(), static_cast<std::size_t>(K.width * K.height));
  for (double d : depth) EXPECT_NEAR(d, 0.8, 1e-9);
}

TEST(CloudSimulate, OnlyTheSideFacingTheSensorIsSeen) {
  const Vec3 c(0, 0, 0.05), eye(0.7, 0.1, 0.3);
  const auto sphere = core::shapes::icosphere(0.05, 4, c);
  cloud::DepthNoise off;
  off.enabled = false;
  const auto view = cloud::simulateView(sphere, smallCamera(), cloud::lookAt(eye, c), off);
  EXPECT_EQ(view.width, 160);
  EXPECT_EQ(view.height, 120);
  EXPECT_EQ(view.points.size(), 160u * 120u);
  const int n = view.finitePoints();
  EXPECT_GT(n, 200);
  EXPECT_LT(n, 160 * 120);  // background pixels are NaN
  for (const Vec3& p : view.points) {
    if (!p.allFinite()) continue;
    EXPECT_NEAR((p - c).norm(), 0.05, 1e-4);
    EXPECT_GT((p - c).normalized().dot((eye - p).normalized()), -1e-3) << "a point on the far side was returned";
  }
}

TEST(CloudSimulate, AxialNoiseFollowsTheKinectModel) {
  const auto table = cloud::tableTop(Vec3(0, 0, 0), 2.0, 2);
  const auto pose = cloud::lookAt(Vec3(0, 0, 0.8), Vec3(0, 0, 0), Vec3::UnitY());
  cloud::DepthNoise noise;
  noise.seed = 7;
  const auto view = cloud::simulateView(table, smallCamera(), pose, noise);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const Vec3& p : view.points) {
    const double z = (pose.inverse() * p).z();
    sum += z;
    sum2 += z * z;
    ++n;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.8, 1e-4);
  const double expected = 0.0012 + 0.0019 * (0.8 - 0.4) * (0.8 - 0.4);
  EXPECT_NEAR(sd, expected, 0.05 * expected);
  // Same seed, same noise.
  const auto again = cloud::simulateView(table, smallCamera(), pose, noise);
  EXPECT_EQ(again.points, view.points);
}

TEST(CloudSimulate, TabletopObjectsAreClosedWithTheirGenus) {
  const std::vector<std::pair<std::string, int>> objects{{"sphere", 0}, {"bottle", 0}, {"mug", 1}};
  for (const auto& [name, genus] : objects) {
    const auto soup = cloud::tabletopObject(name);
    const auto report = core::validate(soup);
    EXPECT_TRUE(report.ok()) << name << ": " << report.summary();
    const core::SurfaceMesh mesh(soup.points, soup.triangles);
    EXPECT_EQ(mesh.countComponents(), 1) << name;
    EXPECT_EQ(mesh.genus(), genus) << name;
    EXPECT_GT(mesh.signedVolume(), 0) << name;
    EXPECT_NEAR(mesh.bbox().min.z(), 0.0, 1e-3) << name << " stands on z = 0";
  }
  EXPECT_THROW(cloud::tabletopObject("teapot"), std::invalid_argument);
}

TEST(CloudSimulate, TabletopViewsSeeObjectAndTable) {
  cloud::TabletopViews setup;
  setup.intrinsics = smallCamera();
  const auto views = cloud::simulateTabletop(cloud::tabletopObject("sphere"), setup);
  ASSERT_EQ(views.size(), 3u);
  for (const auto& v : views) {
    int table = 0, object = 0;
    for (const Vec3& p : v.points) {
      if (!p.allFinite()) continue;
      (std::abs(p.z()) < 0.006 ? table : object) += 1;
    }
    EXPECT_GT(table, 1000) << v.name;
    EXPECT_GT(object, 300) << v.name;
    EXPECT_NEAR((v.sensorOrigin() - Vec3(0, 0, 0.05)).norm(), 0.6, 1e-9);
  }
}
