#include <gtest/gtest.h>

#include <cmath>

#include "ropecage/core/shapes.hpp"
#include "ropecage/depth_frame_t.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/plan/plan.hpp"
#include "ropecage/transport/convert.hpp"
#include "ropecage/transport/transport.hpp"

using namespace ropecage;
using transport::RawMessage;

namespace {

template <class T>
RawMessage encode(const T& msg, const std::string& channel = "CH") {
  RawMessage m;
  m.channel = channel;
  m.data.resize(msg.getEncodedSize());
  msg.encode(m.data.data(), 0, static_cast<int>(m.data.size()));
  return m;
}

/// encode → decode gives the same bytes again; a flipped byte in the
/// fingerprint and a truncation both fail with a message naming the type.
template <class T>
void roundTrip(const T& msg) {
  const RawMessage raw = encode(msg);
  T back;
  std::string err;
  ASSERT_TRUE(transport::decode(raw, &back, &err)) << err;
  EXPECT_EQ(encode(back).data, raw.data) << T::getTypeName();
  RawMessage corrupt = raw;
  corrupt.data[0] ^= 0x5a;  // fingerprint
  EXPECT_FALSE(transport::decode(corrupt, &back, &err));
  EXPECT_NE(err.find(std::string("not a valid ") + T::getTypeName()), std::string::npos) << err;
  RawMessage truncated = raw;
  truncated.data.resize(raw.data.size() / 2);
  EXPECT_FALSE(transport::decode(truncated, &back, &err)) << T::getTypeName();
}

ropecage::mesh_t spoolMessage() {
  const auto s = core::shapes::spool(0.05, 0.02, 0.1, 24, 32);
  return transport::toMeshMessage(transport::makeHeader(7, "world"), s, core::Vec3::UnitZ(), 0.0, true,
                                  "closed orientable 2-manifold", 0);
}

}  // namespace

TEST(Messages, EveryTypeRoundTripsAndRejectsCorruptBytes) {
  roundTrip(transport::makeHeader(3, "world", 123456));
  ropecage::point_cloud_t pc{};  // value-initialised: the checked decoding rejects garbage in an unset field
  pc.header = transport::makeHeader(1, "world");
  pc.width = 3;
  pc.height = 1;
  pc.num_points = 3;
  pc.x = {0.f, 1.f, NAN};
  pc.y = {0.f, 2.f, 0.f};
  pc.z = {1.f, 3.f, 0.f};
  pc.num_colors = 0;
  pc.sensor_pose.orientation[0] = 1;
  roundTrip(pc);
  ropecage::depth_frame_t df{};
  df.header = transport::makeHeader(2, "world");
  df.width = 2;
  df.height = 2;
  df.num_pixels = 4;
  df.depth = {0, 1000, 1200, 32000};
  df.fx = df.fy = 525;
  df.cx = 0.5;
  df.cy = 0.5;
  df.depth_scale = 0.001;
  roundTrip(df);
  const auto mesh = spoolMessage();
  roundTrip(mesh);
  const auto in = transport::fromMeshMessage(mesh);
  const plan::MeshPlan plan = plan::planRingsOnMesh(in.soup, in.up, in.ground_height, {});
  roundTrip(transport::toRingSetMessage(transport::makeHeader(7, "world"), mesh, plan));
  ropecage::grasp_set_t gs{};
  gs.header = transport::makeHeader(9, "world");
  gs.num_grasps = 1;
  gs.grasps.resize(1);
  gs.grasps[0].reason = "table collision";
  gs.status = "0 accepted of 1";
  roundTrip(gs);
  roundTrip(transport::makeStatus("rc-rings", mesh.header, false, "mesh_t: the mesh has no triangles", 1.5));
}

TEST(Messages, MeshMessageChecksEveryValue) {
  auto m = spoolMessage();
  const auto in = transport::fromMeshMessage(m);
  EXPECT_EQ(in.soup.points.size(), static_cast<size_t>(m.num_vertices));
  EXPECT_EQ(in.soup.triangles.size(), static_cast<size_t>(m.num_triangles));
  auto expectError = [](const ropecage::mesh_t& bad, const std::string& what) {
    try {
      transport::fromMeshMessage(bad);
      FAIL() << "no error for " << what;
    } catch (const core::InputError& e) {
      EXPECT_EQ(std::string(e.what()), what);
    }
  };
  auto nan = m;
  nan.vertices[12][1] = NAN;
  expectError(nan, "mesh_t: vertex 12 has a non-finite coordinate");
  auto range = m;
  range.triangles[5][2] = m.num_vertices;
  expectError(range, "mesh_t: triangle 5 refers to vertex " + std::to_string(m.num_vertices) + " but the mesh has " +
                         std::to_string(m.num_vertices) + " vertices");
  auto count = m;
  count.num_vertices += 1;
  expectError(count, "mesh_t: array sizes do not match num_vertices/num_triangles");
  auto up = m;
  up.up[0] = up.up[1] = up.up[2] = 0;
  expectError(up, "mesh_t: up must be a finite non-zero vector");
  auto empty = m;
  empty.num_triangles = 0;
  empty.triangles.clear();
  expectError(empty, "mesh_t: the mesh has no triangles");
}

TEST(InMemoryTransport, DeliversTypedMessagesAndReportsUndecodableOnes) {
  transport::InMemoryTransport t;
  int got = 0;
  std::string error;
  transport::subscribe<ropecage::stage_status_t>(
      t, "STATUS", [&](const ropecage::stage_status_t& s, const RawMessage&) { got += s.ok ? 1 : 0; },
      [&](const std::string& e, const RawMessage&) { error = e; });
  transport::publish(t, "STATUS", transport::makeStatus("x", transport::makeHeader(1, "w"), true, "", 0));
  transport::publish(t, "OTHER", transport::makeStatus("x", transport::makeHeader(2, "w"), true, "", 0));
  t.inject("STATUS", {1, 2, 3});
  EXPECT_EQ(t.handle(0), 3);
  EXPECT_EQ(got, 1);
  EXPECT_EQ(error,
            "undecodable message on STATUS: not a valid stage_status_t (3 bytes): stage_status_t fingerprint: "
            "truncated (3 bytes left, 8 needed)");
  EXPECT_EQ(t.publishedOn("OTHER").size(), 1u);
  EXPECT_EQ(t.handle(0), 0);
}

// The real LCM transport, in-process (memq://, no network): each subscriber
// gets the bytes published on its channel and only those. This runs liblcm's
// C++ subscription callback, which GCC's -fsanitize=vptr once miscompiled (a
// null handler object: every instrumented stage died on its first message;
// CMakeLists.txt ROPECAGE_NO_VPTR_CHECK), so the sanitizer CI set covers it.
TEST(LcmTransport, DeliversEachChannelToItsSubscriberInProcess) {
  const auto t = transport::makeLcmTransport("memq://");
  std::vector<RawMessage> a, b;
  t->subscribe("A", [&](const RawMessage& m) { a.push_back(m); });
  t->subscribe("B", [&](const RawMessage& m) { b.push_back(m); });
  const std::uint8_t bytes_a[] = {1, 2, 3, 4, 5};
  const std::uint8_t bytes_b[] = {9, 8};
  t->publish("A", bytes_a, sizeof bytes_a);
  t->publish("B", bytes_b, sizeof bytes_b);
  t->publish("C", bytes_b, sizeof bytes_b);  // nobody listens
  for (int i = 0; i < 50 && (a.empty() || b.empty()); ++i) t->handle(100);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].channel, "A");
  EXPECT_EQ(a[0].data, std::vector<std::uint8_t>(bytes_a, bytes_a + sizeof bytes_a));
  EXPECT_EQ(b[0].channel, "B");
  EXPECT_EQ(b[0].data, std::vector<std::uint8_t>(bytes_b, bytes_b + sizeof bytes_b));
}

// The ring set carries what the grasp stage plans with: back from the
// message, every ring has its component, cage kind, rank, lengths, sides and
// surface locations (which reproduce its positions on the mesh), and its
// result.json entry.
TEST(Messages, RingSetRoundTripKeepsWhatGraspingNeeds) {
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 32, 64);
  const auto two = core::shapes::concatenate({spool, core::shapes::translate(spool, core::Vec3(0.3, 0, 0))});
  const auto msg = transport::toMeshMessage(transport::makeHeader(3, "world"), two, core::Vec3::UnitZ(), 0.0, true, "", 0);
  const plan::MeshPlan plan = plan::planRingsOnMesh(two, core::Vec3::UnitZ(), 0.0, {});
  ASSERT_EQ(plan.components.size(), 2u);
  ASSERT_GT(plan.rings(), 1);
  const auto set = transport::toRingSetMessage(msg.header, msg, plan);
  EXPECT_EQ(set.num_rings, plan.rings());
  core::TriangleSoup soup;
  const plan::MeshPlan back = transport::meshPlanFromMessage(set, &soup);
  ASSERT_EQ(back.components.size(), 2u);
  EXPECT_EQ(soup.points.size(), two.points.size());
  for (size_t c = 0; c < 2; ++c) {
    const auto& a = plan.components[c].plan.rings;
    const auto& b = back.components[c].plan.rings;
    ASSERT_EQ(a.size(), b.size());
    const auto& pts = back.components[c].component.soup.points;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].length, b[i].length);
      EXPECT_EQ(a[i].cage, b[i].cage);
      EXPECT_EQ(a[i].rank, b[i].rank);
      EXPECT_EQ(a[i].caging.separating, b[i].caging.separating);
      ASSERT_EQ(a[i].points.size(), b[i].points.size());
      for (size_t k = 0; k < b[i].points.size(); ++k) {
        const auto& q = b[i].points[k];
        const core::Vec3 at = q.onVertex() ? pts[q.vertex] : core::Vec3((1 - q.t) * pts[q.a] + q.t * pts[q.b]);
        EXPECT_LT((at - q.position).norm(), 1e-12) << "ring " << i << " point " << k;
      }
    }
  }
  const auto j = nlohmann::json::parse(set.rings[0].details_json);
  EXPECT_EQ(j["length"].get<double>(), set.rings[0].length);
  // Bad messages name the ring and the field.
  auto bad = set;
  bad.rings[1].component = 5;
  try {
    transport::meshPlanFromMessage(bad, nullptr);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "ring_set_t: ring 1: component 5 out of range (2 components)");
  }
  bad = set;
  bad.rings[0].cage = "maybe";
  EXPECT_THROW(transport::meshPlanFromMessage(bad, nullptr), core::InputError);
}

// Alternates travel after their ring (alternate_of) and come back inside it,
// so rc-grasp can fall back on them as rc-plan does.
TEST(Messages, RingSetCarriesAlternatesAfterTheirRing) {
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 32, 64);
  const auto msg = transport::toMeshMessage(transport::makeHeader(4, "world"), spool, core::Vec3::UnitZ(), 0.0, true, "", 0);
  plan::MeshPlan plan = plan::planRingsOnMesh(spool, core::Vec3::UnitZ(), 0.0, {});
  auto& rings = plan.components.at(0).plan.rings;
  ASSERT_FALSE(rings.empty());
  rings::PlannedRing alt = rings[0];
  alt.length *= 1.5;
  rings[0].alternates = {alt, alt};
  const auto set = transport::toRingSetMessage(msg.header, msg, plan);
  ASSERT_EQ(set.num_rings, static_cast<int32_t>(rings.size() + 2));
  EXPECT_EQ(set.rings[0].alternate_of, -1);
  EXPECT_EQ(set.rings[1].alternate_of, 0);
  EXPECT_EQ(set.rings[2].alternate_of, 0);
  // The ring's details_json holds its alternates; an alternate's holds none.
  EXPECT_EQ(nlohmann::json::parse(set.rings[0].details_json)["alternates"]["count"].get<int>(), 2);
  EXPECT_FALSE(nlohmann::json::parse(set.rings[1].details_json).contains("alternates"));
  const plan::MeshPlan back = transport::meshPlanFromMessage(set, nullptr);
  const auto& b = back.components.at(0).plan.rings;
  ASSERT_EQ(b.size(), rings.size());
  ASSERT_EQ(b[0].alternates.size(), 2u);
  EXPECT_EQ(b[0].alternates[1].length, alt.length);
  EXPECT_EQ(b[0].alternates[1].points.size(), alt.points.size());
  auto bad = set;
  bad.rings[1].alternate_of = 3;
  try {
    transport::meshPlanFromMessage(bad, nullptr);
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "ring_set_t: ring 1: alternate_of 3 is not a ring before it (component 0 has 1 so far)");
  }
}
