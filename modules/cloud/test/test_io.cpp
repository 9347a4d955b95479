#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "ropecage/cloud/io.hpp"
#include "ropecage/cloud/simulate.hpp"
#include "ropecage/core/shapes.hpp"

using namespace ropecage;
using core::InputError;
using core::Vec3;
namespace fs = std::filesystem;

namespace {

/// A fresh temporary directory per test.
class CloudIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ropecage_cloud_io_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  fs::path dir_;
};

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

Eigen::Isometry3d somePose() {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Vec3(0.5, -0.25, 1.0);
  return pose;
}

}  // namespace

TEST_F(CloudIo, PcdRoundTripKeepsPoseOrganizationAndNaNs) {
  cloud::View v;
  v.width = 3;
  v.height = 2;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v.points = {Vec3(0, 0, 1), Vec3(nan, nan, nan), Vec3(0.25, 0.5, 1), Vec3(1, 2, 3), Vec3(-1, 0, 2), Vec3(nan, nan, nan)};
  v.sensor_pose = somePose();
  cloud::savePcd(path("v.pcd"), v);
  const auto back = cloud::loadPcd(path("v.pcd"));
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  ASSERT_EQ(back.points.size(), 6u);
  EXPECT_EQ(back.finitePoints(), 4);
  for (std::size_t i = 0; i < 6; ++i) {
    if (!v.points[i].allFinite()) {
      EXPECT_FALSE(back.points[i].allFinite());
      continue;
    }
    EXPECT_LT((back.points[i] - v.points[i]).norm(), 1e-6);
  }
  EXPECT_LT((back.sensor_pose.matrix() - v.sensor_pose.matrix()).norm(), 1e-6);
  EXPECT_EQ(back.name, path("v.pcd"));
}

TEST_F(CloudIo, ReadsTheWashingtonRgbdClouds) {
  const auto mug = cloud::loadPcd(std::string(ROPECAGE_DATA_DIR) + "/clouds/coffee_mug_1_4_186.pcd");
  EXPECT_EQ(mug.points.size(), 4382u);
  EXPECT_EQ(mug.finitePoints(), 4382);
  EXPECT_LT((mug.points[0] - Vec3(-0.0082792398, 0.787, 0.082792401)).norm(), 1e-7);
  EXPECT_LT((mug.sensor_pose.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  // cup.pcd has VIEWPOINT 0 0 0 1 0 0 1: the quaternion is normalised (90° about z).
  const auto cup = cloud::loadPcd(std::string(ROPECAGE_DATA_DIR) + "/clouds/cup.pcd");
  EXPECT_EQ(cup.points.size(), 823u);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT((cup.sensor_pose.linear() - rz).norm(), 1e-6);
}

TEST_F(CloudIo, EmptyPcdIsAnEmptyViewNotAnError) {
  cloud::View v;
  v.sensor_pose = somePose();
  cloud::savePcd(path("empty.pcd"), v);
  const auto back = cloud::loadPcd(path("empty.pcd"));
  EXPECT_TRUE(back.points.empty());
  EXPECT_LT((back.sensor_pose.translation() - v.sensor_pose.translation()).norm(), 1e-6);
}

TEST_F(CloudIo, BadFilesGiveMessagesNamingTheFile) {
  EXPECT_EQ(message([&] { cloud::loadPcd(path("missing.pcd")); }),
            "point cloud '" + path("missing.pcd") + "': cannot read it (no such file)");
  write("garbage.pcd", "this is not a point cloud\n");
  EXPECT_EQ(message([&] { cloud::loadPcd(path("garbage.pcd")); }),
            "point cloud '" + path("garbage.pcd") + "': not a valid PCD file");
  write("noxyz.pcd",
        "VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\n"
        "DATA ascii\n1 2\n");
  EXPECT_EQ(message([&] { cloud::loadPcd(path("noxyz.pcd")); }), "point cloud '" + path("noxyz.pcd") + "': no x, y, z fields");
  write("zeroq.pcd",
        "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 0 0 0 0\n"
        "POINTS 1\nDATA ascii\n1 2 3\n");
  EXPECT_EQ(message([&] { cloud::loadPcd(path("zeroq.pcd")); }),
            "point cloud '" + path("zeroq.pcd") + "': VIEWPOINT is not a valid pose (zero or non-finite quaternion)");
  EXPECT_EQ(message([&] { cloud::loadViews({path("a.xyz")}); }),
            "view '" + path("a.xyz") + "': unknown extension '.xyz' (known: .pcd, .ply, .png)");
  EXPECT_EQ(message([&] { cloud::loadViews({}); }), "no view files given");
}

TEST_F(CloudIo, PlyViewsTakeTheirPoseFromTheViewsYaml) {
  write("side.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        "0 0 1\n0.5 0 1\n0 0.5 1.5\n");
  EXPECT_EQ(message([&] { cloud::loadViews({path("side.ply")}); }),
            "point cloud '" + path("side.ply") + "': a PLY view needs its viewpoint in the views YAML (none given)");
  write("views.yaml", "views:\n  - file: side.ply\n    viewpoint: [0.6, 0, 0.3, 0.5, -0.5, 0.5, -0.5]\n");
  const auto views = cloud::loadViews({path("side.ply")}, path("views.yaml"));
  ASSERT_EQ(views.size(), 1u);
  ASSERT_EQ(views[0].points.size(), 3u);
  EXPECT_LT((views[0].points[2] - Vec3(0, 0.5, 1.5)).norm(), 1e-7);
  EXPECT_LT((views[0].sensorOrigin() - Vec3(0.6, 0, 0.3)).norm(), 1e-12);
  const Eigen::Quaterniond q(0.5, -0.5, 0.5, -0.5);
  EXPECT_LT((views[0].sensor_pose.linear() - q.toRotationMatrix()).norm(), 1e-12);
  // The YAML also overrides a PCD's VIEWPOINT.
  cloud::View v;
  v.points = {Vec3(1, 1, 1)};
  cloud::savePcd(path("top.pcd"), v);
  write("views2.yaml", "views:\n  - file: top.pcd\n    viewpoint: [0, 0, 2, 1, 0, 0, 0]\n");
  EXPECT_LT((cloud::loadViews({path("top.pcd")}, path("views2.yaml"))[0].sensorOrigin() - Vec3(0, 0, 2)).norm(), 1e-12);
}

TEST_F(CloudIo, ViewsYamlRejectsWhatItDoesNotKnow) {
  write("bad1.yaml", "views:\n  - file: a.ply\n    pose: [0, 0, 0, 1, 0, 0, 0]\n");
  EXPECT_EQ(message([&] { cloud::loadViewSpecs(path("bad1.yaml")); }),
            "views '" + path("bad1.yaml") + "': views[0]: unknown key 'pose' (known: depth_scale, file, intrinsics, viewpoint)");
  write("bad2.yaml", "views:\n  - file: a.ply\n    viewpoint: [0, 0, 0, 1, 0, 0]\n");
  EXPECT_EQ(message([&] { cloud::loadViewSpecs(path("bad2.yaml")); }),
            "views '" + path("bad2.yaml") + "': views[0].viewpoint must have 7 numbers: tx ty tz qw qx qy qz");
  write("bad3.yaml", "views:\n  - file: a.ply\n  - file: a.ply\n");
  EXPECT_EQ(message([&] { cloud::loadViewSpecs(path("bad3.yaml")); }),
            "views '" + path("bad3.yaml") + "': views[1]: file 'a.ply' is listed twice");
  write("bad4.yaml", "cameras: []\n");
  EXPECT_EQ(message([&] { cloud::loadViewSpecs(path("bad4.yaml")); }),
            "views '" + path("bad4.yaml") + "': expected a mapping with a 'views' list");
  EXPECT_EQ(message([&] { cloud::loadViewSpecs(path("none.yaml")); }), "views: cannot read '" + path("none.yaml") + "'");
}

TEST_F(CloudIo, DepthPngRoundTripMatchesTheRenderedCloud) {
  cloud::PinholeIntrinsics K;
  K.width = 160;
  K.height = 120;
  K.fx = K.fy = 150;
  K.cx = 79.5;
  K.cy = 59.5;
  const Vec3 c(0, 0, 0.05);
  const auto pose = cloud::lookAt(Vec3(0.5, 0.2, 0.3), c);
  const auto sphere = core::shapes::icosphere(0.05, 4, c);
  cloud::DepthNoise off;
  off.enabled = false;
  const auto image = cloud::simulateDepthImage(sphere, K, pose, off);
  cloud::saveDepthPng(path("d.png"), image);
  const auto loaded = cloud::loadDepthPng(path("d.png"));
  EXPECT_EQ(loaded.depth, image.depth);
  const auto view = cloud::depthToView(loaded, K, pose, "d.png");
  const auto exact = cloud::simulateView(sphere, K, pose, off);
  ASSERT_EQ(view.points.size(), exact.points.size());
  EXPECT_EQ(view.width, 160);
  EXPECT_EQ(view.height, 120);
  int n = 0;
  for (std::size_t i = 0; i < view.points.size(); ++i) {
    ASSERT_EQ(view.points[i].allFinite(), exact.points[i].allFinite()) << "pixel " << i;
    if (!view.points[i].allFinite()) continue;
    ++n;
    EXPECT_LT((view.points[i] - exact.points[i]).norm(), 0.0006) << "millimetre quantisation only";
  }
  EXPECT_GT(n, 200);
  // Through loadViews with intrinsics from the YAML.
  write("views.yaml",
        "views:\n  - file: d.png\n    viewpoint: [0.5, 0.2, 0.3, 1, 0, 0, 0]\n"
        "    intrinsics: {width: 160, height: 120, fx: 150, fy: 150, cx: 79.5, cy: 59.5}\n    depth_scale: 0.001\n");
  const auto views = cloud::loadViews({path("d.png")}, path("views.yaml"));
  ASSERT_EQ(views.size(), 1u);
  EXPECT_EQ(views[0].finitePoints(), n);
  EXPECT_EQ(message([&] { cloud::loadViews({path("d.png")}); }),
            "depth image '" + path("d.png") + "': needs its viewpoint and intrinsics in the views YAML (none given)");
  K.width = 100;
  EXPECT_EQ(message([&] { cloud::depthToView(loaded, K, pose, "d.png"); }),
            "depth image 'd.png' is 160x120 but the intrinsics are for 100x120");
}
