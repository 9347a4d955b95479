// Simulated depth camera: noise statistics against the Kinect model, dropout,
// camera conventions, placement, determinism, cropping.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/simulator.hpp"

using namespace ropecage;
using namespace ropecage::sensing;
using Pose = Eigen::Isometry3d;

namespace {

const std::string kMeshes = std::string(ROPECAGE_DATA_DIR) + "/meshes";
constexpr double kPi = 3.14159265358979323846;

/// A square of half size `h` through `centre` with unit normal `n` (two triangles).
core::TriangleSoup square(const Vec3& centre, const Vec3& n, double h) {
  const Vec3 a = n.unitOrthogonal(), b = n.cross(a);
  core::TriangleSoup s;
  s.points = {centre - h * a - h * b, centre + h * a - h * b, centre + h * a + h * b, centre - h * a + h * b};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

struct Stats {
  double mean = 0, sigma = 0;
  int n = 0;
};
Stats depthStats(const DepthFrame& f, double truth) {
  Stats s;
  double sum = 0, sum2 = 0;
  for (auto d : f.depth) {
    if (!d) continue;
    const double e = d * f.depth_scale - truth;
    sum += e;
    sum2 += e * e;
    ++s.n;
  }
  s.mean = sum / s.n;
  s.sigma = std::sqrt(sum2 / s.n - s.mean * s.mean);
  s.mean += truth;
  return s;
}

/// A wall x = d facing a camera at the origin looking along +x (no table).
DepthSimulator wall(double d) { return DepthSimulator(square(Vec3(d, 0, 0), -Vec3::UnitX(), 50.0), {false, 0}); }
Pose alongX() { return lookAt(Vec3::Zero(), Vec3::UnitX()); }

}  // namespace

// The check: a plane at a known distance has the model's depth statistics.
TEST(Simulator, PlaneAtKnownDistanceMatchesKinectNoiseModel) {
  for (double d : {0.8, 1.0, 1.5, 2.5}) {
    SCOPED_TRACE("distance " + std::to_string(d));
    const DepthSimulator sim = wall(d);
    DepthSimulator::RenderOptions o;  // default Kinect model, 640x480, mm
    const DepthFrame f = sim.render(alongX(), o, 42, 0, 0);
    ASSERT_EQ(f.depth.size(), 640u * 480u);
    const Stats s = depthStats(f, d);
    EXPECT_GT(s.n, 0.999 * 640 * 480) << "a flat wall has no grazing angles or edges";
    EXPECT_NEAR(s.mean, d, 0.001);
    const double model = o.noise.axialSigma(d);
    EXPECT_NEAR(s.sigma, model, 0.2 * model) << "model sigma " << model;
    // and much tighter than the 20 % the issue asks (quantization adds 1/12 mm^2):
    EXPECT_NEAR(s.sigma, std::sqrt(model * model + 1e-6 / 12), 0.03 * model);
  }
}

TEST(Simulator, AxialSigmaFollowsTheQuadraticModel) {
  const NoiseModel m;
  EXPECT_DOUBLE_EQ(m.axialSigma(0.4), 0.0012);
  EXPECT_NEAR(m.axialSigma(1.0), 0.0012 + 0.0019 * 0.36, 1e-15);
  EXPECT_NEAR(m.axialSigma(3.0), 0.0012 + 0.0019 * 6.76, 1e-15);
}

TEST(Simulator, NoiseFreeDepthIsExactAndQuantized) {
  const DepthSimulator sim = wall(1.2346);
  DepthSimulator::RenderOptions o;
  o.noise = NoiseModel::none();
  const DepthFrame f = sim.render(alongX(), o, 1, 0, 0);
  for (auto d : f.depth) ASSERT_EQ(d, 1235);
  o.depth_scale = 0.0001;
  const DepthFrame g = sim.render(alongX(), o, 1, 0, 0);
  for (auto d : g.depth) ASSERT_EQ(d, 12346);
}

// Lateral noise: on a slanted wall a ray jitter of sigma_L pixels changes the
// depth by |dz/du| sigma_L; recover sigma_L from the residuals.
TEST(Simulator, LateralJitterIsAboutEightTenthsOfAPixel) {
  const double tilt = 60 * kPi / 180;  // wall normal 60 degrees from the optical axis, about the vertical
  const DepthSimulator sim(square(Vec3(1.0, 0, 0), Vec3(-std::cos(tilt), std::sin(tilt), 0), 20.0), {false, 0});
  DepthSimulator::RenderOptions o;
  o.noise.axial_a = o.noise.axial_b = 0;  // lateral jitter only
  o.depth_scale = 0.00004;                // 40 micrometre units (up to 1.31 m): quantization negligible
  const Pose cam = alongX();
  const DepthFrame f = sim.render(cam, o, 7, 0, 0);
  double sum2 = 0;
  int n = 0;
  for (int v = 40; v < 440; v += 3)
    for (int u = 40; u < 600; u += 3) {
      const double z = f.metres(u, v);
      if (z == 0) continue;
      const double gu = (sim.trueDepth(cam, o.intrinsics, u + 0.5, v) - sim.trueDepth(cam, o.intrinsics, u - 0.5, v));
      const double gv = (sim.trueDepth(cam, o.intrinsics, u, v + 0.5) - sim.trueDepth(cam, o.intrinsics, u, v - 0.5));
      const double g = std::hypot(gu, gv);  // depth change per pixel of jitter (isotropic jitter)
      const double e = z - sim.trueDepth(cam, o.intrinsics, u, v);
      sum2 += (e / g) * (e / g);
      ++n;
    }
  ASSERT_GT(n, 10000);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.8, 0.08);
}

TEST(Simulator, GrazingIncidenceDropsOut) {
  const double tilt = 70 * kPi / 180;
  const Vec3 normal(-std::cos(tilt), std::sin(tilt), 0);
  const DepthSimulator sim(square(Vec3(1.0, 0, 0), normal, 20.0), {false, 0});
  DepthSimulator::RenderOptions o;
  o.noise = NoiseModel::none();
  o.noise.max_incidence_deg = 80;
  const Pose cam = alongX();
  const DepthFrame f = sim.render(cam, o, 1, 0, 0);
  const Eigen::Matrix3d r = cam.linear();
  int valid = 0, dropped = 0;
  for (int v = 0; v < 480; v += 2)
    for (int u = 0; u < 640; u += 2) {
      const Vec3 ray = (r * Vec3((u - 319.5) / 525, (v - 239.5) / 525, 1)).normalized();
      const double incidence = std::acos(std::abs(ray.dot(normal))) * 180 / kPi;
      if (sim.trueDepth(cam, o.intrinsics, u, v) == 0) continue;  // misses the wall
      if (incidence < 79.5) {
        EXPECT_NE(f.at(u, v), 0) << "incidence " << incidence;
        ++valid;
      } else if (incidence > 80.5) {
        EXPECT_EQ(f.at(u, v), 0) << "incidence " << incidence;
        ++dropped;
      }
    }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(dropped, 1000);
}

TEST(Simulator, DepthEdgesDropOut) {
  // A 20 cm square 1 m away in front of a wall 2 m away.
  const auto scene = core::shapes::concatenate({square(Vec3(1.0, 0, 0), -Vec3::UnitX(), 0.1), square(Vec3(2.0, 0, 0), -Vec3::UnitX(), 20)});
  const DepthSimulator sim(scene, {false, 0});
  DepthSimulator::RenderOptions o;
  o.noise.axial_a = o.noise.axial_b = 0;
  o.noise.lateral_px = 0;
  o.noise.edge_dropout = 1.0;
  const DepthFrame f = sim.render(alongX(), o, 3, 0, 0);
  // The square spans |u - cx|, |v - cy| <= 52.5 px.
  int band_dropped = 0, band = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const double du = std::abs(u - 319.5), dv = std::abs(v - 239.5);
      const double m = std::max(du, dv);
      if (m < 50 || m > 56) {
        ASSERT_NE(f.at(u, v), 0) << "away from the edge: " << u << "," << v;
        ASSERT_EQ(f.at(u, v), m < 50 ? 1000 : 2000);
      } else if (std::abs(m - 52.5) < 0.6) {
        ++band;
        band_dropped += f.at(u, v) == 0;
      }
    }
  EXPECT_GT(band, 400);
  EXPECT_EQ(band_dropped, band) << "pixels on both sides of a depth edge drop out";
}

TEST(Simulator, RandomDropoutRate) {
  const DepthSimulator sim = wall(1.0);
  DepthSimulator::RenderOptions o;
  o.noise.random_dropout = 0.3;
  const DepthFrame f = sim.render(alongX(), o, 5, 0, 0);
  EXPECT_NEAR(1.0 - double(f.validPixels()) / f.depth.size(), 0.3, 0.005);
}

TEST(Simulator, RangeLimits) {
  DepthSimulator::RenderOptions o;
  EXPECT_EQ(wall(0.25).render(alongX(), o, 1, 0, 0).validPixels(), 0) << "nearer than min_range 0.3 m";
  EXPECT_EQ(wall(6.0).render(alongX(), o, 1, 0, 0).validPixels(), 0) << "farther than max_range 5 m";
}

TEST(Simulator, SameSeedSameFrameOtherSeedOtherFrame) {
  const DepthSimulator sim(core::shapes::testObject("spool"));
  DepthSimulator::RenderOptions o;
  o.intrinsics = Intrinsics{160, 120, 131.25, 131.25, 79.5, 59.5};
  const Pose cam = lookAt(Vec3(0.5, 0, 0.3), Vec3(0, 0, 0.05));
  const DepthFrame a = sim.render(cam, o, 11, 5, 6), b = sim.render(cam, o, 11, 5, 6), c = sim.render(cam, o, 12, 5, 6);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_NE(a.depth, c.depth);
  EXPECT_NE(frameSeed(1, 0), frameSeed(1, 1));
  EXPECT_NE(frameSeed(1, 0), frameSeed(2, 0));
  EXPECT_EQ(frameSeed(9, 3), frameSeed(9, 3));
}

TEST(Simulator, CameraConventions) {
  const Vec3 eye(0.6, 0.2, 0.4), target(0, 0, 0.05);
  const Pose p = lookAt(eye, target);
  const Eigen::Matrix3d r = p.linear();
  EXPECT_TRUE((r.transpose() * r).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
  EXPECT_TRUE(p.translation().isApprox(eye));
  EXPECT_TRUE(r.col(2).isApprox((target - eye).normalized(), 1e-12)) << "optical z looks at the target";
  EXPECT_NEAR(r.col(0).z(), 0.0, 1e-12) << "x (image right) is horizontal";
  EXPECT_LT(r.col(1).z(), 0.0) << "y (image down) points down";
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  // A point left of the target, seen from the camera, projects left of the principal point.
  const Vec3 left = target + r.col(0) * -0.05;
  const Vec3 c = p.inverse() * left;
  EXPECT_LT(525 * c.x() / c.z() + 319.5, 319.5);
  EXPECT_THROW(lookAt(Vec3(0, 0, 1), Vec3::Zero()), core::InputError);
  EXPECT_THROW(lookAt(Vec3::Zero(), Vec3::Zero()), core::InputError);
}

TEST(Simulator, BackProjectedTableAndObjectLieWhereTheyAre) {
  // A sphere of radius 5 cm resting on the table; the table points of the
  // back-projected (world-frame) cloud lie on z = 0, the rest on the sphere.
  const core::TriangleSoup ball = placeOnTable(core::shapes::icosphere(0.05, 4), Placement{});
  const DepthSimulator sim(ball);
  DepthSimulator::RenderOptions o;
  o.noise = NoiseModel::none();
  o.depth_scale = 0.0001;
  for (const Pose& cam : circleViews(Vec3(0, 0, 0.05), ViewCircle{4, 0.5, 0.35, 20})) {
    const DepthFrame f = sim.render(cam, o, 1, 0, 0);
    EXPECT_GT(f.validPixels(), 100000);
    const View c = dropMissing(backProject(f));
    ASSERT_EQ(c.size(), f.validPixels());
    EXPECT_EQ(c.height, 1);
    EXPECT_TRUE(c.sensor_pose.translation().isApprox(cam.translation()));
    const std::vector<Vec3> world = c.worldPoints();
    int on_ball = 0;
    for (int i = 0; i < c.size(); ++i) {
      const Vec3& q = world[i];
      const double to_ball = std::abs((q - Vec3(0, 0, 0.05)).norm() - 0.05);
      const bool table = std::abs(q.z()) < 0.0002;
      ASSERT_TRUE(table || to_ball < 0.0005) << q.transpose();
      on_ball += !table;
    }
    EXPECT_GT(on_ball, 3000);
    // The central pixel sees the ball's nearest point: distance to the centre minus the radius.
    const double centre = (cam.translation() - Vec3(0, 0, 0.05)).norm() - 0.05;
    const double zc = sim.trueDepth(cam, o.intrinsics, 319.5, 239.5);
    EXPECT_NEAR(zc, centre, 0.0005);
  }
}

TEST(Simulator, OrganizedCloudKeepsTheImageGrid) {
  const DepthSimulator sim(core::shapes::testObject("mug"));
  DepthSimulator::RenderOptions o;
  o.intrinsics = Intrinsics{80, 60, 65.625, 65.625, 39.5, 29.5};
  const DepthFrame f = sim.render(lookAt(Vec3(0.5, 0.1, 0.3), Vec3(0, 0, 0.05)), o, 2, 0, 0);
  const View c = backProject(f);
  EXPECT_EQ(c.width, 80);
  EXPECT_EQ(c.height, 60);
  ASSERT_EQ(c.size(), 4800);
  EXPECT_EQ(c.finitePoints(), f.validPixels());
  for (int i = 0; i < c.size(); ++i) EXPECT_EQ(std::isnan(c.points[i].x()), f.depth[i] == 0);
}

TEST(Simulator, CropIsAnExactPinholeWindow) {
  const DepthSimulator sim(core::shapes::testObject("spool"));
  DepthSimulator::RenderOptions full, crop;
  crop.crop_margin = 10;
  const Pose cam = lookAt(Vec3(0.5, 0, 0.3), Vec3(0, 0, 0.05));
  const DepthFrame a = sim.render(cam, full, 4, 0, 0), b = sim.render(cam, crop, 4, 0, 0);
  ASSERT_LT(b.intrinsics.width, 640);
  ASSERT_LT(b.intrinsics.height, 480);
  EXPECT_EQ(b.depth.size(), size_t(b.intrinsics.width) * b.intrinsics.height);
  const int u0 = int(a.intrinsics.cx - b.intrinsics.cx), v0 = int(a.intrinsics.cy - b.intrinsics.cy);
  EXPECT_EQ(a.intrinsics.cx - b.intrinsics.cx, u0);
  for (int v = 0; v < b.intrinsics.height; ++v)
    for (int u = 0; u < b.intrinsics.width; ++u) ASSERT_EQ(b.at(u, v), a.at(u + u0, v + v0));
  // Same points in the world.
  const std::vector<Vec3> ca = backProject(a).worldPoints(), cb = backProject(b).worldPoints();
  int object_points = 0;
  for (const Vec3& p : ca) object_points += p.allFinite() && p.z() > 0.02;  // well above the table's noise
  int object_points_crop = 0;
  for (const Vec3& p : cb) object_points_crop += p.allFinite() && p.z() > 0.02;
  EXPECT_GT(object_points, 3000);
  EXPECT_EQ(object_points, object_points_crop) << "the crop keeps every object pixel";
}

TEST(Simulator, PlacementStandsTheMeshOnTheTable) {
  const auto loaded = core::loadMesh(kMeshes + "/spool.off");  // axis along x
  const core::BoundingBox in = core::boundingBox(loaded.soup.points);
  const core::TriangleSoup placed = placeOnTable(loaded.soup, Placement{Vec3::UnitX(), 1.0, 0.12, 0.0, Vec3::Zero()});
  const core::BoundingBox b = core::boundingBox(placed.points);
  EXPECT_DOUBLE_EQ(b.min.z(), 0.0);
  const Vec3 extent = in.max - in.min;
  EXPECT_NEAR(b.max.z(), 0.12 * extent.x() / extent.maxCoeff(), 1e-9) << "the x extent becomes the height";
  EXPECT_NEAR(b.min.x() + b.max.x(), 0.0, 1e-12);
  EXPECT_NEAR(b.min.y() + b.max.y(), 0.0, 1e-12);
  EXPECT_NEAR((b.max - b.min).maxCoeff(), 0.12, 1e-12);
  EXPECT_THROW(placeOnTable(loaded.soup, Placement{Vec3::Zero()}), core::InputError);
  EXPECT_THROW(placeOnTable(core::TriangleSoup{}, Placement{}), core::InputError);
}

TEST(Simulator, TestObjectsStandOnTheTable) {
  for (const auto& name : core::shapes::testObjectNames()) {
    SCOPED_TRACE(name);
    const core::TriangleSoup s = core::shapes::testObject(name);
    const core::BoundingBox b = core::boundingBox(s.points);
    EXPECT_NEAR(b.min.z(), 0.0, 1e-12);
    EXPECT_GT(b.max.z(), 0.03);
    EXPECT_LT((b.max - b.min).maxCoeff(), 0.26);
  }
  const core::BoundingBox spool = core::boundingBox(core::shapes::testObject("spool").points);
  EXPECT_NEAR(spool.max.z(), 0.10, 1e-12);
  EXPECT_NEAR(spool.max.x(), 0.04, 1e-3);
  try {
    core::shapes::testObject("teapot");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bottle, genus2, mug, sphere, spool"), std::string::npos) << e.what();
  }
}

TEST(Simulator, ViewCircles) {
  const auto poses = circleViews(Vec3(0, 0, 0.05), ViewCircle{8, 0.5, 0.4, 0});
  ASSERT_EQ(poses.size(), 8u);
  for (size_t i = 0; i < poses.size(); ++i) {
    const Vec3 t = poses[i].translation();
    EXPECT_NEAR(t.head<2>().norm(), 0.5, 1e-12);
    EXPECT_NEAR(t.z(), 0.4, 1e-12);
    EXPECT_NEAR(std::atan2(t.y(), t.x()),
                std::remainder(2 * kPi * i / 8, 2 * kPi), 1e-12);
  }
  EXPECT_NEAR(heightForElevation(Vec3(0, 0, 0.05), 0.5, 45), 0.55, 1e-12);
  EXPECT_THROW(circleViews(Vec3::Zero(), ViewCircle{0}), core::InputError);
  EXPECT_THROW(heightForElevation(Vec3::Zero(), 0.5, 90), core::InputError);
}

TEST(Simulator, BadOptionsAreRejected) {
  const DepthSimulator sim = wall(1.0);
  DepthSimulator::RenderOptions o;
  o.noise.edge_dropout = 1.5;
  EXPECT_THROW(sim.render(alongX(), o, 1, 0, 0), core::InputError);
  o = {};
  o.intrinsics.fx = 0;
  EXPECT_THROW(sim.render(alongX(), o, 1, 0, 0), core::InputError);
  o = {};
  o.depth_scale = 0;
  EXPECT_THROW(sim.render(alongX(), o, 1, 0, 0), core::InputError);
  core::TriangleSoup bad = square(Vec3(1, 0, 0), Vec3::UnitX(), 1);
  bad.triangles.push_back({0, 1, 9});
  EXPECT_THROW(DepthSimulator{bad}, core::InputError);
}

// The test objects are closed manifolds with the genus they are there for.
TEST(Simulator, TestObjectsAreClosedWithTheirGenus) {
  const std::vector<std::pair<std::string, int>> objects{
      {"sphere", 0}, {"bottle", 0}, {"spool", 0}, {"mug", 1}, {"genus2", 2}};
  for (const auto& [name, genus] : objects) {
    const auto soup = core::shapes::testObject(name);
    const auto report = core::validate(soup);
    EXPECT_TRUE(report.ok()) << name << ": " << report.summary();
    const core::SurfaceMesh mesh(soup.points, soup.triangles);
    EXPECT_EQ(mesh.countComponents(), 1) << name;
    EXPECT_EQ(mesh.genus(), genus) << name;
    EXPECT_GT(mesh.signedVolume(), 0) << name;
  }
}

// Ray casting returns only what the sensor sees: a sphere's near side.
TEST(Simulator, OnlyTheSideFacingTheSensorIsSeen) {
  const Vec3 c(0, 0, 0.05), eye(0.7, 0.1, 0.3);
  const DepthSimulator sim(core::shapes::icosphere(0.05, 4, c), {false, 0});
  DepthSimulator::RenderOptions o;
  o.intrinsics = Intrinsics{160, 120, 150, 150, 79.5, 59.5};
  o.noise = NoiseModel::none();
  o.depth_scale = 0.0001;
  const View view = backProject(sim.render(lookAt(eye, c), o, 1, 0, 0));
  EXPECT_EQ(view.points.size(), 160u * 120u);
  const int n = view.finitePoints();
  EXPECT_GT(n, 200);
  EXPECT_LT(n, 160 * 120);  // background pixels are NaN
  for (const Vec3& p : view.worldPoints()) {
    if (!p.allFinite()) continue;
    EXPECT_NEAR((p - c).norm(), 0.05, 2e-4);
    EXPECT_GT((p - c).normalized().dot((eye - p).normalized()), -1e-3) << "a point on the far side was returned";
  }
}

TEST(Simulator, TabletopViewsSeeObjectAndTable) {
  TabletopViews setup;
  setup.intrinsics = Intrinsics{160, 120, 150, 150, 79.5, 59.5};
  const auto views = simulateTabletop(core::shapes::testObject("sphere"), setup);
  ASSERT_EQ(views.size(), 3u);
  for (const auto& v : views) {
    int table = 0, object = 0;
    for (const Vec3& p : v.worldPoints()) {
      if (!p.allFinite()) continue;
      (std::abs(p.z()) < 0.006 ? table : object) += 1;
    }
    EXPECT_GT(table, 1000) << v.name;
    EXPECT_GT(object, 300) << v.name;
    EXPECT_NEAR((v.sensorOrigin() - Vec3(0, 0, 0.05)).norm(), 0.6, 1e-9);
    ASSERT_TRUE(v.intrinsics.has_value());
  }
}
