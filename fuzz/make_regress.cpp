// fuzz/make_regress.cpp — writes the generated part of the regression corpus
// (fuzz/regress/<harness>/): a good message of every LCM type (the seeds),
// and the reproducers of issue 13 that are bytes, not text:
//   lcm_mesh_t/killer_28_bytes           fingerprint, utime, seq, frame_name length −2^31 (the smallest killer)
//   lcm_mesh_t/num_vertices_2p29         a count above 2^29
//   lcm_depth_frame_t/65536x65536_0px    int32 width*height wraps to 0 pixels
//   lcm_ring_set_t/1e8_rings             a small ring set claiming 100,000,000 rings
//   lcm_point_cloud_t/num_points_2p29, lcm_grasp_set_t/num_grasps_max, lcm_stage_status_t/reason_len_min
//   log/event_claims_0x7fffffff          an event header claiming 0x7fffffff data bytes
//   log/good_depth_event                 one valid depth_frame_t event (seed)
// Usage: fuzz_make_regress fuzz/regress
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/header_t.hpp"
#include "ropecage/mesh_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/pose_t.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/stage_status_t.hpp"

using namespace ropecage;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::string g_dir;

template <class T>
Bytes enc(const T& m) {
  Bytes b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void put32(Bytes& d, size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) d[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

void write(const std::string& harness, const std::string& name, const Bytes& b) {
  std::filesystem::create_directories(g_dir + "/" + harness);
  std::ofstream(g_dir + "/" + harness + "/" + name, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

header_t hdr() {
  header_t h;
  h.utime = 1700000000000000;
  h.seq = 3;
  h.frame_name = "world";  // length 6 at byte 24: the next field starts at 34
  return h;
}

pose_t pose() {
  pose_t p{};
  p.orientation[0] = 1;
  return p;
}

mesh_t tetra() {
  mesh_t m{};
  m.header = hdr();
  m.num_vertices = 4;
  m.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}};
  m.num_triangles = 4;
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.up[2] = 1;
  m.valid = true;
  m.validation_summary = "closed orientable 2-manifold";
  return m;
}

ring_t ring() {
  ring_t r{};
  r.num_points = 3;
  r.points = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  r.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  r.on_vertex = {0, 1, 2};
  r.on_edge = {{-1, -1}, {-1, -1}, {-1, -1}};
  r.on_t = {0, 0, 0};
  r.length = r.initial_length = 0.34;
  r.cage = "waist";
  r.escape_margin = r.side_width[0] = r.side_width[1] = r.residual = -1;
  r.details_json = "{\"index\": 0}";
  return r;
}

grasp_set_t grasps() {
  grasp_set_t g;
  g.header = hdr();
  g.num_grasps = 1;
  g.grasps.resize(1);
  g.grasps[0].quaternion[0] = 1;
  g.grasps[0].accepted = true;
  g.grasps[0].details_json = "{}";
  g.status = "1 accepted of 1";
  return g;
}

depth_frame_t depth() {
  depth_frame_t f{};
  f.header = hdr();
  f.sensor_pose = pose();
  f.width = 4;
  f.height = 2;
  f.fx = f.fy = 50;
  f.cx = 2;
  f.cy = 1;
  f.depth_scale = 0.001;
  f.num_pixels = 8;
  f.depth = {500, 510, 520, 530, 0, 505, 515, 525};
  return f;
}

Bytes logEvent(const std::string& channel, const Bytes& data, std::uint32_t claimed_len) {
  Bytes e(28);
  put32(e, 0, 0xEDA1DA01u);
  put32(e, 20, static_cast<std::uint32_t>(channel.size()));
  put32(e, 24, claimed_len);
  e.insert(e.end(), channel.begin(), channel.end());
  e.insert(e.end(), data.begin(), data.end());
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_regress OUT_DIR (fuzz/regress)\n");
    return 2;
  }
  g_dir = argv[1];
  write("lcm_header_t", "good", enc(hdr()));
  write("lcm_pose_t", "good", enc(pose()));
  write("lcm_ring_t", "good", enc(ring()));
  grasp_t g1 = grasps().grasps[0];
  write("lcm_grasp_t", "good", enc(g1));

  Bytes m = enc(tetra());
  write("lcm_mesh_t", "good", m);
  Bytes killer(m.begin(), m.begin() + 28);
  put32(killer, 24, 0x80000000u);
  write("lcm_mesh_t", "killer_28_bytes", killer);
  Bytes big = m;
  put32(big, 34, 1u << 29);
  write("lcm_mesh_t", "num_vertices_2p29", big);

  Bytes d = enc(depth());
  write("lcm_depth_frame_t", "good", d);
  depth_frame_t wrap = depth();
  wrap.width = wrap.height = 65536;
  wrap.num_pixels = 0;
  wrap.depth.clear();
  write("lcm_depth_frame_t", "65536x65536_0px", enc(wrap));

  point_cloud_t pc{};
  pc.header = hdr();
  pc.sensor_pose = pose();
  pc.width = 2;
  pc.height = 1;
  pc.num_points = 2;
  pc.x = {0.1f, 0.2f};
  pc.y = {0.0f, 0.1f};
  pc.z = {0.5f, 0.6f};
  pc.num_colors = 2;
  pc.rgb = {0xff0000, 0x00ff00};
  Bytes p = enc(pc);
  write("lcm_point_cloud_t", "good", p);
  put32(p, 34 + 56 + 8, 1u << 29);
  write("lcm_point_cloud_t", "num_points_2p29", p);

  ring_set_t rs;
  rs.header = hdr();
  rs.mesh = tetra();
  rs.num_rings = 1;
  rs.rings = {ring()};
  Bytes r = enc(rs);
  write("lcm_ring_set_t", "good", r);
  ring_set_t many = rs;
  many.rings.assign(40, ring());  // ~9 KB
  many.num_rings = 40;
  Bytes rm = enc(many);
  const size_t num_rings_at = enc(rs).size() - enc(ring()).size() + 8 - 4;  // right after the mesh
  put32(rm, num_rings_at, 100000000u);
  write("lcm_ring_set_t", "1e8_rings", rm);

  Bytes gs = enc(grasps());
  write("lcm_grasp_set_t", "good", gs);
  put32(gs, 34, 0x7fffffffu);
  write("lcm_grasp_set_t", "num_grasps_max", gs);

  stage_status_t st;
  st.header = hdr();
  st.stage = "rc-rings";
  st.input_seq = 3;
  st.ok = false;
  st.reason = "mesh is not closed";
  st.latency_ms = 1.5;
  Bytes sb = enc(st);
  write("lcm_stage_status_t", "good", sb);
  put32(sb, 34 + 4 + 9 + 8 + 1, 0x80000000u);  // reason length after stage "rc-rings" (9), input_seq, ok
  write("lcm_stage_status_t", "reason_len_min", sb);

  write("log", "good_depth_event", logEvent("ROPECAGE_DEPTH", d, static_cast<std::uint32_t>(d.size())));
  Bytes claim = logEvent("ROPECAGE_DEPTH", Bytes(d.begin(), d.begin() + 100), 0x7fffffffu);
  write("log", "event_claims_0x7fffffff", claim);
  std::printf("wrote the generated regression inputs under %s\n", g_dir.c_str());
  return 0;
}
