#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/io.hpp"
#include "ropecage/grasp/frame.hpp"
#include "ropecage/grasp/planner.hpp"

using namespace ropecage;
using core::Vec3;

namespace {

rings::PlannedRing makeRing(const std::vector<Vec3>& pts, const std::vector<Vec3>& normals) {
  rings::PlannedRing r;
  for (const Vec3& p : pts) {
    rings::SurfacePoint s;
    s.position = p;
    r.points.push_back(s);
  }
  r.normals = normals;
  r.length = r.initial_length = rings::closedLength(r.points);
  return r;
}

void expectRightHandedOrthonormal(const Eigen::Matrix3d& R, const std::string& what) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9) << what;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-9) << what;
  EXPECT_LT((R.col(0).cross(R.col(1)) - R.col(2)).norm(), 1e-9) << what;
}

}  // namespace

TEST(Sampling, EvenByArcLengthWithRenormalisedNormals) {
  // Unit square in the xy-plane, normals pointing inwards at the corners.
  const std::vector<Vec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const Vec3 c(0.5, 0.5, 0);
  std::vector<Vec3> n;
  for (const Vec3& p : pts) n.push_back(3.0 * (c - p));  // not unit: sampleRing normalises
  const auto s = grasp::sampleRing(makeRing(pts, n), 8);
  ASSERT_EQ(s.size(), 8u);
  for (int k = 0; k < 8; ++k) {
    const int e = k / 2;
    const Vec3 a = pts[e], b = pts[(e + 1) % 4];
    const Vec3 expect = k % 2 == 0 ? a : Vec3(0.5 * (a + b));
    EXPECT_LT((s[k].position - expect).norm(), 1e-12) << k;
    EXPECT_NEAR(s[k].normal.norm(), 1.0, 1e-12);
    const Vec3 na = (c - a).normalized(), nb = (c - b).normalized();
    const Vec3 en = k % 2 == 0 ? na : Vec3((na + nb).normalized());
    EXPECT_LT((s[k].normal - en).norm(), 1e-12) << k;
    EXPECT_LT((s[k].tangent - (b - a).normalized()).norm(), 1e-12) << k;
  }
  // Three samples: 4/3 apart along the perimeter of 4.
  const auto s3 = grasp::sampleRing(makeRing(pts, n), 3);
  EXPECT_LT((s3[1].position - Vec3(1, 1.0 / 3, 0)).norm(), 1e-12);
  EXPECT_LT((s3[2].position - Vec3(1.0 / 3, 1, 0)).norm(), 1e-12);
}

TEST(Sampling, DefectsAreReportedNotCrashed) {
  const Vec3 p(1, 2, 3);
  EXPECT_EQ(grasp::ringDefect(makeRing({p, p, p}, {Vec3::UnitX(), Vec3::UnitX(), Vec3::UnitX()}), 0),
            "degenerate ring: all 3 points coincide (length 0)");
  EXPECT_EQ(grasp::ringDefect(makeRing({p, p + Vec3::UnitX()}, {Vec3::UnitY()}), 0), "bad ring: 2 points but 1 normals");
  EXPECT_EQ(grasp::ringDefect(makeRing({p}, {Vec3::UnitY()}), 0), "bad ring: 1 point (need at least 2)");
  EXPECT_EQ(grasp::ringDefect(makeRing({p, p + Vec3::UnitX()}, {Vec3::UnitY(), Vec3::Zero()}), 0),
            "bad ring: zero normal at point 1");
  EXPECT_EQ(grasp::ringDefect(makeRing({p, Vec3(NAN, 0, 0)}, {Vec3::UnitY(), Vec3::UnitY()}), 0),
            "bad ring: non-finite position at point 1");
  EXPECT_THROW(grasp::sampleRing(makeRing({p, p}, {Vec3::UnitX(), Vec3::UnitX()}), 4), core::InputError);
}

TEST(HandFrame, FollowsAlgorithm1) {
  // Circle in the xy-plane travelled counter-clockwise, inward normals.
  const double a = 0.3, b = 0.5;
  const Vec3 n_r = -Vec3(std::cos(a), std::sin(a), 0), n_next = -Vec3(std::cos(b), std::sin(b), 0);
  const auto f = grasp::handFrame(n_r, n_next, Vec3(-std::sin(a), std::cos(a), 0));
  EXPECT_FALSE(f.degenerate);
  expectRightHandedOrthonormal(f.rotation, "circle");
  EXPECT_LT((f.rotation.col(0) - n_r).norm(), 1e-12);
  EXPECT_LT((f.rotation.col(2) - n_next.cross(n_r).normalized()).norm(), 1e-12);
  EXPECT_LT((f.rotation.col(2) - (-Vec3::UnitZ())).norm(), 1e-12);
  // y_p runs along the ring (here in its direction of travel).
  EXPECT_LT((f.rotation.col(1) - Vec3(-std::sin(a), std::cos(a), 0)).norm(), 1e-12);
}

TEST(HandFrame, ParallelNormalsUseTheTangent) {
  const Vec3 n(0, 0, -1), t = Vec3(1, 0, 0.2).normalized();  // t not orthogonal to n: it is projected
  const auto f = grasp::handFrame(n, n, t);
  EXPECT_TRUE(f.degenerate);
  expectRightHandedOrthonormal(f.rotation, "parallel");
  EXPECT_LT((f.rotation.col(0) - n).norm(), 1e-12);
  EXPECT_LT((f.rotation.col(2) - Vec3(1, 0, 0).cross(n)).norm(), 1e-12);  // z_p = t × x_p
  EXPECT_LT((f.rotation.col(1) - Vec3(-1, 0, 0)).norm(), 1e-12);          // y_p = −t
  // Opposite normals are parallel too; a tangent along the normal falls back to any orthogonal axis.
  const auto g = grasp::handFrame(n, -n, n);
  EXPECT_TRUE(g.degenerate);
  expectRightHandedOrthonormal(g.rotation, "fallback");
  // Non-unit inputs are normalised.
  const auto h = grasp::handFrame(5 * Vec3(1, 0, 0), 2 * Vec3(1, 1, 0), Vec3(0, 1, 0));
  EXPECT_FALSE(h.degenerate);
  expectRightHandedOrthonormal(h.rotation, "scaled");
}

// A circle in a tilted plane: y_p along the tangent, z_p the plane's normal,
// x_p towards the centre — whatever the normals say.
TEST(RingFrame, CircleInATiltedPlane) {
  const Vec3 c(0.1, -0.2, 0.3);
  const Vec3 a = Vec3(1, 2, 3).normalized(), b = a.unitOrthogonal(), d = a.cross(b);
  std::vector<Vec3> pts, normals;
  const int n = 64;  // samples fall on vertices
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    pts.push_back(c + 0.05 * (std::cos(t) * b + std::sin(t) * d));
    normals.push_back(Vec3(0.3, -1, 0.2));  // wrong on purpose: the frame must not use them
  }
  const auto P = grasp::sampleRing(makeRing(pts, normals), 32);
  for (int k = 0; k < 32; ++k) {
    const auto f = grasp::ringFrame(P, k);
    EXPECT_FALSE(f.degenerate);
    expectRightHandedOrthonormal(f.rotation, "sample " + std::to_string(k));
    const Vec3 x = f.rotation.col(0), y = f.rotation.col(1), z = f.rotation.col(2);
    EXPECT_NEAR(std::abs(z.dot(a)), 1.0, 1e-9) << k;
    EXPECT_NEAR(x.dot((c - P[k].position).normalized()), 1.0, 1e-9) << k;
    const Vec3 tangent = (P[(k + 1) % 32].position - P[(k + 31) % 32].position).normalized();
    EXPECT_NEAR(y.dot(tangent), 1.0, 1e-12) << k;
  }
}

// A ring along a crease (the spool's barrel–flange corner): vertex normals
// halfway between the barrel's and the flange's tilt Algorithm 1's frame by
// 45°; the frame from the ring stays in the ring's plane.
TEST(RingFrame, StaysInTheRingsPlaneAtACrease) {
  std::vector<Vec3> pts, normals;
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    const Vec3 radial(std::cos(t), std::sin(t), 0);
    pts.push_back(0.03 * radial);
    normals.push_back((-radial - Vec3::UnitZ()).normalized());  // inward, halfway between barrel and flange
  }
  const auto P = grasp::sampleRing(makeRing(pts, normals), 32);
  for (int k = 0; k < 32; ++k) {
    const Vec3 x_ring = grasp::ringFrame(P, k).rotation.col(0);
    const Vec3 x_alg1 = grasp::handFrame(P[k].normal, P[(k + 1) % 32].normal, P[k].tangent).rotation.col(0);
    EXPECT_NEAR(x_ring.z(), 0.0, 1e-12) << k;
    EXPECT_NEAR(std::acos(std::clamp(x_alg1.dot(x_ring), -1.0, 1.0)) * 180 / M_PI, 45.0, 1e-6) << k;
  }
}

// Every sample of every ring of the real meshes: the frame is orthonormal and
// right-handed, y_p runs along the ring, x_p points into it, and the planner
// uses exactly this frame.
TEST(RingFrame, OrthonormalAndAlongTheRingOnRealMeshes) {
  const std::string dir = std::string(ROPECAGE_DATA_DIR) + "/meshes/";
  const grasp::GripperModel gripper;
  const int S = gripper.placement.samples_per_ring;
  for (const std::string name : {"eight", "pipe", "handle", "elephant"}) {
    const auto soup = core::loadMesh(dir + name + ".off").soup;
    const core::SurfaceMesh mesh(soup.points, soup.triangles);
    const auto plan = rings::planRings(mesh, Vec3::UnitZ());
    ASSERT_GE(plan.rings.size(), 1u) << name;
    double ground = std::numeric_limits<double>::infinity();
    for (const Vec3& p : mesh.positions()) ground = std::min(ground, p.z());
    const auto res = grasp::planGrasps(mesh, plan.rings, Vec3::UnitZ(), ground, gripper);
    int checked = 0;
    for (const auto& g : res.grasps) {
      const std::string what = name + " ring " + std::to_string(g.ring) + " alternate " +
                               std::to_string(g.alternate) + " sample " + std::to_string(g.sample);
      const auto& ring = plan.rings[g.ring];
      const auto P = grasp::sampleRing(g.alternate < 0 ? ring : ring.alternates.at(g.alternate), S);
      const auto f = grasp::ringFrame(P, g.sample);
      EXPECT_LT((f.rotation - g.rotation).norm(), 1e-12) << what;
      expectRightHandedOrthonormal(g.rotation, what);
      EXPECT_LT((g.quaternion.toRotationMatrix() - g.rotation).norm(), 1e-9) << what;
      EXPECT_LT((g.ring_point - P[g.sample].position).norm(), 1e-12) << what;
      EXPECT_LT((g.approach - g.rotation.col(0)).norm(), 1e-12) << what;
      if (g.frame_from_normals) continue;
      const Vec3 tangent = (P[(g.sample + 1) % S].position - P[(g.sample + S - 1) % S].position).normalized();
      EXPECT_NEAR(g.rotation.col(1).dot(tangent), 1.0, 1e-12) << what;
      // Into the ring: towards the centroid of the half ring around the sample.
      Vec3 centroid = Vec3::Zero();
      for (int j = -S / 4; j <= S / 4; ++j) centroid += P[(g.sample + j + S) % S].position;
      centroid /= (2 * (S / 4) + 1);
      EXPECT_GT(g.rotation.col(0).dot(centroid - g.ring_point), 0) << what;
      ++checked;
    }
    EXPECT_GT(checked, 0) << name;
  }
}
