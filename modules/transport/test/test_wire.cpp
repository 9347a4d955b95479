// Checked decoding (wire.hpp): good messages of every type pass; every
// truncation, an over-claiming count, a negative or huge string length,
// trailing bytes, non-finite values are rejected with the field named — and
// nothing is allocated for what the bytes do not carry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <limits>

#include "ropecage/transport/wire.hpp"

using namespace ropecage;

namespace {

template <class T>
std::vector<std::uint8_t> bytes(const T& msg) {
  std::vector<std::uint8_t> d(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(d.data(), 0, static_cast<int>(d.size()));
  return d;
}

template <class T>
std::string check(const std::vector<std::uint8_t>& d) {
  T out;
  return transport::decodeChecked(d.data(), d.size(), &out);
}

void putInt32(std::vector<std::uint8_t>& d, size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) d[at + i] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
}

// Built without the transport library (test_wire links wire.cpp alone), so
// the messages are filled here.
ropecage::header_t header(std::int64_t seq, const std::string& frame) {
  ropecage::header_t h;
  h.utime = 1;
  h.seq = seq;
  h.frame_name = frame;
  return h;
}

ropecage::mesh_t tetra() {
  ropecage::mesh_t m{};
  m.header = header(5, "w");
  m.num_vertices = 4;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.num_triangles = 4;
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.up[2] = 1;
  m.valid = true;
  m.validation_summary = "ok";
  m.object_id = 0;
  m.num_objects = 1;
  return m;
}

ropecage::stage_status_t status() {
  ropecage::stage_status_t s;
  s.header = header(5, "w");
  s.stage = "rc-rings";
  s.input_seq = 5;
  s.ok = false;
  s.reason = "bad";
  s.latency_ms = 1.5;
  s.object_id = -1;
  s.num_objects = 0;
  return s;
}

ropecage::ring_t ring() {
  ropecage::ring_t r{};
  r.component = 0;
  r.num_points = 2;
  r.points = {{0, 0, 0}, {1, 0, 0}};
  r.normals = {{0, 0, 1}, {0, 0, 1}};
  r.on_vertex = {0, 1};
  r.on_edge = {{-1, -1}, {-1, -1}};
  r.on_t = {0, 0};
  r.cage = "waist";
  r.rank = 0;
  r.alternate_of = -1;
  r.escape_margin = r.side_width[0] = r.side_width[1] = r.residual = -1;
  r.details_json = "{}";
  return r;
}

ropecage::grasp_set_t graspSet() {
  ropecage::grasp_set_t g;
  g.header = header(5, "w");
  g.num_grasps = 1;
  g.grasps.resize(1);
  g.grasps[0].quaternion[0] = 1;
  g.grasps[0].accepted = true;
  g.status = "1 accepted of 1";
  g.object_id = 0;
  return g;
}

ropecage::depth_frame_t depth() {
  ropecage::depth_frame_t f{};
  f.header = header(5, "w");
  f.sensor_pose.orientation[0] = 1;
  f.width = 2;
  f.height = 2;
  f.fx = f.fy = 100;
  f.depth_scale = 0.001;
  f.num_pixels = 4;
  f.depth = {1, 2, 3, 4};
  return f;
}

/// Every strict prefix of a good message is rejected (and does not crash).
template <class T>
void everyPrefixRejected(const T& msg) {
  const auto d = bytes(msg);
  ASSERT_EQ(check<T>(d), "") << T::getTypeName();
  for (size_t n = 0; n < d.size(); ++n) {
    const std::vector<std::uint8_t> cut(d.begin(), d.begin() + static_cast<long>(n));
    EXPECT_NE(check<T>(cut), "") << T::getTypeName() << " cut at " << n;
  }
  auto longer = d;
  longer.push_back(0);
  EXPECT_NE(check<T>(longer).find("bytes after the end"), std::string::npos) << T::getTypeName();
}

}  // namespace

TEST(Wire, GoodMessagesPassAndEveryPrefixIsRejected) {
  everyPrefixRejected(header(1, "world"));
  everyPrefixRejected(depth());
  everyPrefixRejected(tetra());
  everyPrefixRejected(ring());
  ropecage::ring_set_t rs;
  rs.header = header(5, "w");
  rs.mesh = tetra();
  rs.num_rings = 2;
  rs.rings = {ring(), ring()};
  everyPrefixRejected(rs);
  everyPrefixRejected(graspSet());
  everyPrefixRejected(status());
  ropecage::point_cloud_t pc{};
  pc.header = header(5, "w");
  pc.sensor_pose.orientation[0] = 1;
  pc.width = 2;
  pc.height = 1;
  pc.num_points = 2;
  pc.x = pc.y = pc.z = {0.f, NAN};
  pc.num_colors = 0;
  everyPrefixRejected(pc);
}

// After the 8-byte fingerprint, header_t is utime, seq, then frame_name's
// int32 length at byte 24; with frame "w" (length 2) the next field is at 30.
TEST(Wire, OverClaimingCountsAndStringLengthsNameTheField) {
  auto m = bytes(tetra());
  putInt32(m, 30, 1 << 29);
  EXPECT_EQ(check<ropecage::mesh_t>(m), "mesh_t.num_vertices: 536870912 exceeds the limit of 67108864");
  putInt32(m, 30, 1000);  // under the limit, over the bytes left
  EXPECT_NE(check<ropecage::mesh_t>(m).find("mesh_t.num_vertices: 1000 needs 24000 bytes"), std::string::npos)
      << check<ropecage::mesh_t>(m);
  putInt32(m, 30, -1);
  EXPECT_NE(check<ropecage::mesh_t>(m).find("mesh_t.num_vertices: -1 is negative"), std::string::npos);
  m = bytes(tetra());
  putInt32(m, 24, std::numeric_limits<std::int32_t>::min());
  EXPECT_NE(check<ropecage::mesh_t>(m).find("mesh_t.header.frame_name: length -2147483648"), std::string::npos)
      << check<ropecage::mesh_t>(m);
  putInt32(m, 24, 0x7fffffff);
  EXPECT_NE(check<ropecage::mesh_t>(m).find("frame_name"), std::string::npos);

  // A small ring set claiming 100,000,000 rings: rejected by arithmetic, before any walk.
  ropecage::ring_set_t rs;
  rs.header = header(5, "w");
  rs.mesh = tetra();
  rs.num_rings = 0;
  auto r = bytes(rs);
  putInt32(r, r.size() - 4, 100000000);
  EXPECT_EQ(check<ropecage::ring_set_t>(r), "ring_set_t.num_rings: 100000000 exceeds the limit of 67108864");
  putInt32(r, r.size() - 4, 1000000);
  EXPECT_NE(check<ropecage::ring_set_t>(r).find("ring_set_t.num_rings: 1000000 needs 91000000 bytes"),
            std::string::npos)
      << check<ropecage::ring_set_t>(r);

  // A string length that points past the end inside a nested ring.
  rs.num_rings = 1;
  rs.rings = {ring()};
  r = bytes(rs);
  const size_t details_len_at = r.size() - 4 - 3;  // "{}\0" is the last string
  putInt32(r, details_len_at, 1000);
  EXPECT_NE(check<ropecage::ring_set_t>(r).find("ring_set_t.rings[0].details_json"), std::string::npos)
      << check<ropecage::ring_set_t>(r);
}

// The overflow: 65536 x 65536 with 0 pixels (int32 width*height wraps to 0).
TEST(Wire, DepthFrameSizesAreCheckedIn64Bits) {
  auto f = depth();
  f.width = f.height = 65536;
  f.num_pixels = 0;
  f.depth.clear();
  EXPECT_NE(check<ropecage::depth_frame_t>(bytes(f)).find("65536x65536 does not match num_pixels = 0"),
            std::string::npos);
  f = depth();
  f.fx = INFINITY;
  EXPECT_NE(check<ropecage::depth_frame_t>(bytes(f)).find("not finite"), std::string::npos);
  f = depth();
  f.sensor_pose.position[1] = NAN;
  EXPECT_NE(check<ropecage::depth_frame_t>(bytes(f)).find("depth_frame_t.sensor_pose.position"), std::string::npos);
}

TEST(Wire, NonFiniteValuesAfterDecodingAreRejected) {
  auto m = tetra();
  m.vertices[2][1] = NAN;
  EXPECT_NE(check<ropecage::mesh_t>(bytes(m)).find("mesh_t.vertices[2] is not finite"), std::string::npos);
  auto r = ring();
  r.length = INFINITY;
  EXPECT_NE(check<ropecage::ring_t>(bytes(r)).find("ring_t.length"), std::string::npos);
  auto g = graspSet();
  g.grasps[0].position[0] = NAN;
  EXPECT_NE(check<ropecage::grasp_set_t>(bytes(g)).find("grasp_set_t.grasps[0]"), std::string::npos);
}

