#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "ropecage/core/io.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/grasp/planner.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

core::SurfaceMesh build(const core::TriangleSoup& s) { return core::SurfaceMesh(s.points, s.triangles); }

/// Generalised winding number of a closed, outward-oriented mesh at q (1 inside, 0 outside).
double windingNumber(const core::SurfaceMesh& m, const Vec3& q) {
  double w = 0;
  for (const auto& f : m.faces()) {
    const Vec3 a = m.position(f[0]) - q, b = m.position(f[1]) - q, c = m.position(f[2]) - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return w / (4 * M_PI);
}

/// Independent FCL check: does any gripper box touch the mesh?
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
  bool contact(const std::vector<grasp::OrientedBox>& boxes) const {
    for (const auto& b : boxes) {
      fcl::Boxd box(b.size);
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = b.rotation;
      tf.translation() = b.centre;
      fcl::CollisionRequestd req(1, true);
      fcl::CollisionResultd res;
      fcl::collide(&model_, fcl::Transform3d::Identity(), &box, tf, req, res);
      if (res.isCollision()) return true;
    }
    return false;
  }

 private:
  fcl::BVHModel<fcl::OBBRSSd> model_;
};

// A spool sized for the default gripper: neck radius 2 cm (diameter 4 cm <
// tau_f = 6 cm; opening 5 cm <= 8 cm), flanges 4.5 cm, 20 cm tall so that the
// 4 cm palm fits between the flanges.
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

TEST(Grasp, SpoolGraspsAreAtTheNeckAndCollisionFree) {
  const auto& s = spool();
  ASSERT_GE(s.plan.rings.size(), 1u);
  const grasp::GripperModel gripper;
  const auto res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, gripper);
  ASSERT_GT(res.accepted, 0) << res.status;
  const grasp::GraspPlanner planner(s.mesh, Vec3::UnitZ(), 0.0, gripper);
  const FclObject fcl_object(s.mesh);
  int at_neck = 0;
  for (const auto& g : res.grasps) {
    if (!g.accepted) continue;
    const auto& ring = s.plan.rings[g.ring];
    ASSERT_TRUE(isNeck(ring)) << "accepted grasp on a ring of length " << ring.length;
    ++at_neck;
    // p_r on the neck circle.
    EXPECT_NEAR(g.ring_point.z(), kh / 2, 1e-3);
    EXPECT_NEAR(std::hypot(g.ring_point.x(), g.ring_point.y()), kr, 1e-3);
    // Fingertip gap smaller than the neck's diameter along y_p (the circle's
    // extent along y_p is 2r times the length of y_p projected on its plane).
    const Vec3 y = g.rotation.col(1);
    const double neck_extent = 2 * kr * std::hypot(y.x(), y.y());
    const double gap = std::abs((g.fingertips[0] - g.fingertips[1]).dot(y));
    EXPECT_LT(gap, neck_extent);
    EXPECT_NEAR(gap, g.tip_gap, 1e-12);
    // The hand is tau_g from the ring point, outside the mesh.
    EXPECT_NEAR((g.position - g.ring_point).norm(), gripper.thresholds.tau_g, 1e-12);
    EXPECT_LT(windingNumber(s.mesh, g.position), 0.5);
    EXPECT_LT(windingNumber(s.mesh, g.fingertips[0]), 0.5);
    EXPECT_LT(windingNumber(s.mesh, g.fingertips[1]), 0.5);
    // No contact: independent FCL query, the planner's own query, clearance > 0.
    EXPECT_FALSE(fcl_object.contact(grasp::gripperBoxes(gripper, g)));
    EXPECT_FALSE(planner.collidesWithObject(g));
    EXPECT_FALSE(planner.collidesWithTable(g));
    EXPECT_GT(g.clearance, 0);
    EXPECT_NEAR(g.clearance, planner.clearance(g), 1e-12);
    EXPECT_TRUE(g.reason.empty());
  }
  EXPECT_EQ(at_neck, res.accepted);
  // The neck is round and the gripper fits: every sample of the neck ring is a grasp.
  int neck_rings = 0;
  for (const auto& ring : s.plan.rings) neck_rings += isNeck(ring);
  EXPECT_EQ(res.accepted, neck_rings * gripper.thresholds.samples_per_ring) << res.status;
  EXPECT_EQ(res.status.rfind("ok: ", 0), 0u) << res.status;
  // Accepted first, best first.
  for (size_t i = 1; i < res.grasps.size(); ++i) {
    EXPECT_GE(res.grasps[i - 1].accepted, res.grasps[i].accepted);
    if (res.grasps[i - 1].accepted == res.grasps[i].accepted) EXPECT_GE(res.grasps[i - 1].score, res.grasps[i].score);
  }
}

TEST(Grasp, FingersWiderThanTheFlangeGapCollideWithTheObject) {
  const auto& s = spool();
  grasp::GripperModel wide;
  wide.finger.width = 0.18;  // the flanges are 20 cm apart at the rims, but 4 cm out from the neck only near them
  const auto res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, wide);
  ASSERT_FALSE(res.grasps.empty());
  EXPECT_EQ(res.accepted, 0);
  for (const auto& g : res.grasps) {
    EXPECT_FALSE(g.accepted);
    EXPECT_EQ(g.reason, "object collision") << "ring " << g.ring << " sample " << g.sample;
    EXPECT_EQ(g.clearance, 0);
    EXPECT_EQ(g.score, 0);
  }
  EXPECT_EQ(res.status.rfind("no grasp accepted: ", 0), 0u) << res.status;
  EXPECT_NE(res.status.find("object collision"), std::string::npos) << res.status;
}

TEST(Grasp, CagingFailuresSayWhichTestFailed) {
  const auto& s = spool();
  int neck_candidates = 0;
  grasp::GripperModel narrow;
  narrow.finger.max_opening = 0.04;  // the neck needs 2r + 2 tau_g = 0.05
  auto res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, narrow);
  for (const auto& g : res.grasps)
    if (isNeck(s.plan.rings[g.ring])) {
      ++neck_candidates;
      EXPECT_EQ(g.reason, "not caging: needs opening 0.05 > max_opening 0.04");
      EXPECT_TRUE(std::isnan(g.clearance));
    }
  EXPECT_EQ(neck_candidates, narrow.thresholds.samples_per_ring);
  grasp::GripperModel stiff;
  stiff.finger.curl = 0.02;  // fingertips travel (0.08 + 0.01)/2 - (r - tau_tip) = 0.03
  res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, stiff);
  for (const auto& g : res.grasps)
    if (isNeck(s.plan.rings[g.ring])) EXPECT_EQ(g.reason, "not caging: fingertips must curl 0.03 > curl 0.02");
  grasp::GripperModel shallow;
  shallow.thresholds.tau_f = 0.03;  // the neck is 4 cm deep: the fingertips close inside it
  res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, shallow);
  for (const auto& g : res.grasps)
    if (isNeck(s.plan.rings[g.ring]))
      EXPECT_EQ(g.reason.rfind("not caging: ring not inside the closed fingers: ", 0), 0u) << g.reason;
  grasp::GripperModel wide_tips;
  wide_tips.thresholds.tau_tip = 0.05;  // >= the ring's extent 0.04: gap |0.04 - 0.1| = 0.06
  res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, wide_tips);
  for (const auto& g : res.grasps) {
    if (!isNeck(s.plan.rings[g.ring])) continue;
    EXPECT_NEAR(g.ring_extent, 2 * kr, 1e-3);
    EXPECT_EQ(g.reason.rfind("not caging: fingertip gap 0.06 >= ring extent 0.04", 0), 0u) << g.reason;
  }
  grasp::GripperModel short_fingers;
  short_fingers.finger.length = 0.07;  // needs tau_g + tau_f + (sqrt 2 - 1)·0.03 = 0.0774
  res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, short_fingers);
  for (const auto& g : res.grasps)
    if (isNeck(s.plan.rings[g.ring])) EXPECT_EQ(g.reason, "not caging: fingers need length 0.0774 > finger.length 0.07");
}

// An upright torus (a wheel) with the ring around its tube at the very
// bottom: the sample at the contact point with the ground approaches from
// below, so the palm is under the ground plane.
TEST(Grasp, HandBelowTheGroundIsATableCollision) {
  const double R = 0.1, r = 0.015;
  const int nv = 32;
  const auto mesh = build(core::shapes::torus(R, r, 96, nv, Vec3::UnitX()));
  // Major angle 0 points along -z: vertices 0..nv-1 form the tube circle in the
  // plane y = 0 at the bottom of the wheel; vertex 0 is the lowest point.
  const auto vn = mesh.vertexNormals();
  rings::PlannedRing ring;
  for (int j = 0; j < nv; ++j) {
    ring.points.push_back(rings::vertexPoint(mesh, j));
    ring.normals.push_back(-vn[j]);
    ASSERT_NEAR(mesh.position(j).y(), 0.0, 1e-12);
  }
  ring.length = ring.initial_length = rings::closedLength(ring.points);
  ring.caging.separating = false;
  ring.caging.escape_margin = std::numeric_limits<double>::infinity();
  const double ground = -(R + r);
  ASSERT_NEAR(mesh.position(0).z(), ground, 1e-12);
  const grasp::GripperModel gripper;
  const auto res = grasp::planGrasps(mesh, {ring}, Vec3::UnitZ(), ground, gripper);
  ASSERT_EQ(res.grasps.size(), static_cast<size_t>(gripper.thresholds.samples_per_ring));
  const grasp::GraspPlanner planner(mesh, Vec3::UnitZ(), ground, gripper);
  int table = 0;
  for (const auto& g : res.grasps) {
    if (g.sample == 0) {
      EXPECT_LT(g.position.z(), ground);  // approaching from below
      EXPECT_EQ(g.reason, "table collision");
    }
    if (g.reason == "table collision") {
      ++table;
      EXPECT_TRUE(planner.collidesWithTable(g));
      EXPECT_TRUE(std::isnan(g.clearance));
    }
    // Everything whose lowest gripper box corner is above the ground is not a table collision.
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& b : grasp::gripperBoxes(gripper, g))
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner = b.centre + b.rotation * (0.5 * b.size.cwiseProduct(
                                                                 Vec3(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1)));
        lowest = std::min(lowest, corner.z());
      }
    if (lowest > ground + 1e-9) EXPECT_NE(g.reason, "table collision") << "sample " << g.sample;
    if (lowest < ground - 1e-9 && g.reason.rfind("not caging", 0) != 0)
      EXPECT_EQ(g.reason, "table collision") << "sample " << g.sample;
  }
  EXPECT_GE(table, 1);
  EXPECT_NE(res.status.find("table collision"), std::string::npos) << res.status;
  // The same ring with the support plane 10 cm lower: no table collision at all.
  const auto lower = grasp::planGrasps(mesh, {ring}, Vec3::UnitZ(), ground - 0.1, gripper);
  for (const auto& g : lower.grasps) EXPECT_NE(g.reason, "table collision") << "sample " << g.sample;
  EXPECT_GT(lower.accepted, 0) << lower.status;
}

TEST(Grasp, EmptyRingListGivesAnEmptyValidResult) {
  const auto& s = spool();
  const auto res = grasp::planGrasps(s.mesh, {}, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_TRUE(res.grasps.empty());
  EXPECT_EQ(res.accepted, 0);
  EXPECT_EQ(res.status, "no rings: nothing to grasp");
  const grasp::GraspPlanner planner(s.mesh, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(planner.plan({}).status, "no rings: nothing to grasp");
}

TEST(Grasp, DegenerateRingIsRejectedWithAMessage) {
  const auto& s = spool();
  rings::PlannedRing dot;
  for (int i = 0; i < 5; ++i) {
    rings::SurfacePoint p = rings::vertexPoint(s.mesh, 7);
    dot.points.push_back(p);
    dot.normals.push_back(Vec3::UnitX());
  }
  auto res = grasp::planGrasps(s.mesh, {dot}, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  ASSERT_EQ(res.grasps.size(), 1u);
  EXPECT_EQ(res.grasps[0].ring, 0);
  EXPECT_EQ(res.grasps[0].sample, -1);
  EXPECT_FALSE(res.grasps[0].accepted);
  EXPECT_EQ(res.grasps[0].reason, "degenerate ring: all 5 points coincide (length 0)");
  EXPECT_EQ(res.status, "no grasp accepted: 1 candidate rejected (1 degenerate ring)");
  // Next to a good ring: the good one is still planned, the bad ones are listed last.
  std::vector<rings::PlannedRing> mixed = s.plan.rings;
  mixed.insert(mixed.begin(), dot);
  rings::PlannedRing inconsistent = s.plan.rings[0];
  inconsistent.normals.pop_back();
  mixed.push_back(inconsistent);
  res = grasp::planGrasps(s.mesh, mixed, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_GT(res.accepted, 0);
  EXPECT_EQ(res.grasps.back().sample, -1);
  int bad = 0;
  for (const auto& g : res.grasps) {
    if (g.ring == 0) EXPECT_EQ(g.reason, "degenerate ring: all 5 points coincide (length 0)");
    if (g.ring == static_cast<int>(mixed.size()) - 1)
      EXPECT_EQ(g.reason.rfind("bad ring: ", 0), 0u) << g.reason;
    bad += g.sample == -1;
  }
  EXPECT_EQ(bad, 2);
}

TEST(Grasp, NonSeparatingRingsRankFirstAndScoresFollowTheFormula) {
  const auto& s = spool();
  ASSERT_FALSE(s.plan.rings.empty());
  rings::PlannedRing neck;
  for (const auto& ring : s.plan.rings)
    if (isNeck(ring)) neck = ring;
  ASSERT_FALSE(neck.points.empty());
  // Three copies of the neck ring with made-up caging data and lengths.
  rings::PlannedRing weak = neck, strong = neck, handle = neck;
  weak.initial_length = neck.length + 0.10;  // shrank the most
  weak.caging.separating = true;
  weak.caging.escape_margin = 0.01;
  strong.initial_length = neck.length + 0.05;
  strong.caging.separating = true;
  strong.caging.escape_margin = 0.5;
  handle.initial_length = neck.length + 0.01;
  handle.caging.separating = false;
  handle.caging.escape_margin = std::numeric_limits<double>::infinity();
  const grasp::GripperModel gripper;
  const auto res = grasp::planGrasps(s.mesh, {weak, strong, handle}, Vec3::UnitZ(), 0.0, gripper);
  const int S = gripper.thresholds.samples_per_ring;
  ASSERT_EQ(res.accepted, 3 * S) << res.status;
  for (int i = 0; i < S; ++i) EXPECT_EQ(res.grasps[i].ring, 2) << "non-separating ring first";
  const double L = neck.length;
  const double expect_ring[3] = {1.0 + 0.01 / (0.01 + L), 0.5 + 0.5 / (0.5 + L), 3.0 + 0.1};
  for (const auto& g : res.grasps) {
    const double c = std::min(g.clearance / gripper.thresholds.tau_g, 1.0);
    EXPECT_NEAR(g.score, expect_ring[g.ring] + 0.1 * c, 1e-8) << g.ring;
  }
  // strong (margin) beats weak (shrink) with the default weights: 0.5 + 0.80 > 1 + 0.07.
  EXPECT_EQ(res.grasps[S].ring, 1);
  EXPECT_EQ(res.grasps[2 * S].ring, 0);
}

TEST(Grasp, StatefulPlannerIsReusableAndDeterministic) {
  const auto& s = spool();
  const grasp::GraspPlanner planner(s.mesh, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  const auto a = planner.plan(s.plan.rings), b = planner.plan(s.plan.rings);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].ring, b.grasps[i].ring);
    EXPECT_EQ(a.grasps[i].sample, b.grasps[i].sample);
    EXPECT_EQ(a.grasps[i].score, b.grasps[i].score);
    EXPECT_EQ(a.grasps[i].position, b.grasps[i].position);
  }
  EXPECT_GE(planner.bvhBuildMs(), 0.0);
  const auto one = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, grasp::GripperModel{});
  EXPECT_EQ(one.timings.steps.front().first, "bvh");
  EXPECT_EQ(one.accepted, a.accepted);
}

TEST(Grasp, RopeCagesTheSpoolNeck) {
  const auto& s = spool();
  const auto rope = grasp::loadGripper(std::string(ROPECAGE_CONFIG_DIR) + "/gripper/rope.yaml");
  const auto res = grasp::planGrasps(s.mesh, s.plan.rings, Vec3::UnitZ(), 0.0, rope);
  EXPECT_GT(res.accepted, 0) << res.status;
  for (const auto& g : res.grasps)
    if (g.accepted) EXPECT_TRUE(isNeck(s.plan.rings[g.ring]));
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
  bad.thresholds.tau_f = 0.1;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, bad, o),
            "gripper: 'thresholds.tau_f' (0.1) must be smaller than 'finger.length' (0.09)");
  grasp::GraspOptions bo;
  bo.clearance_weight = -1;
  EXPECT_EQ(message(Vec3::UnitZ(), 0, g, bo), "grasp.clearance_weight must be finite and >= 0 (got -1)");
}

// The planner's fast BVH fit must not change any FCL answer: random gripper
// placements around real and analytic meshes, collision and clearance compared
// with FCL's default fitter.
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
  grasp::GraspOptions fcl_fit;
  fcl_fit.fast_bvh_fit = false;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int collisions = 0, checked = 0;
  for (const auto& m : meshes) {
    const grasp::GraspPlanner fast(m, Vec3::UnitZ(), -1e3, gripper);
    const grasp::GraspPlanner ref(m, Vec3::UnitZ(), -1e3, gripper, fcl_fit);
    std::uniform_int_distribution<int> vertex(0, m.numVertices() - 1);
    const auto normals = m.vertexNormals();
    for (int k = 0; k < 150; ++k) {
      grasp::Grasp g;
      const int v = vertex(rng);
      const Vec3 anchor = m.position(v) + 0.01 * Vec3(U(rng), U(rng), U(rng)) + (0.05 + 0.05 * U(rng)) * normals[v];
      g.rotation = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
      const Vec3 x = g.rotation.col(0), y = g.rotation.col(1);
      g.position = anchor - 0.005 * x;
      for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? 1 : -1;
        g.finger_bases[i] = g.position + side * 0.045 * y;
        g.knuckles[i] = anchor + 0.03 * x + side * 0.045 * y;
        g.fingertips[i] = anchor + 0.06 * x + side * 0.015 * y;
      }
      const bool c = ref.collidesWithObject(g);
      ASSERT_EQ(fast.collidesWithObject(g), c) << "placement " << k;
      collisions += c;
      ++checked;
      if (!c) EXPECT_NEAR(fast.clearance(g), ref.clearance(g), 1e-9) << "placement " << k;
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(collisions, checked / 10);
  EXPECT_LT(collisions, checked - checked / 10);
}
