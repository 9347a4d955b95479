#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>

#include "ropecage/core/mesh.hpp"
#include "ropecage/core/shapes.hpp"

namespace {

using ropecage::core::SurfaceMesh;
using ropecage::core::TriangleSoup;
using ropecage::core::Vec3;
namespace shapes = ropecage::core::shapes;

constexpr double kPi = 3.14159265358979323846;

// Every shape: closed, consistently oriented 2-manifold (SurfaceMesh accepts
// it), one component, outward (positive volume), no duplicate vertices, no
// degenerate triangles.
SurfaceMesh checkedMesh(const TriangleSoup& soup) {
  std::set<std::tuple<double, double, double>> seen;
  for (const Vec3& p : soup.points) {
    EXPECT_TRUE(p.allFinite());
    EXPECT_TRUE(seen.emplace(p.x(), p.y(), p.z()).second) << "duplicate vertex " << p.transpose();
  }
  const double diag = ropecage::core::boundingBox(soup.points).diagonal();
  for (const auto& t : soup.triangles) {
    const double area2 =
        (soup.points[t[1]] - soup.points[t[0]]).cross(soup.points[t[2]] - soup.points[t[0]]).norm();
    EXPECT_GT(area2, 1e-14 * diag * diag) << "degenerate triangle " << t[0] << " " << t[1] << " " << t[2];
  }
  SurfaceMesh m;
  EXPECT_NO_THROW(m = SurfaceMesh(soup.points, soup.triangles));
  EXPECT_EQ(m.countComponents(), 1);
  EXPECT_GT(m.signedVolume(), 0);
  return m;
}

double radialXY(const Vec3& p) { return std::hypot(p.x(), p.y()); }

TEST(Shapes, IcosphereIsClosedGenus0WithExactFaceCount) {
  for (int s = 0; s <= 4; ++s) {
    const TriangleSoup soup = shapes::icosphere(1.0, s);
    const SurfaceMesh m = checkedMesh(soup);
    EXPECT_EQ(m.numFaces(), 20 * (1 << (2 * s)));
    EXPECT_EQ(m.genus(), 0);
    for (const Vec3& p : soup.points) EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  }
}

TEST(Shapes, IcosphereVolumeRadiusAndCentre) {
  const Vec3 c(1, -2, 3);
  const double r = 0.7;
  const TriangleSoup soup = shapes::icosphere(r, 4, c);
  for (const Vec3& p : soup.points) EXPECT_NEAR((p - c).norm(), r, 1e-12);
  // Volume is translation invariant on a closed mesh.
  const SurfaceMesh m = checkedMesh(soup);
  const double exact = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(m.signedVolume(), exact, 0.02 * exact);
  EXPECT_LT(m.signedVolume(), exact);  // inscribed
  const SurfaceMesh m3 = checkedMesh(shapes::icosphere(r, 3, c));
  EXPECT_LT(m3.signedVolume(), m.signedVolume());
}

TEST(Shapes, RevolutionOfSphereProfile) {
  const auto r = [](double z) { return std::sqrt(std::max(0.0, 1.0 - z * z)); };
  for (const auto& [rings, segments] : {std::pair{8, 12}, std::pair{40, 64}}) {
    const TriangleSoup soup = shapes::revolution(r, -1.0, 1.0, rings, segments);
    EXPECT_EQ(static_cast<int>(soup.points.size()), rings * segments + 2);
    const SurfaceMesh m = checkedMesh(soup);
    EXPECT_EQ(m.genus(), 0);
    EXPECT_EQ(m.numFaces(), 2 * rings * segments);
    const auto bb = m.bbox();
    EXPECT_DOUBLE_EQ(bb.min.z(), -1.0);
    EXPECT_DOUBLE_EQ(bb.max.z(), 1.0);
  }
  const SurfaceMesh fine = checkedMesh(shapes::revolution(r, -1.0, 1.0, 100, 128));
  EXPECT_NEAR(fine.signedVolume(), 4.0 / 3.0 * kPi, 0.02 * 4.0 / 3.0 * kPi);
}

TEST(Shapes, RevolutionCylinderLikeAndRingsUniformInZ) {
  const TriangleSoup soup = shapes::revolution([](double) { return 0.5; }, 0.0, 3.0, 5, 8);
  const SurfaceMesh m = checkedMesh(soup);
  EXPECT_EQ(m.genus(), 0);
  std::set<double> zs;
  for (const Vec3& p : soup.points)
    if (radialXY(p) > 0) zs.insert(p.z());
  ASSERT_EQ(zs.size(), 5u);
  int i = 1;
  for (double z : zs) EXPECT_NEAR(z, 0.5 * i++, 1e-12);
}

TEST(Shapes, RevolutionRejectsBadArguments) {
  const auto one = [](double) { return 1.0; };
  EXPECT_THROW(shapes::revolution([](double z) { return z; }, -1.0, 1.0, 5, 8), std::invalid_argument);
  EXPECT_THROW(shapes::revolution([](double) { return 0.0; }, 0.0, 1.0, 5, 8), std::invalid_argument);
  EXPECT_THROW(shapes::revolution([](double) { return std::nan(""); }, 0.0, 1.0, 5, 8), std::invalid_argument);
  EXPECT_THROW(shapes::revolution(one, 0.0, 1.0, 0, 8), std::invalid_argument);
  EXPECT_THROW(shapes::revolution(one, 0.0, 1.0, 3, 2), std::invalid_argument);
  EXPECT_THROW(shapes::revolution(one, 1.0, 1.0, 3, 8), std::invalid_argument);
  // r may vanish at the poles (not on the rings).
  EXPECT_NO_THROW(shapes::revolution([](double z) { return z * (1 - z); }, 0.0, 1.0, 3, 8));
}

TEST(Shapes, SpoolStandsOnZ0WithExactNeckRing) {
  const double R = 1.0, r = 0.4, h = 2.0;
  for (const auto& [rings, segments] : {std::pair{8, 16}, std::pair{32, 64}, std::pair{1, 3}, std::pair{7, 24}}) {
    const TriangleSoup soup = shapes::spool(R, r, h, rings, segments);
    const SurfaceMesh m = checkedMesh(soup);
    EXPECT_EQ(m.genus(), 0);
    const auto bb = m.bbox();
    EXPECT_EQ(bb.min.z(), 0.0);
    EXPECT_EQ(bb.max.z(), h);
    // Neck ring: exactly `segments` vertices at z == h/2, all of radius r.
    std::vector<Vec3> neck;
    for (const Vec3& p : soup.points)
      if (p.z() == h / 2) neck.push_back(p);
    ASSERT_EQ(static_cast<int>(neck.size()), segments);
    for (const Vec3& p : neck) EXPECT_NEAR(radialXY(p), r, 1e-12);
    std::sort(neck.begin(), neck.end(),
              [](const Vec3& a, const Vec3& b) { return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x()); });
    double perimeter = 0;
    for (std::size_t i = 0; i < neck.size(); ++i) perimeter += (neck[(i + 1) % neck.size()] - neck[i]).norm();
    EXPECT_NEAR(perimeter, 2.0 * segments * r * std::sin(kPi / segments), 1e-12);
    // Flat bottom: a disk of several rings at z = 0 (pole, cap rings, rim).
    int bottom = 0;
    for (const Vec3& p : soup.points) bottom += p.z() == 0.0;
    EXPECT_GE(bottom, 2 * segments + 1);
    // Profile: the rims (radius R) are the widest, the neck the only waist:
    // off the caps the radius decreases from z = 0 to h/2 then increases.
    double max_r = 0;
    std::vector<std::pair<double, double>> side;  // (z, radius) off the caps
    for (const Vec3& p : soup.points) {
      max_r = std::max(max_r, radialXY(p));
      if (p.z() > 0 && p.z() < h) side.emplace_back(p.z(), radialXY(p));
    }
    EXPECT_NEAR(max_r, R, 1e-12);
    std::sort(side.begin(), side.end());
    for (std::size_t i = 1; i < side.size(); ++i) {
      if (side[i].first == side[i - 1].first) continue;
      if (side[i].first <= h / 2)
        EXPECT_LT(side[i].second, side[i - 1].second + 1e-12);
      else
        EXPECT_GT(side[i].second, side[i - 1].second - 1e-12);
    }
    for (const auto& zr : side) {
      EXPECT_GE(zr.second, r - 1e-12);
      EXPECT_LE(zr.second, R + 1e-12);
    }
  }
  // Volume of the profile r + (R - r)(1 + cos 2πz/h)/2: πh(a² + b²/2).
  const double a = (R + r) / 2, b = (R - r) / 2;
  const double exact = kPi * h * (a * a + b * b / 2);
  const SurfaceMesh fine = checkedMesh(shapes::spool(R, r, h, 64, 128));
  EXPECT_NEAR(fine.signedVolume(), exact, 0.02 * exact);
}

TEST(Shapes, SpoolRejectsBadArguments) {
  EXPECT_THROW(shapes::spool(0.4, 1.0, 2.0, 8, 16), std::invalid_argument);
  EXPECT_THROW(shapes::spool(1.0, 0.0, 2.0, 8, 16), std::invalid_argument);
  EXPECT_THROW(shapes::spool(1.0, 0.4, 0.0, 8, 16), std::invalid_argument);
  EXPECT_THROW(shapes::spool(1.0, 0.4, 2.0, 0, 16), std::invalid_argument);
  EXPECT_THROW(shapes::spool(1.0, 0.4, 2.0, 8, 2), std::invalid_argument);
}

TEST(Shapes, DumbbellStandsOnZ0WithExactNeckRing) {
  const double Rb = 0.03, rn = 0.01, gap = 0.04;
  const auto soup = shapes::dumbbell(Rb, rn, gap, 80, 64);
  const SurfaceMesh m(soup.points, soup.triangles);
  EXPECT_EQ(m.genus(), 0);
  EXPECT_GT(m.signedVolume(), 0);
  const auto box = m.bbox();
  EXPECT_NEAR(box.min.z(), 0.0, 1e-12);
  EXPECT_NEAR(box.max.z(), 4 * Rb + gap, 1e-12);
  EXPECT_NEAR(box.max.x(), Rb, 1e-3);  // the bulbs' equators (up to the ring spacing)
  // One ring of vertices lies on the neck circle, and nothing between the bulbs is thinner.
  const double zm = 2 * Rb + gap / 2;
  int on_neck = 0;
  for (const auto& p : m.positions()) {
    const double r = std::hypot(p.x(), p.y());
    if (std::abs(p.z() - zm) < 1e-12) {
      ++on_neck;
      EXPECT_NEAR(r, rn, 1e-12);
    }
    if (p.z() > Rb && p.z() < 3 * Rb + gap) EXPECT_GE(r, rn - 1e-12);
  }
  EXPECT_EQ(on_neck, 64);
  EXPECT_THROW(shapes::dumbbell(0.01, 0.02, 0.04, 80, 64), std::invalid_argument);
  EXPECT_THROW(shapes::dumbbell(0.03, 0.01, 0.0, 80, 64), std::invalid_argument);
}

TEST(Shapes, TorusGenus1AndVolume) {
  const double R = 1.0, r = 0.3;
  const double exact = 2 * kPi * kPi * R * r * r;
  for (const auto& [nu, nv] : {std::pair{64, 32}, std::pair{128, 64}}) {
    for (const Vec3& axis : {Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitX()), Vec3(1, 2, -0.5)}) {
      const SurfaceMesh m = checkedMesh(shapes::torus(R, r, nu, nv, axis));
      EXPECT_EQ(m.genus(), 1);
      EXPECT_EQ(m.numVertices(), nu * nv);
      EXPECT_NEAR(m.signedVolume(), exact, 0.02 * exact);
      const Vec3 a = axis.normalized();
      for (const Vec3& p : m.positions()) {
        const double along = p.dot(a);
        const double ring = (p - along * a).norm();
        EXPECT_NEAR(std::hypot(ring - R, along), r, 1e-12);
      }
    }
  }
  const SurfaceMesh coarse = checkedMesh(shapes::torus(2.0, 0.5, 6, 3));
  EXPECT_EQ(coarse.genus(), 1);
}

TEST(Shapes, UprightTorusLowestPoint) {
  const double R = 1.0, r = 0.25;
  for (int nu : {7, 16, 33}) {
    const SurfaceMesh m = checkedMesh(shapes::torus(R, r, nu, 12, Vec3::UnitX()));
    const auto bb = m.bbox();
    EXPECT_NEAR(bb.min.z(), -(R + r), 1e-9);
    EXPECT_LE(bb.max.x(), r + 1e-12);
    EXPECT_GE(bb.min.x(), -r - 1e-12);
  }
  const auto bb = checkedMesh(shapes::torus(R, r, 32, 16)).bbox();  // axis z: flat
  EXPECT_LE(bb.max.z(), r + 1e-12);
  EXPECT_NEAR(bb.min.x(), -(R + r), 1e-9);
  EXPECT_THROW(shapes::torus(1.0, 1.5, 8, 8), std::invalid_argument);
  EXPECT_THROW(shapes::torus(1.0, 0.5, 8, 8, Vec3::Zero()), std::invalid_argument);
  EXPECT_THROW(shapes::torus(1.0, 0.5, 2, 8), std::invalid_argument);
}

TEST(Shapes, ImplicitSphere) {
  const auto f = [](const Vec3& p) { return p.norm() - 0.5; };
  const TriangleSoup soup = shapes::implicitSurface(f, Vec3::Constant(-0.75), Vec3::Constant(0.75), 30);
  const SurfaceMesh m = checkedMesh(soup);
  EXPECT_EQ(m.genus(), 0);
  for (const Vec3& p : soup.points) EXPECT_NEAR(p.norm(), 0.5, 0.005);
  const double exact = 4.0 / 3.0 * kPi * 0.125;
  EXPECT_NEAR(m.signedVolume(), exact, 0.02 * exact);
}

TEST(Shapes, ImplicitSurfaceNudgesZeroGridValues) {
  // Box [-1, 1] with 20 cells: nodes at multiples of 0.1, so f = 0 exactly on
  // several nodes, e.g. (0.5, 0, 0) and (0.3, 0.4, 0).
  const auto f = [](const Vec3& p) { return p.norm() - 0.5; };
  for (int cells : {20, 10, 4}) {
    const TriangleSoup soup = shapes::implicitSurface(f, Vec3::Constant(-1), Vec3::Constant(1), cells);
    const SurfaceMesh m = checkedMesh(soup);
    EXPECT_EQ(m.genus(), 0);
  }
  // A box planar in f: f = z - 0.25 (half-space) is capped at the box.
  const TriangleSoup slab =
      shapes::implicitSurface([](const Vec3& p) { return p.z() - 0.25; }, Vec3::Constant(-1), Vec3::Constant(1), 8);
  const SurfaceMesh s = checkedMesh(slab);
  EXPECT_EQ(s.genus(), 0);
}

TEST(Shapes, ImplicitTorusAndClippedSphere) {
  const double R = 0.5, r = 0.2;
  const auto f = [&](const Vec3& p) { return std::hypot(std::hypot(p.x(), p.y()) - R, p.z()) - r; };
  const SurfaceMesh m = checkedMesh(shapes::implicitSurface(f, Vec3(-0.8, -0.8, -0.3), Vec3(0.8, 0.8, 0.3), 40));
  EXPECT_EQ(m.genus(), 1);
  const double exact = 2 * kPi * kPi * R * r * r;
  EXPECT_NEAR(m.signedVolume(), exact, 0.03 * exact);
  // A sphere sticking out of the box is capped (boundary nodes are outside).
  const SurfaceMesh clipped = checkedMesh(shapes::implicitSurface(
      [](const Vec3& p) { return p.norm() - 0.5; }, Vec3::Constant(-0.4), Vec3::Constant(0.6), 16));
  EXPECT_EQ(clipped.genus(), 0);
}

TEST(Shapes, Genus2) {
  for (int cells : {40, 60, 80}) {
    const TriangleSoup soup = shapes::genus2(cells);
    const SurfaceMesh m = checkedMesh(soup);
    EXPECT_EQ(m.genus(), 2) << "cells = " << cells;
    const auto bb = m.bbox();
    const Vec3 size = bb.max - bb.min;
    EXPECT_NEAR(size.x(), 2.0, 0.1);
    EXPECT_NEAR(size.y(), 1.2, 0.1);
    EXPECT_NEAR(size.z(), 0.4, 0.05);
    std::printf("genus2(%d): V = %d, F = %d\n", cells, m.numVertices(), m.numFaces());
  }
}

TEST(Shapes, PretzelHasOneHandlePerTorusAndGenus2IsTheTwoHoleCase) {
  for (int holes : {1, 3, 4}) {
    const SurfaceMesh m = checkedMesh(shapes::pretzel(holes, 16 * holes + 32));
    EXPECT_EQ(m.genus(), holes);
    EXPECT_GT(m.signedVolume(), 0);
    const Vec3 size = m.bbox().max - m.bbox().min;
    EXPECT_NEAR(size.x(), 0.8 * (holes - 1) + 1.2, 0.05);
  }
  const TriangleSoup a = shapes::pretzel(2, 40), b = shapes::genus2(40);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.points, b.points);
  EXPECT_THROW(shapes::pretzel(0, 40), std::invalid_argument);
}

TEST(Shapes, PlateWithHoleIsExact) {
  const double a = 1.0, t = 0.2, r = 0.4;
  const TriangleSoup soup = shapes::plateWithHole(a, t, r, 64, 6, 3);
  const SurfaceMesh m = checkedMesh(soup);
  EXPECT_EQ(m.genus(), 1);
  // Volume: square minus the inscribed 64-gon of the hole, times t.
  const double polygon = 0.5 * 64 * r * r * std::sin(2 * kPi / 64);
  EXPECT_NEAR(m.signedVolume(), (4 * a * a - polygon) * t, 1e-12);
  const auto bb = m.bbox();
  EXPECT_EQ(bb.min, Vec3(-a, -a, 0));
  EXPECT_EQ(bb.max, Vec3(a, a, t));
  EXPECT_THROW(shapes::plateWithHole(1.0, 0.2, 0.4, 30, 6, 3), std::invalid_argument);
  EXPECT_THROW(shapes::plateWithHole(1.0, 0.2, 1.2, 64, 6, 3), std::invalid_argument);
}

TEST(Shapes, VaseHasTwoWaistsOnAFlatBase) {
  const SurfaceMesh m = checkedMesh(shapes::vase(96, 64));
  EXPECT_EQ(m.genus(), 0);
  EXPECT_GT(m.signedVolume(), 0);
  EXPECT_NEAR(m.bbox().min.z(), 0.0, 1e-15);
  EXPECT_NEAR(m.bbox().max.z(), 1.125, 1e-12);
  EXPECT_THROW(shapes::vase(4, 64), std::invalid_argument);
}

TEST(Shapes, SubdivideMidpointKeepsTopologyAndSurface) {
  for (const TriangleSoup& soup : {shapes::icosphere(1.0, 1), shapes::torus(1.0, 0.3, 12, 6), shapes::genus2(24)}) {
    const SurfaceMesh m0 = checkedMesh(soup);
    const TriangleSoup sub = shapes::subdivideMidpoint(soup);
    const SurfaceMesh m1 = checkedMesh(sub);
    EXPECT_EQ(m1.numFaces(), 4 * m0.numFaces());
    EXPECT_EQ(m1.numVertices(), m0.numVertices() + m0.numEdges());
    EXPECT_EQ(m1.eulerCharacteristic(), m0.eulerCharacteristic());
    EXPECT_NEAR(m1.signedVolume(), m0.signedVolume(), 1e-12 * std::abs(m0.signedVolume()));
    // Original vertices keep their index and position.
    for (std::size_t i = 0; i < soup.points.size(); ++i) EXPECT_EQ(sub.points[i], soup.points[i]);
  }
}

TEST(Shapes, Translate) {
  const TriangleSoup s = shapes::icosphere(1.0, 1);
  const TriangleSoup t = shapes::translate(s, Vec3(1, 2, 3));
  ASSERT_EQ(t.points.size(), s.points.size());
  EXPECT_EQ(t.triangles, s.triangles);
  for (std::size_t i = 0; i < s.points.size(); ++i) EXPECT_EQ(t.points[i], s.points[i] + Vec3(1, 2, 3));
}

}  // namespace
