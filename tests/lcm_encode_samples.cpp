// Writes C++-encoded sample messages for the Java decoding test.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ropecage/core/shapes.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/transport/convert.hpp"

using namespace ropecage;

template <class T>
std::vector<char> bytes(const T& m) {
  std::vector<char> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void write(const std::string& path, const std::vector<char>& b) {
  std::ofstream o(path, std::ios::binary);
  o.write(b.data(), static_cast<std::streamsize>(b.size()));
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lcm_encode_samples OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  core::TriangleSoup tet;
  tet.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const auto h = transport::makeHeader(42, "world");
  const auto mesh = transport::toMeshMessage(h, tet, core::Vec3::UnitZ(), 0.0, true, "closed orientable 2-manifold", 0,
                                             /*object_id=*/2, /*num_objects=*/3);
  write(dir + "/mesh_t.bin", bytes(mesh));
  write(dir + "/stage_status_t.bin",
        bytes(transport::makeStatus("rc-rings", h, false, "mesh_t: vertex 3 has a non-finite coordinate", 1.0, 2, 3)));
  ropecage::grasp_set_t g;
  g.header = h;
  g.num_grasps = 1;
  g.grasps.resize(1);
  g.grasps[0].reason = "table collision";
  g.grasps[0].quaternion[0] = 1.0;
  g.status = "0 accepted of 1";
  g.object_id = 2;
  write(dir + "/grasp_set_t.bin", bytes(g));
  auto corrupt = bytes(mesh);
  corrupt[3] ^= 0x40;
  write(dir + "/corrupt.bin", corrupt);
  return 0;
}
