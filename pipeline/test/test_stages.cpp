#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <new>

#include <stdexcept>

#include "ropecage/core/shapes.hpp"
#include "ropecage/core/validate.hpp"
#include "ropecage/pipeline/reconstruct_stage.hpp"
#include "ropecage/pipeline/stages.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/testing/scenes.hpp"
#include "ropecage/transport/views.hpp"
#include "ropecage/grasp_set_t.hpp"
#include "ropecage/ring_set_t.hpp"
#include "ropecage/stage_status_t.hpp"
#include "ropecage/transport/convert.hpp"

using namespace ropecage;

namespace {

ropecage::mesh_t meshMessage(const core::TriangleSoup& s, std::int64_t seq) {
  return transport::toMeshMessage(transport::makeHeader(seq, "world"), s, core::Vec3::UnitZ(), 0.0, true, "", 0);
}

std::vector<ropecage::stage_status_t> statuses(const transport::InMemoryTransport& t, const std::string& ch) {
  std::vector<ropecage::stage_status_t> out;
  for (const auto& m : t.publishedOn(ch)) {
    ropecage::stage_status_t s;
    EXPECT_TRUE(transport::decode(m, &s, nullptr));
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(RingsStage, SpoolMeshInRingSetOutWithTheNeckRing) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  pipeline::RingsStage stage(t, ch, {});
  const double r = 0.02;
  transport::publish(t, ch.mesh, meshMessage(core::shapes::spool(0.05, r, 0.1, 32, 64), 41));
  t.handle(0);
  const auto out = t.publishedOn(ch.rings);
  ASSERT_EQ(out.size(), 1u);
  ropecage::ring_set_t rs;
  ASSERT_TRUE(transport::decode(out[0], &rs, nullptr));
  EXPECT_EQ(rs.header.seq, 41);
  EXPECT_GT(rs.mesh.num_triangles, 0);
  bool neck = false;
  for (const auto& ring : rs.rings) neck = neck || std::abs(ring.length - 2 * M_PI * r) < 0.01 * 2 * M_PI * r;
  EXPECT_TRUE(neck);
  const auto st = statuses(t, ch.status);
  ASSERT_EQ(st.size(), 1u);
  EXPECT_TRUE(st[0].ok);
  EXPECT_EQ(st[0].input_seq, 41);
  EXPECT_EQ(st[0].stage, "rc-rings");
}

TEST(RingsStage, BadMessagesGiveOneErrorStatusEachAndTheStageGoesOn) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  pipeline::RingsStage stage(t, ch, {});
  t.inject(ch.mesh, {0xde, 0xad, 0xbe, 0xef});  // undecodable
  auto nan = meshMessage(core::shapes::icosphere(1.0, 1), 2);
  nan.vertices[3][0] = NAN;
  transport::publish(t, ch.mesh, nan);
  auto open = meshMessage(core::shapes::icosphere(1.0, 1), 3);
  open.triangles.pop_back();
  open.num_triangles -= 1;
  transport::publish(t, ch.mesh, open);
  transport::publish(t, ch.mesh, meshMessage(core::shapes::icosphere(1.0, 2), 4));  // fine: no rings
  t.handle(0);
  const auto st = statuses(t, ch.status);
  ASSERT_EQ(st.size(), 4u);
  EXPECT_FALSE(st[0].ok);
  EXPECT_EQ(st[0].reason,
            "undecodable message on ROPECAGE_MESH: not a valid mesh_t (4 bytes): mesh_t fingerprint: truncated (4 bytes "
            "left, 8 needed)");
  EXPECT_FALSE(st[1].ok);
  EXPECT_EQ(st[1].input_seq, 2);
  EXPECT_EQ(st[1].reason, "mesh_t: vertex 3 has a non-finite coordinate");  // checked inside the guard: seq known
  EXPECT_FALSE(st[2].ok);
  EXPECT_EQ(st[2].input_seq, 3);
  EXPECT_EQ(st[2].reason, "mesh is not a closed, orientable 2-manifold: 3 border edges in 1 hole");
  EXPECT_TRUE(st[3].ok);
  EXPECT_EQ(t.publishedOn(ch.rings).size(), 1u);
  EXPECT_EQ(stage.handled(), 4);
}

TEST(PipelineConfig, RejectsUnknownKeysAndChannels) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    FILE* f = std::fopen(p.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    return p;
  };
  const auto ok = pipeline::loadPipelineConfig(write("ok.yaml", "lcm_url: udpm://239.255.76.67:7667?ttl=0\nchannels:\n  mesh: M\n"));
  EXPECT_EQ(ok.channels.mesh, "M");
  EXPECT_EQ(ok.channels.rings, "ROPECAGE_RINGS");
  try {
    pipeline::loadPipelineConfig(write("bad.yaml", "channels:\n  meshes: M\n"));
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_STREQ(e.what(), "pipeline config: unknown channel 'channels.meshes' (known: cloud, depth, grasps, mesh, rings, status)");
  }
  EXPECT_THROW(pipeline::loadPipelineConfig(write("bad2.yaml", "lcm: x\n")), core::InputError);
}

TEST(GraspStage, RingSetInGraspSetOutAndBadInputGivesAnErrorStatus) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  pipeline::RingsStage rings(t, ch, {});
  pipeline::GraspStage grasps(t, ch, {});
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 32, 64);
  transport::publish(t, ch.mesh, meshMessage(spool, 5));
  t.handle(0);  // mesh -> rings
  t.handle(0);  // rings -> grasps
  const auto out = t.publishedOn(ch.grasps);
  ASSERT_EQ(out.size(), 1u);
  ropecage::grasp_set_t gs;
  ASSERT_TRUE(transport::decode(out[0], &gs, nullptr));
  EXPECT_EQ(gs.header.seq, 5);
  EXPECT_GT(gs.num_grasps, 0);
  for (size_t i = 1; i < gs.grasps.size(); ++i) EXPECT_GE(gs.grasps[i - 1].score, gs.grasps[i].score);
  // A ring set with a NaN normal: one error status from rc-grasp, nothing on the grasps channel.
  ropecage::ring_set_t bad;
  ASSERT_TRUE(transport::decode(t.publishedOn(ch.rings)[0], &bad, nullptr));
  bad.header.seq = 6;
  bad.rings[0].normals[0][1] = NAN;
  transport::publish(t, ch.rings, bad);
  t.handle(0);
  EXPECT_EQ(t.publishedOn(ch.grasps).size(), 1u);
  const auto st = statuses(t, ch.status);
  ASSERT_EQ(st.size(), 3u);  // rc-rings ok, rc-grasp ok, rc-grasp error
  EXPECT_EQ(st[2].stage, "rc-grasp");
  EXPECT_FALSE(st[2].ok);
  EXPECT_EQ(st[2].input_seq, 6);
  EXPECT_EQ(st[2].reason, "ring_set_t: ring 0: point 0 is not finite");
}

namespace {
ropecage::point_cloud_t cloudMessage(sensing::View v, std::int64_t seq) {
  v.seq = seq;
  return transport::toLcm(v);
}
}  // namespace

TEST(ReconstructStage, ViewsInClosedMeshOutAndBadViewsGiveErrors) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  const auto views = sensing::simulateTabletop(core::shapes::testObject("bottle"), test::smallSensors());
  ASSERT_EQ(views.size(), 3u);
  pipeline::ReconstructStage stage(t, ch, {}, 3);  // fuse the three views
  for (int i = 0; i < 3; ++i) transport::publish(t, ch.cloud, cloudMessage(views[i], 10 + i));
  auto bad = cloudMessage(views[0], 20);
  bad.sensor_pose.orientation[0] = NAN;
  transport::publish(t, ch.cloud, bad);
  auto sizes = cloudMessage(views[0], 21);
  sizes.width = 7;  // an organized 7 x 5 image cannot hold num_points points
  sizes.height = 5;
  transport::publish(t, ch.cloud, sizes);
  t.handle(0);
  const auto meshes = t.publishedOn(ch.mesh);
  ASSERT_EQ(meshes.size(), 1u);
  ropecage::mesh_t m;
  ASSERT_TRUE(transport::decode(meshes[0], &m, nullptr));
  EXPECT_EQ(m.header.seq, 12);
  EXPECT_TRUE(m.valid);
  const auto in = transport::fromMeshMessage(m);
  EXPECT_TRUE(core::validate(in.soup).ok());
  EXPECT_GT(in.up.z(), 0.99);  // the table plane
  const auto st = statuses(t, ch.status);
  ASSERT_EQ(st.size(), 5u);
  EXPECT_EQ(st[0].reason, "view 1 of 3 buffered");
  EXPECT_EQ(st[1].reason, "view 2 of 3 buffered");
  EXPECT_TRUE(st[2].ok);
  EXPECT_EQ(st[3].input_seq, 20);
  EXPECT_FALSE(st[3].ok);
  EXPECT_EQ(st[3].reason, "point_cloud_t seq 20: invalid pose (non-finite, or a zero quaternion)");
  EXPECT_EQ(st[4].input_seq, 21);
  EXPECT_EQ(st[4].reason, "point_cloud_t seq 21: width x height = 7x5 does not match num_points = 19200");
}

// The one error convention: whatever a stage's work throws, that input gets
// one error status (InputError: its message; anything else: "internal
// error: ..."), and the stage serves the next input.
TEST(Stages, EveryExceptionBecomesAnErrorStatusAndTheStageGoesOn) {
  struct Kind {
    std::function<void()> raise;
    std::string reason;
  };
  const std::vector<Kind> kinds = {
      {[] { throw core::InputError("bad input here"); }, "bad input here"},
      {[] { throw std::invalid_argument("an invalid argument"); }, "internal error: an invalid argument"},
      {[] { throw std::logic_error("a broken invariant"); }, "internal error: a broken invariant"},
      {[] { throw std::bad_alloc(); }, "internal error: std::bad_alloc"},
      {[] { throw 42; }, "internal error: unknown exception"},
  };
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 16, 32);
  const auto views = sensing::simulateTabletop(core::shapes::testObject("bottle"), test::smallSensors());
  for (const std::string which : {"rc-rings", "rc-grasp", "rc-reconstruct"}) {
    SCOPED_TRACE(which);
    transport::InMemoryTransport t;
    pipeline::Channels ch;
    pipeline::RingsStage rings(t, ch, {});
    pipeline::GraspStage grasps(t, ch, {});
    pipeline::ReconstructStage recon(t, ch, {}, 1);
    pipeline::StageBase* stage = which == "rc-rings" ? static_cast<pipeline::StageBase*>(&rings)
                                 : which == "rc-grasp" ? static_cast<pipeline::StageBase*>(&grasps)
                                                       : static_cast<pipeline::StageBase*>(&recon);
    size_t next = 0;
    stage->setInputHook([&](std::int64_t seq) {
      if (seq < 100) kinds[next++].raise();  // seqs >= 100 go through
    });
    auto feed = [&](std::int64_t seq) {
      if (which == "rc-reconstruct")
        transport::publish(t, ch.cloud, cloudMessage(views[0], seq));
      else
        transport::publish(t, ch.mesh, meshMessage(spool, seq));
      while (t.handle(0) > 0) {
      }
    };
    for (size_t k = 0; k < kinds.size(); ++k) feed(static_cast<std::int64_t>(k));
    feed(100);
    std::vector<ropecage::stage_status_t> mine;
    for (const auto& s : statuses(t, ch.status))
      if (s.stage == which) mine.push_back(s);
    ASSERT_EQ(mine.size(), kinds.size() + 1);
    for (size_t k = 0; k < kinds.size(); ++k) {
      EXPECT_FALSE(mine[k].ok);
      EXPECT_EQ(mine[k].input_seq, static_cast<std::int64_t>(k));
      EXPECT_EQ(mine[k].reason, kinds[k].reason);
    }
    EXPECT_TRUE(mine.back().ok) << mine.back().reason;
    EXPECT_EQ(mine.back().input_seq, 100);
    EXPECT_EQ(stage->handled(), static_cast<int>(kinds.size()) + 1);
  }
}

// Issue 10: a frame with two objects gives one mesh_t and one status per object (object_id,
// num_objects), and the later stages carry the object id into their results and statuses.
TEST(ReconstructStage, EveryObjectOfAFrameGetsItsMeshAndStatus) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  const auto a = core::shapes::icosphere(0.04, 3, core::Vec3(-0.07, 0, 0.04));
  const auto b = core::shapes::icosphere(0.03, 3, core::Vec3(0.08, 0, 0.03));
  const auto views = sensing::simulateTabletop(core::shapes::concatenate({a, b}), test::smallSensors());
  pipeline::ReconstructStage recon(t, ch, {}, 3);
  pipeline::RingsStage rings(t, ch, {});
  for (int i = 0; i < 3; ++i) transport::publish(t, ch.cloud, cloudMessage(views[i], 5 + i));
  while (t.handle(0) > 0) {
  }
  std::vector<int> ids;
  for (const auto& raw : t.publishedOn(ch.mesh)) {
    ropecage::mesh_t m;
    ASSERT_TRUE(transport::decode(raw, &m, nullptr));
    EXPECT_EQ(m.header.seq, 7);
    EXPECT_EQ(m.num_objects, 2);
    ids.push_back(m.object_id);
  }
  EXPECT_EQ(ids, (std::vector<int>{0, 1}));
  std::vector<int> recon_ids, ring_ids;
  for (const auto& s : statuses(t, ch.status)) {
    if (s.stage == "rc-reconstruct" && s.input_seq == 7) {
      EXPECT_TRUE(s.ok) << s.reason;
      EXPECT_EQ(s.num_objects, 2);
      recon_ids.push_back(s.object_id);
    }
    if (s.stage == "rc-rings") ring_ids.push_back(s.object_id);
  }
  EXPECT_EQ(recon_ids, (std::vector<int>{0, 1}));
  EXPECT_EQ(ring_ids, (std::vector<int>{0, 1}));
  for (const auto& raw : t.publishedOn(ch.rings)) {
    ropecage::ring_set_t rs;
    ASSERT_TRUE(transport::decode(raw, &rs, nullptr));
    EXPECT_GE(rs.mesh.object_id, 0);
  }
}

// A crash cannot publish a status, so the stage journals the seq it works on:
// the file holds it during the work and is gone after the status; a stage that
// starts and finds one (its previous run died) reports that seq as an error.
TEST(Stages, TheJournalReportsTheSeqACrashedRunDiedOn) {
  const std::string path = ::testing::TempDir() + "ropecage-test-rc-rings.journal";
  std::remove(path.c_str());
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 16, 32);
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  {
    pipeline::RingsStage rings(t, ch, {});
    EXPECT_EQ(rings.enableJournal(path), -1);  // no journal: nothing to report
    std::string during;
    rings.setInputHook([&](std::int64_t) {
      std::ifstream j(path);
      std::getline(j, during);
    });
    transport::publish(t, ch.mesh, meshMessage(spool, 41));
    while (t.handle(0) > 0) {
    }
    EXPECT_EQ(during, "41 world");
    EXPECT_FALSE(std::ifstream(path).good()) << "the journal outlived the status";
  }
  std::ofstream(path) << "42 world\n";  // as left by a run killed while working on seq 42
  pipeline::RingsStage restarted(t, ch, {});
  EXPECT_EQ(restarted.enableJournal(path), 42);
  const auto all = statuses(t, ch.status);
  ASSERT_FALSE(all.empty());
  EXPECT_FALSE(all.back().ok);
  EXPECT_EQ(all.back().input_seq, 42);
  EXPECT_EQ(all.back().stage, "rc-rings");
  EXPECT_EQ(all.back().reason, "stage restarted after a crash while working on seq 42");
  EXPECT_FALSE(std::ifstream(path).good());
}

// The smallest killers of the issue (a count above 2^29, a string length of
// -2^31) are one error status each, naming the field, and the stage goes on.
TEST(Stages, OverClaimingMessagesAreErrorStatusesNamingTheField) {
  transport::InMemoryTransport t;
  pipeline::Channels ch;
  pipeline::RingsStage rings(t, ch, {});
  pipeline::GraspStage grasps(t, ch, {});
  const auto spool = core::shapes::spool(0.05, 0.02, 0.1, 16, 32);
  transport::publish(t, ch.mesh, meshMessage(spool, 1));
  auto mesh = t.publishedOn(ch.mesh).back().data;
  auto put = [](std::vector<std::uint8_t>& d, size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) d[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
  };
  auto huge = mesh;
  put(huge, 24 + 4 + 6, 1u << 29);  // num_vertices after frame_name "world"
  auto negative = mesh;
  put(negative, 24, 0x80000000u);  // frame_name length -2^31
  t.inject(ch.mesh, huge);
  t.inject(ch.mesh, negative);
  t.inject(ch.rings, std::vector<std::uint8_t>(mesh.begin(), mesh.begin() + 28));
  while (t.handle(0) > 0) {
  }
  std::vector<std::string> reasons;
  for (const auto& s : statuses(t, ch.status))
    if (!s.ok) reasons.push_back(s.reason);
  ASSERT_EQ(reasons.size(), 3u);
  EXPECT_NE(reasons[0].find("mesh_t.num_vertices: 536870912 exceeds the limit"), std::string::npos) << reasons[0];
  EXPECT_NE(reasons[1].find("mesh_t.header.frame_name: length -2147483648"), std::string::npos) << reasons[1];
  EXPECT_NE(reasons[2].find("not a valid ring_set_t"), std::string::npos) << reasons[2];
  EXPECT_EQ(t.publishedOn(ch.rings).size(), 1u);  // the good mesh still got its ring set
}
