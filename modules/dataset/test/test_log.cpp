// LCM messages and event logs: exact round trips, determinism, corrupt logs,
// the bundled datasets, lcm-logplayer.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "test_support.hpp"
#include "ropecage/dataset/lcm_log.hpp"
#include "ropecage/dataset/simulator.hpp"

using namespace ropecage;
using namespace ropecage::dataset;
namespace fs = std::filesystem;

namespace {

const std::string kData = ROPECAGE_DATA_DIR;
const std::string kLogs = kData + "/logs";

using ropecage::dataset::testing::slurp;
using ropecage::dataset::testing::tempPath;

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

/// Expects `f` to throw core::InputError whose message contains `text`.
template <typename F>
void expectInputError(F f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << text << "')";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool sameBits(const Pose& a, const Pose& b) {
  return std::memcmp(a.position.data(), b.position.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.orientation.coeffs().data(), b.orientation.coeffs().data(), 4 * sizeof(double)) == 0;
}

void expectSameFrame(const DepthFrame& a, const DepthFrame& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.frame_name, b.frame_name);
  EXPECT_TRUE(sameBits(a.camera_pose, b.camera_pose));
  EXPECT_TRUE(a.intrinsics == b.intrinsics);
  EXPECT_EQ(a.depth_scale, b.depth_scale);
  EXPECT_TRUE(sameBits(a.depth, b.depth));
}

void expectSameCloud(const Cloud& a, const Cloud& b) {
  EXPECT_EQ(a.utime, b.utime);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.frame_name, b.frame_name);
  EXPECT_TRUE(sameBits(a.sensor_pose, b.sensor_pose));
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_TRUE(sameBits(a.x, b.x));  // NaN payloads included
  EXPECT_TRUE(sameBits(a.y, b.y));
  EXPECT_TRUE(sameBits(a.z, b.z));
  EXPECT_TRUE(sameBits(a.rgb, b.rgb));
}

std::vector<DepthFrame> smallSequence(std::uint64_t seed) {
  const DepthSimulator sim(builtinObject("mug"));
  SequenceOptions o;
  o.seed = seed;
  o.render.intrinsics = Intrinsics{160, 120, 131.25, 131.25, 79.5, 59.5};
  return simulateSequence(sim, circleViews(Vec3(0, 0, 0.05), ViewCircle{5, 0.5, 0.35, 10}), o);
}

Cloud oddCloud() {
  Cloud c;
  c.utime = 1234567890123456;
  c.seq = 77;
  c.frame_name = "kinect";
  c.sensor_pose.position = Vec3(0.1, -0.2, 1.0 / 3.0);
  c.sensor_pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  c.width = 4;
  c.height = 3;
  std::mt19937 g(5);
  std::uniform_real_distribution<float> u(-2, 2);
  for (int i = 0; i < 12; ++i) {
    c.x.push_back(u(g));
    c.y.push_back(u(g));
    c.z.push_back(u(g));
    c.rgb.push_back(static_cast<std::int32_t>(g() & 0xFFFFFF));
  }
  c.x[3] = c.y[3] = c.z[3] = std::numeric_limits<float>::quiet_NaN();
  c.x[5] = std::numeric_limits<float>::denorm_min();
  c.z[7] = -0.0f;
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
  std::vector<Cloud> clouds;
  for (const auto& f : smallSequence(4)) {
    clouds.push_back(depthToCloud(f, false));
    clouds.push_back(depthToCloud(f, true));  // organized, NaN for missing pixels
  }
  clouds.push_back(oddCloud());
  const std::string path = tempPath("clouds.lcmlog");
  writeLog(path, kCloudChannel, clouds);
  const auto events = readLog(path);
  ASSERT_EQ(events.size(), clouds.size());
  for (size_t i = 0; i < clouds.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(events[i].channel, "ROPECAGE_CLOUD");
    EXPECT_EQ(events[i].type(), "point_cloud_t");
    EXPECT_EQ(events[i].timestamp, clouds[i].utime);
    expectSameCloud(decodeCloud(events[i]), clouds[i]);
  }
  // And writing the decoded clouds again gives the same bytes.
  std::vector<Cloud> again;
  for (const auto& e : events) again.push_back(decodeCloud(e));
  const std::string path2 = tempPath("clouds2.lcmlog");
  writeLog(path2, kCloudChannel, again);
  EXPECT_EQ(slurp(path), slurp(path2));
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
  expectInputError([&] { toLcm(f); }, "exceeds 32767");
  f.depth = {1};
  expectInputError([&] { toLcm(f); }, "1 depth values for a 2x1 image");
  Cloud c = oddCloud();
  c.width = 5;
  expectInputError([&] { toLcm(c); }, "does not match 12 points");
}

TEST(Log, CorruptLogsAreInputErrors) {
  const std::string garbage = tempPath("garbage.lcmlog");
  spit(garbage, std::string(1000, 'x'));
  expectInputError([&] { readLog(garbage); }, garbage);
  const std::string empty = tempPath("empty.lcmlog");
  spit(empty, "");
  expectInputError([&] { readLog(empty); }, empty);
  expectInputError([&] { readLog(tempPath("missing.lcmlog")); }, "missing.lcmlog: no such log file");
  expectInputError([&] { LogWriter w(tempPath("no/such/dir/x.lcmlog")); }, "does not exist");

  // A log cut in the middle of an event: the complete events before it are read.
  const std::string whole = tempPath("whole.lcmlog");
  writeLog(whole, kDepthChannel, smallSequence(1));
  const std::string bytes = slurp(whole);
  const std::string cut = tempPath("cut.lcmlog");
  spit(cut, bytes.substr(0, bytes.size() - 1000));
  EXPECT_EQ(readLog(cut).size(), 4u);

  // Payload damage: a wrong type, a truncated payload, an absurd array count.
  auto events = readLog(whole);
  expectInputError([&] { decodeCloud(events[0], "whole event 0"); }, "whole event 0: channel ROPECAGE_DEPTH does not carry a point_cloud_t");
  LogEvent e = events[0];
  e.data.resize(e.data.size() / 2);
  expectInputError([&] { decodeDepthFrame(e, "half"); }, "half: truncated or corrupt depth_frame_t");
  e = events[0];
  const size_t name_len = 6;  // "world" + NUL
  const size_t count_at = 8 + 16 + 4 + name_len + 56 + 8 + 40;
  ASSERT_EQ(e.data[count_at + 3] | (e.data[count_at + 2] << 8), 160 * 120);
  e.data[count_at] = 0x7f;  // num_pixels ~ 2e9: must not allocate gigabytes
  expectInputError([&] { decodeDepthFrame(e, "big"); }, "big: truncated or corrupt");
  e.data[count_at] = 0xff;  // negative count
  expectInputError([&] { decodeDepthFrame(e, "negative"); }, "negative: truncated or corrupt");
  LogEvent junk;
  junk.channel = "X";
  junk.data = {1, 2, 3};
  EXPECT_EQ(junk.type(), "unknown");
  expectInputError([&] { decodeDepthFrame(junk); }, "fingerprint mismatch");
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
        const Cloud c = depthToCloud(f);
        int object = 0, table = 0;
        for (int k = 0; k < c.size(); ++k) {
          object += c.z[k] > 0.02f;
          table += std::abs(c.z[k]) < 0.01f;
        }
        EXPECT_GT(object, 1500);
        EXPECT_GT(table, 5000);
      } else {
        const Cloud c = decodeCloud(events[i]);
        EXPECT_EQ(c.size(), 4382);
        EXPECT_EQ(c.rgb.size(), 4382u);
        EXPECT_EQ(c.frame_name, "kinect");
        // Optical axis of the Kinect = +y of its frame.
        EXPECT_TRUE((c.sensor_pose.orientation.toRotationMatrix() * Vec3::UnitZ()).isApprox(Vec3::UnitY(), 1e-12));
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
