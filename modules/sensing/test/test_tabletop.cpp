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
  const std::vector<std::string> steps{"finite", "voxel_grid", "outliers", "plane", "below_plane", "workspace", "cluster", "normals"};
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
  o.up_given = true;  // the override that lets an object-only crop through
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
  // Without the override, a frame without a support plane is an error, not a blob.
  o.up_given = false;
  EXPECT_EQ(sensing::processViews({mug}, o).status, "no support plane: plane search disabled");
  o.plane.enabled = true;
  const auto none = sensing::processViews({mug}, o);
  EXPECT_FALSE(none.ok);
  EXPECT_EQ(none.status.rfind("no support plane: ", 0), 0u) << none.status;
  EXPECT_TRUE(none.objects.empty());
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

namespace {

const Vec3 kSensorPos(0, -0.6, 0.5);

/// A flat square of `n`×`n` points (spacing `step`) at z = 0, seen from a sensor at (0, -0.6, 0.5).
sensing::View sceneView(std::vector<Vec3> world) {
  sensing::View v;
  v.sensor_pose = sensing::lookAt(kSensorPos, Vec3(0, 0, 0));
  const Eigen::Isometry3d inv = v.sensor_pose.inverse();
  for (const Vec3& p : world) v.points.push_back(inv * p);
  v.width = static_cast<int>(v.points.size());
  v.height = 1;
  return v;
}

void addTable(std::vector<Vec3>& pts, double half, double step) {
  for (double x = -half; x <= half + 1e-9; x += step)
    for (double y = -half; y <= half + 1e-9; y += step) pts.emplace_back(x, y, 0);
}

const Vec3 kSensor = kSensorPos;

/// The faces of an upright box [c - h, c + h] that the sensor at kSensor sees, points `step` apart.
void addBox(std::vector<Vec3>& pts, const Vec3& c, const Vec3& h, double step) {
  auto seen = [&](const Vec3& n) { return n.dot(kSensor - (c + n.cwiseProduct(h))) > 0; };
  if (seen(Vec3::UnitZ()))
    for (double x = -h.x(); x <= h.x() + 1e-9; x += step)
      for (double y = -h.y(); y <= h.y() + 1e-9; y += step) pts.emplace_back(c.x() + x, c.y() + y, c.z() + h.z());
  for (double z = -h.z(); z <= h.z() + 1e-9; z += step) {
    for (double x = -h.x(); x <= h.x() + 1e-9; x += step) {
      if (seen(-Vec3::UnitY())) pts.emplace_back(c.x() + x, c.y() - h.y(), c.z() + z);
      if (seen(Vec3::UnitY())) pts.emplace_back(c.x() + x, c.y() + h.y(), c.z() + z);
    }
    for (double y = -h.y(); y <= h.y() + 1e-9; y += step) {
      if (seen(-Vec3::UnitX())) pts.emplace_back(c.x() - h.x(), c.y() + y, c.z() + z);
      if (seen(Vec3::UnitX())) pts.emplace_back(c.x() + h.x(), c.y() + y, c.z() + z);
    }
  }
}

sensing::CloudOptions sceneOptions() {
  sensing::CloudOptions o;
  o.outlier_mean_k = 0;  // exact synthetic points
  return o;
}

}  // namespace

// Issue 10: a real Kinect frame of several objects on a carpeted floor, in the camera frame (VIEWPOINT identity).
TEST(Scene, MilkSceneGivesEveryObjectOnTheFloorWithUpFromThePlane) {
  const auto v = sensing::readPcd(std::string(ROPECAGE_DATA_DIR) + "/clouds/milk_cartoon_all_small_clorox.pcd");
  ASSERT_EQ(v.width, 640);
  ASSERT_EQ(v.height, 480);
  const auto r = sensing::processViews({v}, sensing::CloudOptions{});
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_EQ(r.status, "ok");
  EXPECT_TRUE(r.plane_found);
  // Up faces the sensor (the camera at the origin is above the floor) and is roughly the image's "up" (−y).
  EXPECT_GT(r.plane.head<3>().dot(Vec3::Zero()) + r.plane[3], 0.3);
  EXPECT_GT(r.up.dot(-Vec3::UnitY()), 0.5) << r.up.transpose();
  int plausible = 0;
  for (const auto& o : r.objects) {
    const double diag = (o.bbox_max - o.bbox_min).norm();
    plausible += diag >= 0.10 && diag <= 0.45 ? 1 : 0;
    EXPECT_EQ(o.points.size(), o.normals.size());
    EXPECT_GT(o.mean_spacing, 0.0);
  }
  EXPECT_GE(plausible, 3) << r.objects.size() << " objects";
  EXPECT_GE(r.plane_candidates.size(), 1u);
}

TEST(Scene, SeveralObjectsOnATableAreAllKeptAndWallsDoNotWin) {
  std::vector<Vec3> pts;
  addTable(pts, 0.3, 0.004);
  // A wall behind the table, larger than the table, facing the sensor.
  for (double x = -0.5; x <= 0.5; x += 0.004)
    for (double z = -0.3; z <= 0.6; z += 0.004) pts.emplace_back(x, 0.35, z);
  addBox(pts, Vec3(-0.12, 0, 0.05), Vec3(0.03, 0.03, 0.05), 0.004);
  addBox(pts, Vec3(0.12, 0.05, 0.04), Vec3(0.04, 0.02, 0.04), 0.004);
  const auto r = sensing::processViews({sceneView(pts)}, sceneOptions());
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_NEAR(r.up.z(), 1.0, 1e-3);
  EXPECT_NEAR(r.ground_height, 0.0, 1e-3);
  ASSERT_EQ(r.objects.size(), 2u);
  for (const auto& o : r.objects) EXPECT_NEAR(o.bbox_min.z(), 0.008, 0.003);  // the first row clear of the plane's band
}

TEST(Scene, AFrameWithNoPlaneIsAnError) {
  std::vector<Vec3> pts;
  for (const Vec3& p : core::shapes::icosphere(0.1, 5, Vec3(0, 0, 0.1)).points) pts.push_back(p);
  const auto r = sensing::processViews({sceneView(pts)}, sceneOptions());
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status.rfind("no support plane: ", 0), 0u) << r.status;
  EXPECT_TRUE(r.objects.empty());
}

TEST(Scene, AFrameThatIsOnlyAPlaneIsAnError) {
  std::vector<Vec3> pts;
  addTable(pts, 0.3, 0.004);
  const auto r = sensing::processViews({sceneView(pts)}, sceneOptions());
  EXPECT_FALSE(r.ok);
  const auto* plane = filter(r, "plane");
  ASSERT_NE(plane, nullptr);
  EXPECT_EQ(plane->in, static_cast<int>(pts.size()));
  EXPECT_EQ(r.status, "nothing above the support plane: all " + std::to_string(pts.size()) + " points are on or below it");
}

TEST(Scene, NothingAboveTheFootprintIsAnEmptyWorkspace) {
  std::vector<Vec3> pts;
  addTable(pts, 0.3, 0.004);
  // A box beside the table (outside its footprint), above its height (on a shelf, in a hand).
  std::vector<Vec3> box;
  addBox(box, Vec3(0.5, 0, 0.1), Vec3(0.03, 0.03, 0.05), 0.004);
  pts.insert(pts.end(), box.begin(), box.end());
  const auto r = sensing::processViews({sceneView(pts)}, sceneOptions());
  EXPECT_FALSE(r.ok);
  const auto* below = filter(r, "below_plane");  // points above the plane (the box's, after the voxel grid)
  ASSERT_NE(below, nullptr);
  const int above = below->out;
  EXPECT_EQ(r.status, "empty workspace: no point above the support plane's footprint up to 60 cm (" +
                          std::to_string(above) + " points above the plane outside it)");
}

TEST(Scene, AClusterTooSmallIsNoObject) {
  std::vector<Vec3> pts;
  addTable(pts, 0.3, 0.004);
  std::vector<Vec3> box;  // 1.2 cm × 1.2 cm × 1.2 cm: a crumb, with enough points
  addBox(box, Vec3(0, 0, 0.006), Vec3(0.006, 0.006, 0.006), 0.001);
  pts.insert(pts.end(), box.begin(), box.end());
  auto o = sceneOptions();
  o.voxel_leaf = 0.001;
  o.cluster.tolerance = 0.003;
  const auto r = sensing::processViews({sceneView(pts)}, o);
  EXPECT_FALSE(r.ok);
  ASSERT_EQ(r.rejected.size(), 1u) << r.status;
  EXPECT_EQ(r.status, "no object: the largest cluster (" + std::to_string(r.rejected[0].points) +
                          " points) is too small: " + r.rejected[0].reason.substr(11));
  EXPECT_EQ(r.status.find("no object: the largest cluster ("), 0u);
  EXPECT_NE(r.status.find(" points) is too small: 1."), std::string::npos) << r.status;
  EXPECT_NE(r.status.find(" cm diagonal, min_extent 3 cm"), std::string::npos) << r.status;
}
