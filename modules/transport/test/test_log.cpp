// Sensor messages and LCM event logs: exact round trips, determinism,
// corrupt logs, the bundled datasets, lcm-logplayer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "ropecage/core/shapes.hpp"
#include "ropecage/sensing/backproject.hpp"
#include "ropecage/sensing/simulator.hpp"
#include "ropecage/testing/files.hpp"
#include "ropecage/transport/log.hpp"
#include "ropecage/transport/views.hpp"
#include "ropecage/testing/errors.hpp"

using namespace ropecage;
using namespace ropecage::sensing;
using namespace ropecage::transport;
namespace fs = std::filesystem;

namespace {

const std::string kData = ROPECAGE_DATA_DIR;
const std::string kLogs = kData + "/logs";

using ropecage::test::slurp;
using ropecage::test::tempPath;

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

using ropecage::test::expectInputError;

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Poses through pose_t (a quaternion): equal to rounding.
bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return a.isApprox(b, 1e-14); }

void expectSameFrame(const DepthFrame& a, const DepthFrame& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.frame_name, b.frame_name);
  EXPECT_TRUE(samePose(a.sensor_pose, b.sensor_pose));
  EXPECT_TRUE(a.intrinsics == b.intrinsics);
  EXPECT_EQ(a.depth_scale, b.depth_scale);
  EXPECT_TRUE(sameBits(a.depth, b.depth));
}

/// Views through point_cloud_t (float coordinates): `a` already float-valued.
void expectSameView(const View& a, const View& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.frame_name, b.frame_name);
  EXPECT_TRUE(samePose(a.sensor_pose, b.sensor_pose));
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    if (!a.points[i].allFinite()) {
      EXPECT_FALSE(b.points[i].allFinite());
      continue;
    }
    EXPECT_EQ(a.points[i], b.points[i]) << i;
  }
  EXPECT_TRUE(sameBits(a.rgb, b.rgb));
}

/// The view with float-valued coordinates (what point_cloud_t carries).
View asFloats(View v) {
  for (auto& p : v.points) p = p.cast<float>().cast<double>();
  return v;
}

std::vector<DepthFrame> smallSequence(std::uint64_t seed) {
  const DepthSimulator sim(core::shapes::testObject("mug"));
  SequenceOptions o;
  o.seed = seed;
  o.render.intrinsics = Intrinsics{160, 120, 131.25, 131.25, 79.5, 59.5};
  return simulateSequence(sim, circleViews(Vec3(0, 0, 0.05), ViewCircle{5, 0.5, 0.35, 10}), o);
}

View oddView() {
  View c;
  c.utime = 1234567890123456;
  c.seq = 77;
  c.frame_name = "kinect";
  c.sensor_pose.translation() = Vec3(0.1, -0.2, 1.0 / 3.0);
  c.sensor_pose.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  c.width = 4;
  c.height = 3;
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(-2, 2);
  for (int i = 0; i < 12; ++i) {
    c.points.emplace_back(u(g), u(g), u(g));
    c.rgb.push_back(g() & 0xFFFFFF);
  }
  c.points[3] = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  c.points[5].x() = std::numeric_limits<float>::denorm_min();
  c.points[7].z() = -0.0;
  return c;
}

}  // namespace

TEST(Log, DepthFramesRoundTripExactly) {
  const auto frames = smallSequence(3);
  const std::string path = tempPath("depth.lcmlog");
  writeLog(path, kDepthChannel, frames);
  const auto events = readLog(path);
  ASSERT_EQ(events.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(events[i].channel, "ROPECAGE_DEPTH");
    EXPECT_EQ(events[i].eventnum, static_cast<std::int64_t>(i));
    EXPECT_EQ(events[i].timestamp, frames[i].utime) << "event time = message utime";
    EXPECT_EQ(events[i].type(), "depth_frame_t");
    expectSameFrame(decodeDepthFrame(events[i]), frames[i]);
  }
  EXPECT_EQ(frames[1].utime - frames[0].utime, 100000);
  EXPECT_EQ(frames[4].seq, 4);
}

// The check: a log written then read back gives the same clouds bit for bit.
TEST(Log, CloudsRoundTripBitForBit) {
  std::vector<View> clouds;
  for (const auto& f : smallSequence(4)) {
    clouds.push_back(asFloats(dropMissing(backProject(f))));
    clouds.push_back(asFloats(backProject(f)));  // organized, NaN for missing pixels
  }
  clouds.push_back(oddView());
  const std::string path = tempPath("clouds.lcmlog");
  writeLog(path, kCloudChannel, clouds);
  const auto events = readLog(path);
  ASSERT_EQ(events.size(), clouds.size());
  for (size_t i = 0; i < clouds.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(events[i].channel, "ROPECAGE_CLOUD");
    EXPECT_EQ(events[i].type(), "point_cloud_t");
    EXPECT_EQ(events[i].timestamp, clouds[i].utime);
    expectSameView(clouds[i], decodeView(events[i]));
  }
  // And writing the decoded clouds again gives the same clouds (poses to
  // rounding: they pass through a rotation matrix).
  std::vector<View> again;
  for (const auto& e : events) again.push_back(decodeView(e));
  const std::string path2 = tempPath("clouds2.lcmlog");
  writeLog(path2, kCloudChannel, again);
  const auto events2 = readLog(path2);
  ASSERT_EQ(events2.size(), events.size());
  for (size_t i = 0; i < events.size(); ++i) expectSameView(again[i], decodeView(events2[i]));
}

// The check: the same seed gives identical logs.
TEST(Log, SameSeedGivesIdenticalLogBytes) {
  const std::string a = tempPath("a.lcmlog"), b = tempPath("b.lcmlog"), c = tempPath("c.lcmlog");
  writeLog(a, kDepthChannel, smallSequence(9));
  writeLog(b, kDepthChannel, smallSequence(9));
  writeLog(c, kDepthChannel, smallSequence(10));
  const std::string ba = slurp(a), bb = slurp(b), bc = slurp(c);
  EXPECT_GT(ba.size(), 5u * 160 * 120 * 2);
  EXPECT_TRUE(ba == bb) << "same seed, different bytes";
  EXPECT_EQ(ba.size(), bc.size());
  EXPECT_FALSE(ba == bc) << "another seed gives other noise";
}

TEST(Log, DepthOverInt16IsRejected) {
  DepthFrame f;
  f.intrinsics = Intrinsics{2, 1, 1, 1, 0.5, 0};
  f.depth = {1, 40000};
  expectInputError([&] { toLcm(f); }, {"> 32767"});
  f.depth = {1};
  expectInputError([&] { toLcm(f); }, {"1 depth values for a 2x1 image"});
  View c = oddView();
  c.width = 5;
  expectInputError([&] { toLcm(c); }, {"does not match 12 points"});
}

TEST(Log, CorruptLogsAreInputErrors) {
  const std::string garbage = tempPath("garbage.lcmlog");
  spit(garbage, std::string(1000, 'x'));
  expectInputError([&] { readLog(garbage); }, {garbage});
  const std::string empty = tempPath("empty.lcmlog");
  spit(empty, "");
  expectInputError([&] { readLog(empty); }, {empty});
  expectInputError([&] { readLog(tempPath("missing.lcmlog")); }, {"missing.lcmlog: no such log file"});
  expectInputError([&] { LogWriter w(tempPath("no/such/dir/x.lcmlog")); }, {"does not exist"});

  // A log cut in the middle of an event: the complete events before it are read.
  const std::string whole = tempPath("whole.lcmlog");
  writeLog(whole, kDepthChannel, smallSequence(1));
  const std::string bytes = slurp(whole);
  const std::string cut = tempPath("cut.lcmlog");
  spit(cut, bytes.substr(0, bytes.size() - 1000));
  EXPECT_EQ(readLog(cut).size(), 4u);
  // An event header that claims more bytes than the file holds is refused
  // before anything is allocated (the first event: nothing to keep).
  std::string huge = bytes;
  huge[24] = 0x7f;  // data length of event 0 ~ 2^31
  const std::string claim = tempPath("claim.lcmlog");
  spit(claim, huge);
  expectInputError([&] { readLog(claim); }, {"bytes left in the file"});
  std::string desync = bytes;
  desync[0] = 0;
  spit(claim, desync);
  expectInputError([&] { readLog(claim); }, {"event 0 at byte 0: bad sync word"});

  // Payload damage: a wrong type, a truncated payload, an absurd array count.
  auto events = readLog(whole);
  expectInputError([&] { decodeView(events[0], "whole event 0"); }, {"whole event 0: channel ROPECAGE_DEPTH does not carry a point_cloud_t"});
  LogEvent e = events[0];
  e.data.resize(e.data.size() / 2);
  expectInputError([&] { decodeDepthFrame(e, "half"); }, {"half: truncated or corrupt depth_frame_t"});
  e = events[0];
  const size_t name_len = 6;  // "world" + NUL
  const size_t count_at = 8 + 16 + 4 + name_len + 56 + 8 + 40;
  ASSERT_EQ(e.data[count_at + 3] | (e.data[count_at + 2] << 8), 160 * 120);
  e.data[count_at] = 0x7f;  // num_pixels ~ 2e9: must not allocate gigabytes
  expectInputError([&] { decodeDepthFrame(e, "big"); }, {"big: truncated or corrupt"});
  e.data[count_at] = 0xff;  // negative count
  expectInputError([&] { decodeDepthFrame(e, "negative"); }, {"negative: truncated or corrupt"});
  LogEvent junk;
  junk.channel = "X";
  junk.data = {1, 2, 3};
  EXPECT_EQ(junk.type(), "unknown");
  expectInputError([&] { decodeDepthFrame(junk); }, {"fingerprint mismatch"});
}

// ------------------------------------------------------------ bundled datasets

struct Bundled {
  const char* file;
  const char* channel;
  const char* type;
  size_t events;
};
const Bundled kBundled[] = {{"sim_spool.lcmlog", "ROPECAGE_DEPTH", "depth_frame_t", 16},
                            {"sim_mug.lcmlog", "ROPECAGE_DEPTH", "depth_frame_t", 16},
                            {"sim_eight.lcmlog", "ROPECAGE_DEPTH", "depth_frame_t", 16},
                            {"kinect_coffee_mug.lcmlog", "ROPECAGE_CLOUD", "point_cloud_t", 1}};

TEST(Bundled, LogsAreSmallAndDecode) {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kData))
    if (entry.is_regular_file()) total += entry.file_size();
  EXPECT_LE(total, 30u * 1000 * 1000) << "datasets/ must stay under 30 MB";
  for (const auto& b : kBundled) {
    SCOPED_TRACE(b.file);
    const std::string path = kLogs + "/" + b.file;
    ASSERT_TRUE(fs::exists(path));
    EXPECT_LE(fs::file_size(path), 5u * 1000 * 1000);
    const auto events = readLog(path);
    ASSERT_EQ(events.size(), b.events);
    std::int64_t last = std::numeric_limits<std::int64_t>::min();
    for (size_t i = 0; i < events.size(); ++i) {
      EXPECT_EQ(events[i].channel, b.channel);
      EXPECT_EQ(events[i].type(), b.type);
      EXPECT_GT(events[i].timestamp, last);
      last = events[i].timestamp;
      if (std::string(b.type) == "depth_frame_t") {
        const DepthFrame f = decodeDepthFrame(events[i]);
        EXPECT_EQ(f.seq, static_cast<std::int64_t>(i));
        EXPECT_EQ(f.utime, events[i].timestamp);
        EXPECT_EQ(f.frame_name, "world");
        EXPECT_EQ(f.depth_scale, 0.001);
        EXPECT_EQ(f.intrinsics.fx, 525.0);
        EXPECT_GT(f.validPixels(), 0.5 * f.depth.size());
        // The object (above the table) is in view and the table is at z = 0.
        int object = 0, table = 0;
        for (const Vec3& p : backProject(f).worldPoints()) {
          if (!p.allFinite()) continue;
          object += p.z() > 0.02;
          table += std::abs(p.z()) < 0.01;
        }
        EXPECT_GT(object, 1500);
        EXPECT_GT(table, 5000);
      } else {
        const View c = decodeView(events[i]);
        EXPECT_EQ(c.size(), 4382);
        EXPECT_EQ(c.rgb.size(), 4382u);
        // The file's points are in the Kinect's own frame (z up), VIEWPOINT identity.
        EXPECT_TRUE(c.sensor_pose.matrix().isIdentity(1e-12));
      }
    }
  }
}

TEST(Bundled, LcmLogplayerIsInstalledAndReplaysTheLogsInProcess) {
  const std::string player = ROPECAGE_LCM_LOGPLAYER;
  ASSERT_FALSE(player.empty()) << "lcm-logplayer not found at configure time (package liblcm-bin)";
  ASSERT_TRUE(fs::exists(player)) << player;
  const std::string out = tempPath("player.txt");
  [[maybe_unused]] const int help_rc = std::system((player + " --help > " + out + " 2>&1").c_str());  // LCM 1.3: exit 1

  EXPECT_NE(slurp(out).find("Reads packets from an LCM log file"), std::string::npos) << slurp(out);
  // memq:// is LCM's in-process provider: the log is opened, parsed and
  // "published" without a single network packet.
  for (const auto& b : kBundled) {
    SCOPED_TRACE(b.file);
    const std::string cmd =
        "timeout 60 " + player + " --verbose --speed 1000 --lcm-url memq:// " + kLogs + "/" + b.file + " > " + out + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out);
    const std::string text = slurp(out);
    size_t lines = 0;
    for (size_t p = text.find(std::string("Channel ") + b.channel); p != std::string::npos;
         p = text.find(std::string("Channel ") + b.channel, p + 1))
      ++lines;
    EXPECT_EQ(lines, b.events) << text;
  }
}
