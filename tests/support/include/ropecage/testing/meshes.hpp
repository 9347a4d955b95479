// ropecage/testing/meshes.hpp — tiny meshes built in code for tests, with
// known answers (closed octahedron: V 6, E 12, F 8, genus 0; tetrahedron:
// V 4, F 4; an open tube: two border loops).
#pragma once

#include <cmath>
#include <utility>

#include "ropecage/core/mesh.hpp"

namespace ropecage::test {

/// Closed, outward-oriented octahedron of "radius" r centred at c.
inline core::TriangleSoup octahedron(const core::Vec3& c = core::Vec3::Zero(), double r = 1) {
  using core::Vec3;
  core::TriangleSoup s;
  s.points = {c + Vec3(r, 0, 0), c + Vec3(-r, 0, 0), c + Vec3(0, r, 0),
              c + Vec3(0, -r, 0), c + Vec3(0, 0, r), c + Vec3(0, 0, -r)};
  for (int sx = 0; sx < 2; ++sx)
    for (int sy = 0; sy < 2; ++sy)
      for (int sz = 0; sz < 2; ++sz) {
        int a = sx, b = 2 + sy, cc = 4 + sz;
        if ((sx + sy + sz) % 2 == 1) std::swap(b, cc);
        s.triangles.push_back({a, b, cc});
      }
  return s;
}

/// Closed, outward-oriented tetrahedron with its right-angle corner at o
/// and unit legs along +x, +y, +z.
inline core::TriangleSoup tetrahedron(const core::Vec3& o = core::Vec3::Zero()) {
  using core::Vec3;
  core::TriangleSoup s;
  s.points = {o, o + Vec3(1, 0, 0), o + Vec3(0, 1, 0), o + Vec3(0, 0, 1)};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return s;
}

/// An open tube of unit radius along +z: `rings` + 1 circles of `segments`
/// vertices, 0.5 apart; its two ends are border loops of `segments` edges.
inline core::TriangleSoup openTube(int segments, int rings) {
  core::TriangleSoup s;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * M_PI * j / segments;
      s.points.emplace_back(std::cos(a), std::sin(a), 0.5 * i);
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j, b = i * segments + (j + 1) % segments;
      s.triangles.push_back({a, b, b + segments});
      s.triangles.push_back({a, b + segments, a + segments});
    }
  return s;
}

}  // namespace ropecage::test
