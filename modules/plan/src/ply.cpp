#include "ropecage/plan/ply.hpp"

#include <fstream>

namespace ropecage::plan {

using core::InputError;
using core::Vec3;

void writeRingsPly(const std::string& path, const MeshPlan& r) {
  size_t nv = 0, ne = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      nv += ring.points.size();
      ne += ring.points.size();
    }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage rings: green = non-separating (topological cage), orange = "
         "separating, grey = not simple\nelement vertex "
      << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
               "green\nproperty uchar blue\nproperty int ring\nelement edge "
      << ne << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  int ring_id = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      const bool simple = ring.caging.simple;
      const bool topo = simple && !ring.caging.separating;
      for (const auto& p : ring.points)
        out << p.position.x() << ' ' << p.position.y() << ' ' << p.position.z() << ' ' << (!simple ? "128 128 128" : topo ? "40 200 60" : "255 140 0")
            << ' ' << ring_id << '\n';
      ++ring_id;
    }
  size_t base = 0;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      const size_t n = ring.points.size();
      for (size_t i = 0; i < n; ++i) out << base + i << ' ' << base + (i + 1) % n << '\n';
      base += n;
    }
  if (!out) throw InputError(path + ": write failed");
}

void writeGraspsPly(const std::string& path, const MeshPlan& r) {
  size_t n = 0;
  for (const auto& cp : r.components) n += cp.grasps.grasps.size();
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage grasps: hand position p_g to fingertips f_0, f_1 and ring point "
         "p_r; green = accepted, red = rejected\nelement vertex "
      << 4 * n << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
                  "green\nproperty uchar blue\nelement edge "
      << 3 * n << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      const char* c = g.accepted ? " 40 200 60\n" : " 220 40 40\n";
      for (const Vec3& p : {g.position, g.fingertips[0], g.fingertips[1], g.ring_point})
        out << p.x() << ' ' << p.y() << ' ' << p.z() << c;
    }
  for (size_t i = 0; i < n; ++i)
    out << 4 * i << ' ' << 4 * i + 1 << '\n' << 4 * i << ' ' << 4 * i + 2 << '\n' << 4 * i << ' ' << 4 * i + 3 << '\n';
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace ropecage::plan
