#include "ropecage/plan/ply.hpp"

#include <fstream>
#include <vector>

namespace ropecage::plan {

using core::InputError;
using core::Vec3;

void writeRingsPly(const std::string& path, const MeshPlan& r) {
  // Every ring, then its alternates (paler), in output order.
  struct Item {
    const rings::PlannedRing* ring;
    bool alternate;
  };
  std::vector<Item> items;
  for (const auto& cp : r.components)
    for (const auto& ring : cp.plan.rings) {
      items.push_back({&ring, false});
      for (const auto& a : ring.alternates) items.push_back({&a, true});
    }
  size_t nv = 0;
  for (const auto& it : items) nv += it.ring->points.size();
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage rings: green = linked with the solid, orange = waist, grey = "
         "no cage; paler = an alternate of the ring before it\nelement vertex "
      << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
               "green\nproperty uchar blue\nproperty int ring\nelement edge "
      << nv << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  int ring_id = 0;
  for (const auto& it : items) {
    const char* colour = it.ring->cage == rings::CageKind::Linked ? (it.alternate ? "150 230 160" : "40 200 60")
                         : it.ring->cage == rings::CageKind::Waist ? (it.alternate ? "255 200 140" : "255 140 0")
                                                                   : (it.alternate ? "200 200 200" : "128 128 128");
    for (const auto& p : it.ring->points)
      out << p.position.x() << ' ' << p.position.y() << ' ' << p.position.z() << ' ' << colour << ' ' << ring_id
          << '\n';
    ++ring_id;
  }
  size_t base = 0;
  for (const auto& it : items) {
    const size_t n = it.ring->points.size();
    for (size_t i = 0; i < n; ++i) out << base + i << ' ' << base + (i + 1) % n << '\n';
    base += n;
  }
  if (!out) throw InputError(path + ": write failed");
}

void writeGraspsPly(const std::string& path, const MeshPlan& r) {
  // Per candidate: its hand loop (a closed polyline) and the approach line
  // from the hand position p_g to the ring point p_r.
  size_t nv = 0, ne = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      nv += g.hand_loop.size() + 2;
      ne += g.hand_loop.size() + 1;
    }
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "ply\nformat ascii 1.0\ncomment ropecage grasps: per candidate its closed hand loop and the approach line "
         "p_g -> p_r; green = accepted and distinct, yellow = accepted but suppressed, red = rejected\nelement vertex "
      << nv << "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar red\nproperty uchar "
               "green\nproperty uchar blue\nproperty int grasp\nelement edge "
      << ne << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  out.precision(17);
  int id = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      const char* c = g.rank >= 0 ? " 40 200 60 " : g.accepted ? " 230 200 40 " : " 220 40 40 ";
      for (const Vec3& p : g.hand_loop) out << p.x() << ' ' << p.y() << ' ' << p.z() << c << id << '\n';
      for (const Vec3& p : {g.position, g.ring_point}) out << p.x() << ' ' << p.y() << ' ' << p.z() << c << id << '\n';
      ++id;
    }
  size_t base = 0;
  for (const auto& cp : r.components)
    for (const auto& g : cp.grasps.grasps) {
      const size_t n = g.hand_loop.size();
      for (size_t i = 0; i < n; ++i) out << base + i << ' ' << base + (i + 1) % n << '\n';
      out << base + n << ' ' << base + n + 1 << '\n';
      base += n + 2;
    }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace ropecage::plan
