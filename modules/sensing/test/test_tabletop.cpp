#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ropecage/core/shapes.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/pcd.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/tabletop.hpp"
#include "ropecage/testing/scenes.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

sensing::TabletopViews qvga() {
  sensing::TabletopViews s = test::qvgaSensors();
  s.table_half_size = 0.15;
  s.elevation_deg = 30;
  return s;
}

using test::speck;

const sensing::FilterStats* filter(const sensing::CloudResult& r, const std::string& step) {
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

TEST(Tabletop, FindsTheTableAsSupportPlaneAndTheObjectOnIt) {
  const auto views = sensing::simulateTabletop(core::shapes::testObject("sphere"), qvga());
  const auto r = sensing::processViews(views);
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

TEST(Tabletop, CropBoxAndDeterminism) {
  const auto views = sensing::simulateTabletop(core::shapes::testObject("bottle"), qvga());
  sensing::CloudOptions o;
  o.crop.enabled = true;
  o.crop.min = Vec3(-0.1, -0.1, -0.05);
  o.crop.max = Vec3(0.1, 0.1, 0.3);
  const auto a = sensing::processViews(views, o);
  ASSERT_TRUE(a.ok) << a.status;
  const auto* crop = filter(a, "crop");
  ASSERT_NE(crop, nullptr);
  EXPECT_LT(crop->out, crop->in);
  const auto b = sensing::processViews(views, o);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(Tabletop, TwoObjectsLargestPicksTheBiggerAndIndexOrCentreTheOther) {
  const auto big = core::shapes::icosphere(0.05, 4, Vec3(0, 0, 0.05));
  const auto small = core::shapes::icosphere(0.025, 3, Vec3(0.13, 0, 0.025));
  auto setup = qvga();
  const auto views = sensing::simulateTabletop(core::shapes::concatenate({big, small}), setup);
  sensing::CloudOptions o;  // target: largest
  const auto r = sensing::processViews(views, o);
  ASSERT_TRUE(r.ok) << r.status;
  ASSERT_EQ(r.cluster_sizes.size(), 2u);
  EXPECT_GT(r.cluster_sizes[0], r.cluster_sizes[1]);
  EXPECT_EQ(r.chosen_cluster, 0);
  EXPECT_LT((centroid(r.points) - Vec3(0, 0, 0.05)).norm(), 0.03);
  o.target = "index";
  o.target_index = 1;
  const auto r1 = sensing::processViews(views, o);
  ASSERT_TRUE(r1.ok) << r1.status;
  EXPECT_EQ(r1.chosen_cluster, 1);
  EXPECT_LT((centroid(r1.points) - Vec3(0.13, 0, 0.025)).norm(), 0.015);
  o.target_index = 2;
  EXPECT_EQ(sensing::processViews(views, o).status, "target index 2 out of range: 2 clusters");
  // One sensor looking straight at the small sphere.
  const sensing::DepthSimulator sim(core::shapes::concatenate({big, small}), {true, 0.2});
  sensing::DepthSimulator::RenderOptions ro;
  ro.intrinsics = setup.intrinsics;
  std::vector<sensing::View> one{sensing::backProject(
      sim.render(sensing::lookAt(Vec3(0.13, -0.5, 0.3), Vec3(0.13, 0, 0.025)), ro, 1, 0, 0))};
  o.target = "nearest_to_view_centre";
  const auto rc = sensing::processViews(one, o);
  ASSERT_TRUE(rc.ok) << rc.status;
  EXPECT_LT((centroid(rc.points) - Vec3(0.13, 0, 0.025)).norm(), 0.02);
}

TEST(Tabletop, BadInputGivesTheDocumentedErrors) {
  sensing::CloudOptions o;
  EXPECT_EQ(sensing::processViews({}, o).status, "no points: the views hold 0 points");
  sensing::View empty;
  EXPECT_EQ(sensing::processViews({empty, empty}, o).status, "no points: the views hold 0 points");
  sensing::View nans;
  nans.width = 40;
  nans.height = 25;
  nans.points.assign(1000, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  const auto rn = sensing::processViews({nans}, o);
  EXPECT_FALSE(rn.ok);
  EXPECT_EQ(rn.status, "no valid points: all 1000 points are NaN or infinite");
  EXPECT_TRUE(rn.points.empty());
  sensing::View few;
  for (int i = 0; i < 50; ++i) few.points.emplace_back(0.001 * i, 0, 0.5);
  few.points.emplace_back(std::numeric_limits<double>::infinity(), 0, 0);
  EXPECT_EQ(sensing::processViews({few}, o).status, "too few points after finite: 50 left, min_points = 100");
}

TEST(Tabletop, OnlyATableIsNotAnObject) {
  auto setup = qvga();
  setup.noise = sensing::NoiseModel::none();
  const auto flat = sensing::simulateTabletop(speck(), setup);
  const auto r = sensing::processViews(flat);
  EXPECT_FALSE(r.ok);
  const auto* plane = filter(r, "plane");
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(r.status, "nothing above the support plane: all " + std::to_string(plane->in) + " points are on or below it");
  // With sensor noise a few points stick out above the band: they are no object either.
  setup.noise = sensing::NoiseModel{};
  const auto noisy = sensing::processViews(sensing::simulateTabletop(speck(), setup));
  EXPECT_FALSE(noisy.ok) << noisy.status << " clusters " << noisy.cluster_sizes.size() << " first " << (noisy.cluster_sizes.empty() ? 0 : noisy.cluster_sizes[0]);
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

TEST(Tabletop, WithoutAPlaneUpComesFromTheOptionsAndTheGroundFromTheObject) {
  const auto mug = sensing::readPcd(std::string(ROPECAGE_DATA_DIR) + "/clouds/coffee_mug_1_4_186.pcd");
  sensing::CloudOptions o;
  o.up = Vec3(0, 0, 2);
  const auto r = sensing::processViews({mug}, o);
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
  EXPECT_EQ(sensing::processViews({mug}, o).status,
            "ok; no support plane found (plane search disabled): up from options, ground at the object's lowest point");
}

TEST(Tabletop, InvalidOptionsAreRejected) {
  sensing::CloudOptions o;
  o.target = "biggest";
  try {
    sensing::processViews({}, o);
    FAIL() << "no exception";
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "cloud options: target.choice must be largest, nearest_to_view_centre or index (got 'biggest')");
  }
  o = {};
  o.up = Vec3::Zero();
  EXPECT_THROW(sensing::processViews({}, o), core::InputError);
  o = {};
  o.voxel_leaf = -1;
  EXPECT_THROW(sensing::validateOptions(o), core::InputError);
  o = {};
  o.plane.max_angle_deg = 0;
  EXPECT_THROW(sensing::validateOptions(o), core::InputError);
}
