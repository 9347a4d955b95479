#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ropecage/cloud/io.hpp"
#include "ropecage/cloud/process.hpp"
#include "ropecage/cloud/simulate.hpp"
#include "ropecage/core/shapes.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

cloud::TabletopViews qvga() {
  cloud::TabletopViews s;
  s.intrinsics.width = 320;
  s.intrinsics.height = 240;
  s.intrinsics.fx = s.intrinsics.fy = 262.5;
  s.intrinsics.cx = 159.5;
  s.intrinsics.cy = 119.5;
  s.table_half_size = 0.15;
  return s;
}

const cloud::FilterStats* filter(const cloud::CloudResult& r, const std::string& step) {
  for (const auto& f : r.filters)
    if (f.step == step) return &f;
  return nullptr;
}

Vec3 centroid(const std::vector<Vec3>& pts) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  return c / static_cast<double>(pts.size());
}

}  // namespace

TEST(CloudProcess, FindsTheTableAsSupportPlaneAndTheObjectOnIt) {
  const auto views = cloud::simulateTabletop(cloud::tabletopObject("sphere"), qvga());
  const auto r = cloud::processViews(views);
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_EQ(r.status, "ok");
  EXPECT_TRUE(r.plane_found);
  EXPECT_GT(r.up.dot(Vec3::UnitZ()), std::cos(0.5 * M_PI / 180)) << "up within 0.5°";
  EXPECT_NEAR(r.ground_height, 0.0, 0.001);
  EXPECT_GT(r.plane_inliers, 10000);
  ASSERT_EQ(r.cluster_sizes.size(), 1u);
  EXPECT_EQ(r.chosen_cluster, 0);
  ASSERT_EQ(r.points.size(), r.normals.size());
  ASSERT_EQ(r.points.size(), r.view_of_point.size());
  EXPECT_GT(r.points.size(), 2000u);
  // Every point is the sphere's, above the plane's band; normals point out of
  // the sphere and towards the sensor that saw the point.
  const Vec3 c(0, 0, 0.05);
  int outward = 0;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_GT(r.up.dot(r.points[i]) - r.ground_height, 0.005 - 1e-9);
    EXPECT_NEAR((r.points[i] - c).norm(), 0.05, 0.006);
    EXPECT_NEAR(r.normals[i].norm(), 1.0, 1e-9);
    EXPECT_GE(r.normals[i].dot(views[r.view_of_point[i]].sensorOrigin() - r.points[i]), 0.0);
    outward += r.normals[i].dot((r.points[i] - c).normalized()) > 0.8 ? 1 : 0;
  }
  EXPECT_GT(outward, 0.95 * r.points.size());
  // Every view contributed.
  for (int v = 0; v < 3; ++v) EXPECT_GT(std::count(r.view_of_point.begin(), r.view_of_point.end(), v), 500);
  EXPECT_GT(r.mean_spacing, 0.001);
  EXPECT_LT(r.mean_spacing, 0.004);
  // Points in and out of each filter chain up.
  const std::vector<std::string> steps{"finite", "voxel_grid", "outliers", "plane", "below_plane", "cluster", "normals"};
  ASSERT_EQ(r.filters.size(), steps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_EQ(r.filters[i].step, steps[i]);
    EXPECT_LE(r.filters[i].out, r.filters[i].in);
    if (i > 0) EXPECT_EQ(r.filters[i].in, r.filters[i - 1].out) << steps[i];
  }
  EXPECT_EQ(r.filters[0].in, 3 * 320 * 240);
  EXPECT_EQ(r.filters.back().out, static_cast<int>(r.points.size()));
  EXPECT_GE(r.timings.steps.size(), 5u);
}

TEST(CloudProcess, CropBoxAndDeterminism) {
  const auto views = cloud::simulateTabletop(cloud::tabletopObject("bottle"), qvga());
  cloud::CloudOptions o;
  o.crop.enabled = true;
  o.crop.min = Vec3(-0.1, -0.1, -0.05);
  o.crop.max = Vec3(0.1, 0.1, 0.3);
  const auto a = cloud::processViews(views, o);
  ASSERT_TRUE(a.ok) << a.status;
  const auto* crop = filter(a, "crop");
  ASSERT_NE(crop, nullptr);
  EXPECT_LT(crop->out, crop->in);
  const auto b = cloud::processViews(views, o);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(CloudProcess, TwoObjectsLargestPicksTheBiggerAndIndexOrCentreTheOther) {
  const auto big = core::shapes::icosphere(0.05, 4, Vec3(0, 0, 0.05));
  const auto small = core::shapes::icosphere(0.025, 3, Vec3(0.13, 0, 0.025));
  auto setup = qvga();
  const auto views = cloud::simulateTabletop(cloud::concat(big, small), setup);
  cloud::CloudOptions o;  // target: largest
  const auto r = cloud::processViews(views, o);
  ASSERT_TRUE(r.ok) << r.status;
  ASSERT_EQ(r.cluster_sizes.size(), 2u);
  EXPECT_GT(r.cluster_sizes[0], r.cluster_sizes[1]);
  EXPECT_EQ(r.chosen_cluster, 0);
  EXPECT_LT((centroid(r.points) - Vec3(0, 0, 0.05)).norm(), 0.03);
  o.target = "index";
  o.target_index = 1;
  const auto r1 = cloud::processViews(views, o);
  ASSERT_TRUE(r1.ok) << r1.status;
  EXPECT_EQ(r1.chosen_cluster, 1);
  EXPECT_LT((centroid(r1.points) - Vec3(0.13, 0, 0.025)).norm(), 0.015);
  o.target_index = 2;
  EXPECT_EQ(cloud::processViews(views, o).status, "target index 2 out of range: 2 clusters");
  // One sensor looking straight at the small sphere.
  std::vector<cloud::View> one{cloud::simulateView(
      cloud::concat(cloud::concat(big, small), cloud::tableTop(Vec3(0.05, 0, 0), 0.2, 8)), setup.intrinsics,
      cloud::lookAt(Vec3(0.13, -0.5, 0.3), Vec3(0.13, 0, 0.025)), cloud::DepthNoise{})};
  o.target = "nearest_to_view_centre";
  const auto rc = cloud::processViews(one, o);
  ASSERT_TRUE(rc.ok) << rc.status;
  EXPECT_LT((centroid(rc.points) - Vec3(0.13, 0, 0.025)).norm(), 0.02);
}

TEST(CloudProcess, BadInputGivesTheDocumentedErrors) {
  cloud::CloudOptions o;
  EXPECT_EQ(cloud::processViews({}, o).status, "no points: the views hold 0 points");
  cloud::View empty;
  EXPECT_EQ(cloud::processViews({empty, empty}, o).status, "no points: the views hold 0 points");
  cloud::View nans;
  nans.width = 40;
  nans.height = 25;
  nans.points.assign(1000, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  const auto rn = cloud::processViews({nans}, o);
  EXPECT_FALSE(rn.ok);
  EXPECT_EQ(rn.status, "no valid points: all 1000 points are NaN or infinite");
  EXPECT_TRUE(rn.points.empty());
  cloud::View few;
  for (int i = 0; i < 50; ++i) few.points.emplace_back(0.001 * i, 0, 0.5);
  few.points.emplace_back(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_EQ(cloud::processViews({few}, o).status, "too few points after finite: 50 left, min_points = 100");
}

TEST(CloudProcess, OnlyATableIsNotAnObject) {
  auto setup = qvga();
  setup.noise.enabled = false;
  const auto flat = cloud::simulateTabletop(cloud::tableTop(Vec3(0, 0, 0), 0.001, 1), setup);
  const auto r = cloud::processViews(flat);
  EXPECT_FALSE(r.ok);
  const auto* plane = filter(r, "plane");
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(r.status, "nothing above the support plane: all " + std::to_string(plane->in) + " points are on or below it");
  // With sensor noise a few points stick out above the band: they are no object either.
  setup.noise.enabled = true;
  const auto noisy = cloud::processViews(cloud::simulateTabletop(cloud::tableTop(Vec3(0, 0, 0), 0.001, 1), setup));
  EXPECT_FALSE(noisy.ok);
  const auto* below = filter(noisy, "below_plane");
  ASSERT_NE(below, nullptr);
  if (below->out == 0) {
    EXPECT_EQ(noisy.status,
              "nothing above the support plane: all " + std::to_string(filter(noisy, "plane")->in) + " points are on or below it");
  } else {
    EXPECT_EQ(noisy.status, "no object: no cluster of at least 100 points above the support plane (" +
                                std::to_string(below->out) + " points left)");
  }
}

TEST(CloudProcess, WithoutAPlaneUpComesFromTheOptionsAndTheGroundFromTheObject) {
  const auto mug = cloud::loadPcd(std::string(ROPECAGE_DATA_DIR) + "/clouds/coffee_mug_1_4_186.pcd");
  cloud::CloudOptions o;
  o.up = Vec3(0, 0, 2);
  const auto r = cloud::processViews({mug}, o);
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_FALSE(r.plane_found);
  EXPECT_EQ(r.status.rfind("ok; no support plane found (", 0), 0u) << r.status;
  const std::string tail = "): up from options, ground at the object's lowest point";
  EXPECT_EQ(r.status.substr(r.status.size() - tail.size()), tail);
  EXPECT_LT((r.up - Vec3::UnitZ()).norm(), 1e-12);
  double lo = std::numeric_limits<double>::infinity();
  for (const Vec3& p : r.points) lo = std::min(lo, p.z());
  EXPECT_DOUBLE_EQ(r.ground_height, lo);
  EXPECT_EQ(filter(r, "plane"), nullptr);
  // Normals face the sensor at the origin.
  for (std::size_t i = 0; i < r.points.size(); ++i) EXPECT_GE(r.normals[i].dot(-r.points[i]), 0.0);
  o.plane.enabled = false;
  EXPECT_EQ(cloud::processViews({mug}, o).status,
            "ok; no support plane found (plane search disabled): up from options, ground at the object's lowest point");
}

TEST(CloudProcess, InvalidOptionsAreRejected) {
  cloud::CloudOptions o;
  o.target = "biggest";
  try {
    cloud::processViews({}, o);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cloud options: target.choice must be largest, nearest_to_view_centre or index (got 'biggest')");
  }
  o = {};
  o.up = Vec3::Zero();
  EXPECT_THROW(cloud::processViews({}, o), core::InputError);
  o = {};
  o.voxel_leaf = -1;
  EXPECT_THROW(cloud::validateOptions(o), core::InputError);
  o = {};
  o.plane.max_angle_deg = 0;
  EXPECT_THROW(cloud::validateOptions(o), core::InputError);
}
