// ropecage/testing/scenes.hpp — the simulated tabletop scenes the tests and
// benchmarks share (sensing::simulateTabletop with fixed sensors).
#pragma once

#include "ropecage/sensing/simulator.hpp"

namespace ropecage::test {

/// Three QVGA (320 × 240) depth cameras at 0.6 m, 20° above the table (low
/// enough to see most of a sphere's lower half), 120° apart, the first
/// looking through the mug's handle; a table of half size 0.165 m: about
/// 10k points per view, table included. Kinect noise, seed 1.
inline sensing::TabletopViews qvgaSensors() {
  sensing::TabletopViews s;
  s.intrinsics.width = 320;
  s.intrinsics.height = 240;
  s.intrinsics.fx = s.intrinsics.fy = 262.5;
  s.intrinsics.cx = 159.5;
  s.intrinsics.cy = 119.5;
  s.table_half_size = 0.165;
  s.elevation_deg = 20;
  return s;
}

/// Three small (160 × 120) cameras, otherwise the defaults: cheap views for
/// stage tests that need a reconstructable object, not accuracy.
inline sensing::TabletopViews smallSensors() {
  sensing::TabletopViews s;
  s.intrinsics.width = 160;
  s.intrinsics.height = 120;
  s.intrinsics.fx = s.intrinsics.fy = 130;
  s.intrinsics.cx = 79.5;
  s.intrinsics.cy = 59.5;
  return s;
}

/// A 2 mm square lying on the table: a scene with nothing on the table
/// (the simulator needs some object).
inline core::TriangleSoup speck() {
  using core::Vec3;
  core::TriangleSoup s;
  s.points = {Vec3(-0.001, -0.001, 0), Vec3(0.001, -0.001, 0), Vec3(0.001, 0.001, 0), Vec3(-0.001, 0.001, 0)};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

}  // namespace ropecage::test
