// Issue 10: real and simulated single frames of scenes, one closed mesh per
// object, without inflation, holes kept where the sensor sees through them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/reconstruct/reconstruct.hpp"
#include "ropecage/rings/planner.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/sensing/views.hpp"
#include "ropecage/testing/scenes.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

/// Extent along the horizontal direction across the view (up × view direction), between the
/// `trim` and 1 − `trim` quantiles (a few stray points do not make a cloud wider).
double widthAcross(const std::vector<Vec3>& pts, const Vec3& up, const Vec3& sensor, const Vec3& centre,
                   double trim = 0.0) {
  Vec3 d = centre - sensor;
  d -= d.dot(up) * up;
  const Vec3 e = up.cross(d).normalized();
  std::vector<double> x;
  for (const Vec3& p : pts) x.push_back(e.dot(p));
  std::sort(x.begin(), x.end());
  const auto k = static_cast<std::size_t>(trim * (x.size() - 1));
  return x[x.size() - 1 - k] - x[k];
}

Vec3 mean(const std::vector<Vec3>& pts) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : pts) c += p;
  return c / static_cast<double>(pts.size());
}

}  // namespace

// The Kinect mug crop (no table; up from the override): the mesh is as wide as the cloud.
TEST(SingleView, KinectMugIsAsWideAsItsCloud) {
  const auto views = sensing::loadViews({std::string(ROPECAGE_DATA_DIR) + "/clouds/coffee_mug_1_4_186.pcd"});
  reconstruct::ReconstructOptions o;
  o.cloud.up = Vec3::UnitZ();
  o.cloud.up_given = true;
  const auto r = reconstruct::reconstructFromViews(views, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.quality.mirrored);
  EXPECT_TRUE(core::validate(r.mesh).ok());
  const Vec3 sensor = views[0].sensorOrigin(), c = mean(r.cloud.points);
  const double cloud = widthAcross(r.cloud.points, r.up, sensor, c);
  const double mesh = widthAcross(r.mesh.points, r.up, sensor, c);
  EXPECT_NEAR(mesh / cloud, 1.0, 0.10) << "cloud " << cloud << " m, mesh " << mesh << " m";
  if (r.quality.wrapped) EXPECT_LE(r.quality.offset, 2 * r.quality.point_spacing);
}

// A simulated VGA frame of a mug whose handle the sensor sees the table through:
// the hole is kept (genus 1) and a ring goes through the handle.
TEST(SingleView, HandleSeenThroughKeepsItsHoleAndARingThroughIt) {
  auto setup = test::qvgaSensors();  // its first sensor looks through the mug's handle
  setup.views = 1;
  setup.intrinsics = sensing::Intrinsics{};  // 640 x 480, Kinect
  setup.distance = 0.5;
  const auto mug = core::shapes::testObject("mug");
  const auto views = sensing::simulateTabletop(mug, setup);
  ASSERT_EQ(views.size(), 1u);
  const auto scene = reconstruct::reconstructScene(views, {});
  ASSERT_TRUE(scene.cloud.ok) << scene.cloud.status;
  ASSERT_EQ(scene.objects.size(), 1u);
  const auto& r = scene.objects[0];
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.quality.mirrored);
  EXPECT_EQ(r.quality.genus, 1) << r.status;
  const Vec3 sensor = views[0].sensorOrigin(), c = mean(r.cloud.points);
  EXPECT_NEAR(widthAcross(r.mesh.points, r.up, sensor, c) / widthAcross(r.cloud.points, r.up, sensor, c), 1.0, 0.10);
  const core::SurfaceMesh mesh(r.mesh.points, r.mesh.triangles);
  const auto plan = rings::planRings(mesh, r.up);
  int linked = 0;
  for (const auto& ring : plan.rings) linked += ring.cage == rings::CageKind::Linked ? 1 : 0;
  EXPECT_GE(linked, 1) << plan.rings.size() << " rings";
}

// The real milk scene: at least three objects of plausible size, each reconstructed on its own.
// Neither handle is seen through (NaN depth / hidden): genus 0 is the honest answer.
TEST(Scene, MilkSceneGivesAClosedMeshPerObject) {
  const auto views =
      sensing::loadViews({std::string(ROPECAGE_DATA_DIR) + "/clouds/milk_cartoon_all_small_clorox.pcd"});
  const auto scene = reconstruct::reconstructScene(views, {});
  ASSERT_TRUE(scene.cloud.ok) << scene.cloud.status;
  int plausible = 0, near = 0;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const auto& r = scene.objects[k];
    const auto& o = scene.cloud.objects[k];
    const double diag = (o.bbox_max - o.bbox_min).norm();
    if (diag < 0.10 || diag > 0.45) continue;
    ASSERT_TRUE(r.ok) << "object " << k << ": " << r.error;
    EXPECT_TRUE(core::validate(r.mesh).ok()) << k;
    EXPECT_EQ(r.quality.genus, 0) << "object " << k << ": no hole from missing depth";
    ++plausible;
    // The three objects in front (0.6-0.9 m: the two bottles and the carton; the chair's parts lie
    // at 1.7-2 m, 25-40 points across): as wide as their clouds (1 %-99 % of the points and vertices).
    if (o.range > 1.0) continue;
    ++near;
    const Vec3 sensor = views[0].sensorOrigin(), c = mean(r.cloud.points);
    const double ratio =
        widthAcross(r.mesh.points, r.up, sensor, c, 0.01) / widthAcross(r.cloud.points, r.up, sensor, c, 0.01);
    EXPECT_NEAR(ratio, 1.0, 0.10) << "object " << k << ": " << r.status;
  }
  EXPECT_GE(plausible, 3) << scene.objects.size() << " objects";
  EXPECT_GE(near, 3);
}
