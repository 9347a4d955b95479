#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/core/plugin.hpp"
#include "ropecage/grasp/planner.hpp"
#include "ropecage/grasp/rope.hpp"
#include "ropecage/grasp/soft_two_finger.hpp"

using namespace ropecage;
using core::Vec3;
using grasp::Vec2;

namespace {

core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

grasp::GripperModel rope() { return grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/rope.yaml"); }

grasp::GripperModel soft(const grasp::SoftTwoFingerParams& p) {
  grasp::GripperModel g;
  g.hand = grasp::makeSoftTwoFinger(p);
  return g;
}

/// Independent FCL check: does any part touch the mesh?
class FclObject {
 public:
  explicit FclObject(const core::SurfaceMesh& m) {
    std::vector<fcl::Vector3d> p(m.positions().begin(), m.positions().end());
    std::vector<fcl::Triangle> t;
    for (const auto& f : m.faces()) t.emplace_back(f[0], f[1], f[2]);
    model_.beginModel();
    model_.addSubModel(p, t);
    model_.endModel();
  }
  bool contact(const std::vector<grasp::Part>& parts) const {
    for (const auto& b : parts) {
      std::shared_ptr<fcl::CollisionGeometryd> shape;
      if (b.shape == grasp::Part::Shape::Cylinder)
        shape = std::make_shared<fcl::Cylinderd>(b.size.x(), b.size.z());
      else
        shape = std::make_shared<fcl::Boxd>(b.size);
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = b.rotation;
      tf.translation() = b.centre;
      fcl::CollisionRequestd req(1, true);
      fcl::CollisionResultd res;
      fcl::collide(&model_, fcl::Transform3d::Identity(), shape.get(), tf, req, res);
      if (res.isCollision()) return true;
    }
    return false;
  }

 private:
  fcl::BVHModel<fcl::OBBRSSd> model_;
};

/// Lowest point of a part along z.
double lowestZ(const grasp::Part& p) {
  if (p.shape == grasp::Part::Shape::Cylinder) {
    const Vec3 axis = p.rotation.col(2);
    return p.centre.z() - 0.5 * p.size.z() * std::abs(axis.z()) -
           p.size.x() * std::sqrt(std::max(0.0, 1 - axis.z() * axis.z()));
  }
  double low = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c)
    low = std::min(low, (p.centre + p.rotation * (0.5 * p.size.cwiseProduct(Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1,
                                                                                   c & 4 ? 1 : -1))))
                            .z());
  return low;
}

/// The hand loop in its own plane (u along x_p, v along y_p from p_r).
std::vector<Vec2> loopInPlane(const grasp::Grasp& g) {
  std::vector<Vec2> q;
  for (const Vec3& p : g.hand_loop) q.emplace_back((p - g.ring_point).dot(g.rotation.col(0)), (p - g.ring_point).dot(g.rotation.col(1)));
  return q;
}
bool loopEncloses(const grasp::Grasp& g, const Vec3& point) {
  const Vec3 d = point - g.ring_point;
  return grasp::insidePolygon(loopInPlane(g), Vec2(d.dot(g.rotation.col(0)), d.dot(g.rotation.col(1))));
}

/// Reachability, checked from the output alone: no approach from below, nothing under the table.
void expectReachable(const grasp::Grasp& g, double max_up_deg, double ground, const std::string& what) {
  EXPECT_LE(std::asin(g.approach.z()) * 180 / M_PI, max_up_deg + 1e-9) << what;
  ASSERT_FALSE(g.parts.empty()) << what;
  bool wrist = false;
  for (const auto& p : g.parts) {
    EXPECT_GE(lowestZ(p), ground - 1e-9) << what << ": " << p.name << " under the table";
    wrist |= p.name == "wrist";
  }
  EXPECT_TRUE(wrist) << what;
}

std::map<std::string, int> reasons(const grasp::GraspResult& r) {
  std::map<std::string, int> m;
  for (const auto& g : r.grasps) ++m[g.accepted ? "accepted" : g.reason.substr(0, g.reason.find(':'))];
  return m;
}

// ---- scenes with known answers ----

// A torus standing on its rim (a wheel: axis x, up z), the ring a meridian
// circle around the tube at the top. Hole 2(R − r) = 50 mm, tube 20 mm.
constexpr double kTorusR = 0.035, kTorusr = 0.01;
struct Wheel {
  core::SurfaceMesh mesh = build(core::shapes::torus(kTorusR, kTorusr, 96, 32, Vec3::UnitX()));
  double ground = -(kTorusR + kTorusr);
  rings::PlannedRing ring;
  Wheel() {
    const auto vn = mesh.vertexNormals();
    const int i = 96 / 2;  // major angle π: the top of the wheel
    for (int j = 0; j < 32; ++j) {
      ring.points.push_back(rings::vertexPoint(mesh, i * 32 + j));
      ring.normals.push_back(-vn[i * 32 + j]);
    }
    ring.length = rings::closedLength(ring.points);
    ring.initial_length = 1.2 * ring.length;
    ring.cage = rings::CageKind::Linked;
    ring.caging.separating = false;
    ring.caging.escape_margin = std::numeric_limits<double>::infinity();
  }
};
const Wheel& wheel() {
  static const Wheel w;
  return w;
}

// A dumbbell standing on a bulb: bulbs of radius 3 cm (girth 18.8 cm), neck
// of radius 1 cm (girth 6.3 cm) at z = 8 cm. Its rings from the ring planner.
constexpr double kRb = 0.03, kRn = 0.01, kGap = 0.04, kNeckZ = 2 * kRb + kGap / 2;
struct Dumbbell {
  core::SurfaceMesh mesh = build(core::shapes::dumbbell(kRb, kRn, kGap, 81, 96));
  rings::PlanResult plan = rings::planRings(mesh, Vec3::UnitZ());
};
const Dumbbell& dumbbell() {
  static const Dumbbell d;
  return d;
}
bool isDumbbellNeck(const rings::PlannedRing& r) { return std::abs(r.length - 2 * M_PI * kRn) < 0.02 * 2 * M_PI * kRn; }

// A spool sized for the default gripper: neck radius 2 cm, flanges 4.5 cm
// (girth 28 cm), 20 cm tall so that the palm fits between the flanges.
constexpr double kR = 0.045, kr = 0.02, kh = 0.2;
struct Spool {
  core::SurfaceMesh mesh = build(core::shapes::spool(kR, kr, kh, 64, 128));
  rings::PlanResult plan = rings::planRings(mesh, Vec3::UnitZ());
};
const Spool& spool() {
  static const Spool s;
  return s;
}
bool isNeck(const rings::PlannedRing& ring) { return std::abs(ring.length - 2 * M_PI * kr) < 0.01 * 2 * M_PI * kr; }

}  // namespace

// Item 8: a torus handle sized for the fingers gives accepted topological
// grasps whose closed hand encloses only its tube.
TEST(Grasp, TorusHandleSizedForTheFingersIsCagedAroundItsTubeOnly) {
  const auto& w = wheel();
  const grasp::GripperModel gripper;
  const auto res = grasp::planGrasps(w.mesh, {w.ring}, Vec3::UnitZ(), w.ground, gripper);
  ASSERT_GT(res.accepted, 0) << res.status << "\n" << res.rings[0].line;
  const grasp::GraspPlanner planner(w.mesh, Vec3::UnitZ(), w.ground, gripper);
  const FclObject fcl_object(w.mesh);
  const Vec3 tube(0, 0, kTorusR), other_tube(0, 0, -kTorusR);
  for (const auto& g : res.grasps) {
    if (!g.accepted) continue;
    const std::string what = "sample " + std::to_string(g.sample);
    EXPECT_EQ(g.cage, rings::CageKind::Linked) << what;
    EXPECT_EQ(g.enclosed_pieces, 1) << what;
    EXPECT_EQ(g.crossed_pieces, 0) << what;
    EXPECT_TRUE(std::isinf(g.slack)) << what;
    // The loop lies in the tube's plane (y = 0) and holds the top tube, not the bottom one.
    for (const Vec3& p : g.hand_loop) EXPECT_NEAR(p.y(), 0.0, 1e-9) << what;
    EXPECT_TRUE(loopEncloses(g, tube)) << what;
    EXPECT_FALSE(loopEncloses(g, other_tube)) << what;
    // Independently from the section: the loop crosses no curve of it.
    const auto section = planner.section(g);
    ASSERT_EQ(section.chains.size(), 2u) << what;
    const auto ev = grasp::classifyLoop(section, loopInPlane(g), Vec2::Zero());
    EXPECT_EQ(ev.enclosed_pieces, 1) << what;
    EXPECT_EQ(ev.crossed, 0) << what;
    EXPECT_FALSE(fcl_object.contact(g.parts)) << what;
    EXPECT_FALSE(planner.collidesWithTable(g)) << what;
    if (g.rank >= 0 && g.rank < grasp::GraspOptions{}.clearance_ranks)
      EXPECT_GT(g.clearance, 0) << what;  // measured for the best distinct grasps
    else
      EXPECT_TRUE(std::isnan(g.clearance)) << what;
    expectReachable(g, gripper.reach.max_approach_up_deg, w.ground, what);
    // Fingertips past the tube by the margin.
    EXPECT_NEAR(g.tip_depth, g.ring_depth + 0.008, 1e-12) << what;
  }
  // The approaches from inside the hole point upwards: rejected by the cone.
  EXPECT_GT(reasons(res)["approach from below"], 0) << res.rings[0].line;
  EXPECT_EQ(res.rings[0].accepted, res.accepted);
  EXPECT_EQ(res.rings[0].line.rfind("ring 0 (linked, 0.0627 m): ", 0), 0u) << res.rings[0].line;
}

// Item 8: the same torus with fingers wider than its hole gives no grasp,
// and says why: the hole is smaller than the finger.
TEST(Grasp, FingersWiderThanTheTorusHoleGiveNoneAndSayWhy) {
  const auto& w = wheel();
  grasp::SoftTwoFingerParams p;
  p.finger.width = 0.06;  // the hole is 50 mm across
  const auto res = grasp::planGrasps(w.mesh, {w.ring}, Vec3::UnitZ(), w.ground, soft(p));
  EXPECT_EQ(res.accepted, 0);
  int hole = 0;
  for (const auto& g : res.grasps) {
    EXPECT_FALSE(g.accepted);
    if (g.reason.rfind("hole too small: ", 0) != 0) continue;
    ++hole;
    // "hole too small: hole N × 50 mm < finger width 60 mm", N < 60.
    double extent = 0, gap = 0;
    ASSERT_EQ(std::sscanf(g.reason.c_str(), "hole too small: hole %lf × %lf mm < finger width 60 mm", &extent, &gap), 2)
        << g.reason;
    EXPECT_LT(extent, 60) << g.reason;
    EXPECT_NEAR(gap, 50, 1) << g.reason;
  }
  EXPECT_GT(hole, 0) << res.rings[0].line;
  EXPECT_EQ(res.status.rfind("no grasp accepted: ", 0), 0u) << res.status;
  EXPECT_NE(res.rings[0].line.find("hole too small (e.g. hole "), std::string::npos) << res.rings[0].line;
  // Everything that got past the section test failed on the hole, nothing else.
  for (const auto& g : res.grasps)
    if (g.enclosed_pieces == 1 && g.crossed_pieces == 0) EXPECT_EQ(g.reason.rfind("hole too small: ", 0), 0u) << g.reason;
}

// Item 8: the dumbbell's neck with the rope is a length cage whose loop is
// shorter than a bulb's girth; a loose loop is rejected.
TEST(Grasp, DumbbellNeckWithTheRopeIsALengthCageShorterThanABulb) {
  const auto& d = dumbbell();
  int necks = 0;
  for (const auto& r : d.plan.rings) necks += isDumbbellNeck(r) && r.cage == rings::CageKind::Waist;
  ASSERT_GE(necks, 1);
  const auto g = rope();
  const auto res = grasp::planGrasps(d.mesh, d.plan.rings, Vec3::UnitZ(), 0.0, g);
  ASSERT_GT(res.accepted, 0) << res.status;
  const double girth = 2 * M_PI * kRb;
  for (const auto& c : res.grasps) {
    if (!c.accepted) continue;
    const std::string what = "ring " + std::to_string(c.ring) + " sample " + std::to_string(c.sample);
    ASSERT_TRUE(isDumbbellNeck(d.plan.rings[c.ring])) << what;
    EXPECT_EQ(c.cage, rings::CageKind::Waist) << what;
    EXPECT_NEAR(c.escape_width, girth, 0.03 * girth) << what;
    EXPECT_LT(c.loop_length, girth) << what;
    EXPECT_GT(c.loop_length, 2 * M_PI * kRn) << what;
    EXPECT_NEAR(c.slack, c.escape_width - c.loop_length, 1e-12) << what;
    EXPECT_GT(c.slack, 0) << what;
    EXPECT_TRUE(loopEncloses(c, Vec3(0, 0, kNeckZ))) << what;
    for (const Vec3& p : c.hand_loop) EXPECT_NEAR(p.z(), kNeckZ, 2e-3) << what;
    expectReachable(c, g.reach.max_approach_up_deg, 0.0, what);
  }
  // Loose: tightened past the escape width.
  grasp::RopeParams loose;
  loose.rope.play = 1.2;
  grasp::GripperModel lg = g;
  lg.hand = grasp::makeRope(loose);
  const auto lr = grasp::planGrasps(d.mesh, d.plan.rings, Vec3::UnitZ(), 0.0, lg);
  EXPECT_EQ(lr.accepted, 0) << lr.status;
  int too_long = 0;
  for (const auto& c : lr.grasps) {
    if (!isDumbbellNeck(d.plan.rings[c.ring]) || c.reason.rfind("loop too long: ", 0) != 0) continue;
    ++too_long;
    EXPECT_GE(c.loop_length, c.escape_width);
    double loop = 0, width = 0;
    ASSERT_EQ(std::sscanf(c.reason.c_str(), "loop too long: loop %lf m ≥ escape width %lf m", &loop, &width), 2)
        << c.reason;
    EXPECT_NEAR(loop, c.loop_length, 0.001);
    EXPECT_NEAR(width, c.escape_width, 0.001);
  }
  EXPECT_GT(too_long, 0) << lr.status;
}

// The soft hand's closed loop around the same neck is longer than a bulb's
// girth (about 21 cm against 18.8 cm): not a length cage.
TEST(Grasp, SoftHandAroundTheDumbbellNeckIsTooLongToCage) {
  const auto& d = dumbbell();
  const auto res = grasp::planGrasps(d.mesh, d.plan.rings, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(res.accepted, 0) << res.status;
  int too_long = 0;
  for (const auto& c : res.grasps)
    if (isDumbbellNeck(d.plan.rings[c.ring]) && c.reason.rfind("loop too long: ", 0) == 0) {
      ++too_long;
      EXPECT_GT(c.loop_length, 2 * M_PI * kRb);
    }
  EXPECT_GT(too_long, 0) << res.status;
}

// Item 8: nowhere does an accepted grasp approach from below or put the
// wrist (or anything else) under the table.
TEST(Grasp, NoAcceptedGraspApproachesFromBelowOrGoesUnderTheTable) {
  struct Scene {
    std::string name;
    const core::SurfaceMesh* mesh;
    std::vector<rings::PlannedRing> rings;
    double ground;
  };
  std::vector<Scene> scenes{{"wheel", &wheel().mesh, {wheel().ring}, wheel().ground},
                            {"dumbbell", &dumbbell().mesh, dumbbell().plan.rings, 0.0},
                            {"spool", &spool().mesh, spool().plan.rings, 0.0}};
  // A bundled mesh at the size of a toy, its rings from the planner.
  auto soup = core::loadMesh(std::string(ROPECAGE_DATA_DIR) + "/meshes/eight.off").soup;
  const core::BoundingBox box = core::boundingBox(soup.points);
  for (auto& p : soup.points) p = (p - box.min) * (0.12 / (box.max - box.min).maxCoeff());
  const core::SurfaceMesh eight = build(soup);
  scenes.push_back({"eight", &eight, rings::planRings(eight, Vec3::UnitZ()).rings, 0.0});
  int accepted = 0, from_below = 0;
  for (const auto& s : scenes)
    for (const auto& g : {grasp::GripperModel{}, rope()}) {
      const auto res = grasp::planGrasps(*s.mesh, s.rings, Vec3::UnitZ(), s.ground, g);
      from_below += reasons(res)["approach from below"];
      for (const auto& c : res.grasps) {
        if (!c.accepted) continue;
        ++accepted;
        expectReachable(c, g.reach.max_approach_up_deg, s.ground, s.name + " " + g.name);
      }
    }
  EXPECT_GT(accepted, 0);
  EXPECT_GT(from_below, 0);
}

// A steeper cone rejects more; the cone is what decides "from below".
TEST(Grasp, ApproachConeIsConfigurable) {
  const auto& w = wheel();
  grasp::GripperModel g;
  const auto wide = grasp::planGrasps(w.mesh, {w.ring}, Vec3::UnitZ(), w.ground, g);
  g.reach.max_approach_up_deg = -45;  // only from well above
  const auto steep = grasp::planGrasps(w.mesh, {w.ring}, Vec3::UnitZ(), w.ground, g);
  EXPECT_LT(steep.accepted, wide.accepted);
  for (const auto& c : steep.grasps) {
    if (c.accepted) EXPECT_LE(c.approach_up_deg, -45 + 1e-9);
    if (c.approach_up_deg > -45 + 1e-9) EXPECT_EQ(c.reason.rfind("approach from below: ", 0), 0u) << c.reason;
  }
}

// The spool's neck with the soft gripper: accepted around the neck, frames
// in the neck's plane, collision-free by an independent FCL check.
TEST(Grasp, SpoolNeckGraspsAreCollisionFreeLengthCages) {
  const auto& s = spool();
  const grasp::GripperModel gripper;
  const auto res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, gripper);
  ASSERT_GT(res.accepted, 0) << res.status;
  const FclObject fcl_object(s.mesh);
  for (const auto& g : res.grasps) {
    if (!g.accepted) continue;
    const std::string what = "ring " + std::to_string(g.ring) + " sample " + std::to_string(g.sample);
    ASSERT_TRUE(isNeck(s.plan.rings[g.ring])) << what;
    EXPECT_NEAR(g.ring_point.z(), kh / 2, 1e-3) << what;
    EXPECT_NEAR(g.approach.z(), 0, 1e-3) << what << ": the hand frame lies in the neck's plane";
    EXPECT_TRUE(loopEncloses(g, Vec3(0, 0, kh / 2))) << what;
    EXPECT_LT(g.loop_length, 2 * M_PI * kR) << what;
    EXPECT_FALSE(fcl_object.contact(g.parts)) << what;
    if (g.rank >= 0 && g.rank < grasp::GraspOptions{}.clearance_ranks) EXPECT_GT(g.clearance, 0) << what;
    EXPECT_TRUE(g.reason.empty()) << what;
  }
  EXPECT_EQ(res.status.rfind("ok: ", 0), 0u) << res.status;
}

// Ranking: linked cages first, then waists by slack; the best grasps are
// distinct (1 cm / 15°); ranks and scores follow the order.
TEST(Grasp, LinkedFirstThenWaistsBySlackAndTheTopIsDistinct) {
  const auto& s = spool();
  rings::PlannedRing neck;
  for (const auto& ring : s.plan.rings)
    if (isNeck(ring)) neck = ring;
  ASSERT_FALSE(neck.points.empty());
  rings::PlannedRing narrow = neck, wide = neck, linked = neck;
  narrow.cage = wide.cage = rings::CageKind::Waist;
  // The soft hand's loop around the neck is about 0.248 m, the flanges' girth 0.283 m.
  narrow.caging.escape_margin = 0.255 - neck.length;  // W = 0.255 m
  narrow.caging.sides[0].margin = narrow.caging.sides[1].margin = 1;
  wide.caging.escape_margin = 0.28 - neck.length;     // W = 0.28 m
  wide.caging.sides[0].margin = wide.caging.sides[1].margin = 1;
  linked.cage = rings::CageKind::Linked;
  linked.initial_length = neck.length;  // no shrinkage: still first
  grasp::GripperModel gripper;
  gripper.ranking.nms_distance = 0;  // first without suppression: every accepted grasp is ranked
  auto res = grasp::planGrasps(s.mesh, {narrow, wide, linked}, Vec3::UnitZ(), 0.0, gripper);
  ASSERT_EQ(res.accepted, 3 * 32) << res.status;
  ASSERT_EQ(res.distinct, 3 * 32);
  for (int i = 0; i < res.distinct; ++i) {
    const auto& g = res.grasps[i];
    EXPECT_EQ(g.rank, i);
    EXPECT_EQ(g.ring, i < 32 ? 2 : i < 64 ? 1 : 0) << "linked, then the wider waist, then the narrow one";
    EXPECT_DOUBLE_EQ(g.score, static_cast<double>(res.distinct - i) / res.distinct);
  }
  // Slack is W − loop: the wide waist's grasps have 2.5 cm more.
  double slack[3] = {0, 0, 0};
  for (const auto& g : res.grasps) slack[g.ring] = g.slack;
  EXPECT_NEAR(slack[1] - slack[0], 0.025, 1e-3);
  EXPECT_TRUE(std::isinf(slack[2]));
  // With suppression (1 cm / 15°): the copies on the waists duplicate the linked grasps, and
  // neighbouring samples (4 mm, 11° apart) duplicate each other; the kept ones are distinct.
  gripper.ranking = grasp::RankingOptions{};
  res = grasp::planGrasps(s.mesh, {narrow, wide, linked}, Vec3::UnitZ(), 0.0, gripper);
  ASSERT_EQ(res.accepted, 3 * 32);
  ASSERT_GT(res.distinct, 5);
  ASSERT_LT(res.distinct, 32);
  auto angle = [](const grasp::Grasp& a, const grasp::Grasp& b) {
    return 2 * std::acos(std::min(1.0, std::abs(a.quaternion.dot(b.quaternion)))) * 180 / M_PI;
  };
  for (int i = 0; i < res.distinct; ++i) {
    const auto& g = res.grasps[i];
    EXPECT_EQ(g.rank, i);
    EXPECT_EQ(g.ring, 2);
    for (int j = 0; j < i; ++j) {
      const auto& h = res.grasps[j];
      EXPECT_TRUE((g.position - h.position).norm() >= 0.01 || angle(g, h) >= 15 - 1e-9) << "ranks " << j << ", " << i;
    }
  }
  for (size_t i = res.distinct; i < res.grasps.size(); ++i) {
    const auto& g = res.grasps[i];
    ASSERT_TRUE(g.accepted);
    EXPECT_EQ(g.rank, -1);
    EXPECT_EQ(g.score, 0);
    ASSERT_GE(g.suppressed_by, 0);
    const auto& h = res.grasps[g.suppressed_by];
    ASSERT_EQ(h.rank, g.suppressed_by);
    EXPECT_LT((g.position - h.position).norm(), 0.01);
    EXPECT_LT(angle(g, h), 15);
  }
}

// Item 6: rings that are no cage get no grasp, and every ring says why.
TEST(Grasp, EveryRingSaysWhatBecameOfIt) {
  const auto& s = spool();
  std::vector<rings::PlannedRing> input = s.plan.rings;
  rings::PlannedRing none = input.front();
  none.cage = rings::CageKind::None;
  none.cage_reason = "non-separating but unlinked";
  rings::PlannedRing dot;
  for (int i = 0; i < 5; ++i) {
    dot.points.push_back(rings::vertexPoint(s.mesh, 7));
    dot.normals.push_back(Vec3::UnitX());
  }
  dot.cage = rings::CageKind::Linked;
  input.push_back(none);
  input.push_back(dot);
  grasp::SoftTwoFingerParams p;
  p.finger.max_opening = 0.03;  // nothing fits: the neck needs 4 cm
  p.palm.y = 0.05;
  const auto res = grasp::planGrasps(s.mesh, input, Vec3::UnitZ(), 0.0, soft(p));
  EXPECT_EQ(res.accepted, 0);
  ASSERT_EQ(res.rings.size(), input.size());
  const size_t n = input.size();
  EXPECT_EQ(res.rings[n - 2].candidates, 0);
  std::ostringstream length;
  length << std::setprecision(3) << none.length;
  EXPECT_EQ(res.rings[n - 2].line,
            "ring " + std::to_string(n - 2) + " (none, " + length.str() + " m): no grasp: non-separating but unlinked");
  EXPECT_EQ(res.rings[n - 1].line, "ring " + std::to_string(n - 1) +
                                       " (linked, 0 m): no grasp: degenerate ring: all 5 points coincide (length 0)");
  for (const auto& g : res.grasps) EXPECT_LT(g.ring, static_cast<int>(n - 2)) << "no candidates on those two";
  for (size_t i = 0; i + 2 < n; ++i) {
    if (!isNeck(input[i])) continue;
    EXPECT_EQ(res.rings[i].candidates, 32);
    EXPECT_NE(res.rings[i].line.find("0 of 32 accepted: 32 gripper cannot close (e.g. needs opening 0.04 m > "
                                     "max_opening 0.03 m)"),
              std::string::npos)
        << res.rings[i].line;
  }
  EXPECT_EQ(res.status.rfind("no grasp accepted: ", 0), 0u) << res.status;
  EXPECT_NE(res.status.find("1 ring no cage, 1 degenerate ring"), std::string::npos) << res.status;
}

// A ring that was never classified (as rings arrive in a ring_t today) is
// classified by the ring planner's rule on its caging data, and says so.
TEST(Grasp, EmptyRingListGivesAnEmptyValidResult) {
  const auto& s = spool();
  const auto res = grasp::planGrasps(s.mesh, {}, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_TRUE(res.grasps.empty());
  EXPECT_TRUE(res.rings.empty());
  EXPECT_EQ(res.accepted, 0);
  EXPECT_EQ(res.status, "no rings: nothing to grasp");
  const grasp::GraspPlanner planner(s.mesh, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(planner.plan({}).status, "no rings: nothing to grasp");
}

TEST(Grasp, StatefulPlannerIsReusableAndDeterministic) {
  const auto& s = spool();
  const grasp::GraspPlanner planner(s.mesh, Vec3::UnitZ(), 0.0, rope());
  const auto a = planner.plan(s.plan.rings), b = planner.plan(s.plan.rings);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].ring, b.grasps[i].ring);
    EXPECT_EQ(a.grasps[i].sample, b.grasps[i].sample);
    EXPECT_EQ(a.grasps[i].rank, b.grasps[i].rank);
    EXPECT_EQ(a.grasps[i].reason, b.grasps[i].reason);
    EXPECT_EQ(a.grasps[i].position, b.grasps[i].position);
    EXPECT_EQ(a.grasps[i].hand_loop, b.grasps[i].hand_loop);
  }
  const auto one = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, rope());
  EXPECT_EQ(one.timings.steps.front().first, "checker");
  EXPECT_EQ(one.accepted, a.accepted);
}

TEST(Grasp, RejectsBadArguments) {
  const auto& s = spool();
  auto message = [&](const Vec3& up, double ground, const grasp::GripperModel& g, const grasp::GraspOptions& o) {
    try {
      grasp::planGrasps(s.mesh, s.plan.rings, up, ground, g, o);
    } catch (const core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const grasp::GripperModel g;
  const grasp::GraspOptions o;
  EXPECT_EQ(message(Vec3::Zero(), 0, g, o), "grasp: up must be a finite, non-zero vector");
  EXPECT_EQ(message(Vec3::UnitZ(), NAN, g, o), "grasp: ground height must be finite");
  grasp::GripperModel bad = g;
  bad.placement.samples_per_ring = 2;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, bad, o), "gripper: 'placement.samples_per_ring' must be in [3, 1024] (got 2)");
  bad = g;
  bad.hand = nullptr;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, bad, o), "gripper: no hand model");
  grasp::GraspOptions bo;
  bo.sweep_levels = 0;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, g, bo), "grasp.sweep_levels must be in [1, 256] (got 0)");
  bo = {};
  bo.alternates = 65;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, g, bo), "grasp.alternates must be in [0, 64] (got 65)");
  bo = {};
  bo.collision_checker = "bullet";
  EXPECT_EQ(message(Vec3::UnitZ(), 0, g, bo),
            "collision_checker: unknown back-end 'bullet' (known: fcl (from " + core::inTreePluginDir() +
                "/ropecage_fcl_checker.so))");
}

// The checker's fast BVH fit must not change any FCL answer: random hand
// placements around real and analytic meshes, collision and clearance
// compared with FCL's default fitter.
TEST(Grasp, FastBvhFitGivesFclsAnswers) {
  const std::string dir = std::string(ROPECAGE_DATA_DIR) + "/meshes/";
  std::vector<core::SurfaceMesh> meshes;
  meshes.push_back(spool().mesh);
  for (const std::string name : {"elephant", "eight"}) {
    auto soup = core::loadMesh(dir + name + ".off").soup;
    for (auto& p : soup.points) p *= 0.25;  // toy size, so the gripper is of the object's scale
    meshes.push_back(build(soup));
  }
  const grasp::GripperModel gripper;
  grasp::CollisionOptions fcl_fit;
  fcl_fit.fast_bvh_fit = false;
  const grasp::TablePlane table{Vec3::UnitZ(), -1e3};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int collisions = 0, checked = 0;
  grasp::RingOutline ring;
  for (int k = 0; k < 16; ++k) ring.points.push_back(Vec2(0.015 - 0.015 * std::cos(k * M_PI / 8), 0.015 * std::sin(k * M_PI / 8)));
  ring.depth = 0.03;
  ring.v_min = -0.015;
  ring.v_max = 0.015;
  const grasp::Closure closure = gripper.hand->close(ring, 0.005, NAN);
  ASSERT_EQ(closure.failure, "");
  for (const auto& m : meshes) {
    const auto fast = grasp::makeCollisionChecker("fcl", m, table, {});
    const auto ref = grasp::makeCollisionChecker("fcl", m, table, fcl_fit);
    std::uniform_int_distribution<int> vertex(0, m.numVertices() - 1);
    const auto normals = m.vertexNormals();
    for (int k = 0; k < 150; ++k) {
      const int v = vertex(rng);
      const Vec3 anchor = m.position(v) + 0.01 * Vec3(U(rng), U(rng), U(rng)) + (0.05 + 0.05 * U(rng)) * normals[v];
      const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      std::vector<grasp::Part> parts;
      for (const auto& p : closure.parts) parts.push_back(grasp::transformed(p, anchor, R));
      const bool c = ref->firstObjectContact(parts) >= 0;
      ASSERT_EQ(fast->firstObjectContact(parts) >= 0, c) << "placement " << k;
      collisions += c;
      ++checked;
      if (!c) EXPECT_NEAR(fast->objectClearance(parts), ref->objectClearance(parts), 2e-4) << "placement " << k;
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(collisions, checked / 10);
  EXPECT_LT(collisions, checked - checked / 10);
}

// A ring that cages nothing gets no candidate, whatever its geometry: its
// summary says why (its reason, or "not a cage").
TEST(Grasp, RingsThatCageNothingGetNoGrasps) {
  const auto& s = spool();
  rings::PlannedRing neck;
  for (const auto& ring : s.plan.rings)
    if (isNeck(ring)) neck = ring;
  ASSERT_EQ(neck.cage, rings::CageKind::Waist);
  rings::PlannedRing none = neck;
  none.cage = rings::CageKind::None;
  none.cage_reason.clear();
  auto res = grasp::planGrasps(s.mesh, {none}, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(res.grasps.size(), 0u);
  ASSERT_EQ(res.rings.size(), 1u);
  EXPECT_NE(res.rings[0].line.find("no grasp: not a cage"), std::string::npos) << res.rings[0].line;
  none.cage_reason = "separating with no escape margin";
  res = grasp::planGrasps(s.mesh, {none}, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(res.grasps.size(), 0u);
  EXPECT_NE(res.rings[0].line.find("no grasp: separating with no escape margin"), std::string::npos) << res.rings[0].line;
}

// A cage whose shortest ring no hand can reach (the wheel's meridian at its
// bottom, against the table) gets its grasps from an alternate of the same
// cage (the meridian at the top), and says so; with alternates off it gets none.
TEST(Grasp, AnUnreachableRingFallsBackToAnAlternateOfItsCage) {
  const auto& w = wheel();
  rings::PlannedRing bottom = w.ring;
  bottom.points.clear();
  bottom.normals.clear();
  const auto vn = w.mesh.vertexNormals();
  for (int j = 0; j < 32; ++j) {  // major angle 0: the bottom of the wheel, touching the table
    bottom.points.push_back(rings::vertexPoint(w.mesh, j));
    bottom.normals.push_back(-vn[j]);
  }
  bottom.alternates = {w.ring};
  const grasp::GripperModel gripper;
  grasp::GraspOptions off;
  off.alternates = 0;
  const auto none = grasp::planGrasps(w.mesh, {bottom}, Vec3::UnitZ(), w.ground, gripper, off);
  EXPECT_EQ(none.accepted, 0) << none.status;
  EXPECT_EQ(none.grasps.size(), 32u);
  EXPECT_EQ(none.rings[0].alternates_tried, 0);

  const auto res = grasp::planGrasps(w.mesh, {bottom}, Vec3::UnitZ(), w.ground, gripper);
  ASSERT_GT(res.accepted, 0) << res.status << "\n" << res.rings[0].line;
  EXPECT_EQ(res.grasps.size(), 64u);  // the ring's 32 candidates, then the alternate's
  EXPECT_EQ(res.rings[0].alternates_tried, 1);
  EXPECT_EQ(res.rings[0].candidates, 64);
  EXPECT_NE(res.rings[0].line.find(" accepted (1 alternate tried)"), std::string::npos) << res.rings[0].line;
  for (const auto& g : res.grasps) {
    EXPECT_EQ(g.ring, 0);
    if (!g.accepted) continue;
    EXPECT_EQ(g.alternate, 0);  // only the top meridian is reachable
    EXPECT_GT(g.ring_point.z(), 0.0);
    expectReachable(g, gripper.reach.max_approach_up_deg, w.ground, "sample " + std::to_string(g.sample));
  }
}
