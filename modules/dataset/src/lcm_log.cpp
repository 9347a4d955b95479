// Depth frames and clouds <-> LCM messages, and LCM event logs (lcm::LogFile).
#include "ropecage/dataset/lcm_log.hpp"

#include <cstring>
#include <filesystem>

#include <lcm/lcm-cpp.hpp>

namespace ropecage::dataset {

using core::InputError;

namespace {

ropecage::pose_t toLcm(const Pose& p) {
  ropecage::pose_t m;
  for (int i = 0; i < 3; ++i) m.position[i] = p.position[i];
  m.orientation[0] = p.orientation.w();
  m.orientation[1] = p.orientation.x();
  m.orientation[2] = p.orientation.y();
  m.orientation[3] = p.orientation.z();
  return m;
}

Pose fromLcm(const ropecage::pose_t& m) {
  Pose p;
  p.position = Vec3(m.position[0], m.position[1], m.position[2]);
  p.orientation = Eigen::Quaterniond(m.orientation[0], m.orientation[1], m.orientation[2], m.orientation[3]);
  return p;
}

ropecage::header_t header(std::int64_t utime, std::int64_t seq, const std::string& frame_name) {
  ropecage::header_t h;
  h.utime = utime;
  h.seq = seq;
  h.frame_name = frame_name;
  return h;
}

template <typename Msg>
std::vector<std::uint8_t> encode(const Msg& msg) {
  std::vector<std::uint8_t> data(static_cast<size_t>(msg.getEncodedSize()));
  if (msg.encode(data.data(), 0, static_cast<int>(data.size())) != static_cast<int>(data.size()))
    throw std::runtime_error("LCM encode failed");
  return data;
}

// Big-endian int32 at `pos`, or -1 when out of bounds.
long long readInt32(const std::vector<std::uint8_t>& d, size_t pos) {
  if (pos + 4 > d.size()) return -1;
  const std::uint32_t v = (std::uint32_t(d[pos]) << 24) | (std::uint32_t(d[pos + 1]) << 16) |
                          (std::uint32_t(d[pos + 2]) << 8) | std::uint32_t(d[pos + 3]);
  return static_cast<std::int32_t>(v);
}

// lcm-gen's decoders resize arrays to the encoded count before checking it
// against the buffer, so a corrupt count could allocate gigabytes: check the
// counts against the payload size first. Layout after the 8-byte hash:
// header_t (utime 8, seq 8, frame_name: int32 length incl. NUL + bytes), pose_t (56).
bool countsFit(const std::vector<std::uint8_t>& d, bool depth) {
  const long long len = readInt32(d, 24);
  if (len < 0 || static_cast<size_t>(len) > d.size()) return false;
  const size_t after_pose = 28 + static_cast<size_t>(len) + 56;
  if (depth) {
    const size_t at = after_pose + 8 + 40;  // width, height; fx, fy, cx, cy, depth_scale
    const long long n = readInt32(d, at);
    return n >= 0 && at + 4 + 2 * static_cast<size_t>(n) <= d.size();
  }
  const size_t at = after_pose + 8;  // width, height
  const long long n = readInt32(d, at);
  if (n < 0 || at + 4 + 12 * static_cast<size_t>(n) > d.size()) return false;
  const size_t at_colors = at + 4 + 12 * static_cast<size_t>(n);
  const long long nc = readInt32(d, at_colors);
  return nc >= 0 && at_colors + 4 + 4 * static_cast<size_t>(nc) <= d.size();
}

template <typename Msg>
Msg decode(const LogEvent& e, const std::string& what, const char* type) {
  Msg msg;
  if (e.data.size() < 8 || e.type() != type)
    throw InputError(what + ": channel " + e.channel + " does not carry a " + type + " (fingerprint mismatch)");
  if (!countsFit(e.data, std::strcmp(type, "depth_frame_t") == 0))
    throw InputError(what + ": truncated or corrupt " + std::string(type) + " on channel " + e.channel);
  const int n = msg.decode(e.data.data(), 0, static_cast<int>(e.data.size()));
  if (n < 0) throw InputError(what + ": truncated or corrupt " + std::string(type) + " on channel " + e.channel);
  return msg;
}

std::int64_t hashOf(const std::vector<std::uint8_t>& data) {
  std::uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | data[i];
  return static_cast<std::int64_t>(h);
}

}  // namespace

ropecage::depth_frame_t toLcm(const DepthFrame& f) {
  const std::string what = "depth frame " + std::to_string(f.seq);
  f.intrinsics.validate(what);
  if (f.depth.size() != static_cast<size_t>(f.intrinsics.width) * f.intrinsics.height)
    throw InputError(what + ": " + std::to_string(f.depth.size()) + " depth values for a " +
                     std::to_string(f.intrinsics.width) + "x" + std::to_string(f.intrinsics.height) + " image");
  ropecage::depth_frame_t m;
  m.header = header(f.utime, f.seq, f.frame_name);
  m.camera_pose = toLcm(f.camera_pose);
  m.width = f.intrinsics.width;
  m.height = f.intrinsics.height;
  m.fx = f.intrinsics.fx;
  m.fy = f.intrinsics.fy;
  m.cx = f.intrinsics.cx;
  m.cy = f.intrinsics.cy;
  m.depth_scale = f.depth_scale;
  m.num_pixels = static_cast<int32_t>(f.depth.size());
  m.depth.resize(f.depth.size());
  for (size_t i = 0; i < f.depth.size(); ++i) {
    if (f.depth[i] > 32767)
      throw InputError(what + ": depth value " + std::to_string(f.depth[i]) + " at pixel " + std::to_string(i) +
                       " exceeds 32767 (int16 in depth_frame_t)");
    m.depth[i] = static_cast<int16_t>(f.depth[i]);
  }
  return m;
}

DepthFrame fromLcm(const ropecage::depth_frame_t& m) {
  DepthFrame f;
  f.utime = m.header.utime;
  f.seq = m.header.seq;
  f.frame_name = m.header.frame_name;
  f.camera_pose = fromLcm(m.camera_pose);
  f.intrinsics = Intrinsics{m.width, m.height, m.fx, m.fy, m.cx, m.cy};
  f.depth_scale = m.depth_scale;
  f.depth.resize(m.depth.size());
  for (size_t i = 0; i < m.depth.size(); ++i) f.depth[i] = m.depth[i] > 0 ? static_cast<std::uint16_t>(m.depth[i]) : 0;
  return f;
}

ropecage::point_cloud_t toLcm(const Cloud& c) {
  c.validate("cloud " + std::to_string(c.seq));
  ropecage::point_cloud_t m;
  m.header = header(c.utime, c.seq, c.frame_name);
  m.sensor_pose = toLcm(c.sensor_pose);
  m.width = c.width;
  m.height = c.height;
  m.num_points = c.size();
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
  m.num_colors = static_cast<int32_t>(c.rgb.size());
  m.rgb = c.rgb;
  return m;
}

Cloud fromLcm(const ropecage::point_cloud_t& m) {
  Cloud c;
  c.utime = m.header.utime;
  c.seq = m.header.seq;
  c.frame_name = m.header.frame_name;
  c.sensor_pose = fromLcm(m.sensor_pose);
  c.width = m.width;
  c.height = m.height;
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
  c.rgb = m.rgb;
  return c;
}

// ---------------------------------------------------------------- logs

LogWriter::LogWriter(const std::string& path) : path_(path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(path + ": cannot write the log: directory " + parent.string() + " does not exist");
  log_ = std::make_unique<lcm::LogFile>(path, "w");
  if (!log_->good()) throw InputError(path + ": cannot open the log for writing");
}

LogWriter::~LogWriter() = default;

void LogWriter::close() { log_.reset(); }

void LogWriter::writeRaw(const std::string& channel, std::int64_t timestamp, const std::vector<std::uint8_t>& data) {
  if (channel.empty()) throw InputError(path_ + ": empty channel name");
  if (!log_) throw InputError(path_ + ": the log is closed");
  lcm::LogEvent e;
  e.eventnum = events_;
  e.timestamp = timestamp;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(data.size());
  e.data = const_cast<std::uint8_t*>(data.data());
  if (log_->writeEvent(&e) != 0) throw InputError(path_ + ": write failed (disk full?)");
  ++events_;
}

void LogWriter::write(const std::string& channel, const DepthFrame& frame) {
  writeRaw(channel, frame.utime, encode(toLcm(frame)));
}

void LogWriter::write(const std::string& channel, const Cloud& cloud) {
  writeRaw(channel, cloud.utime, encode(toLcm(cloud)));
}

std::string LogEvent::type() const {
  if (data.size() < 8) return "unknown";
  const std::int64_t h = hashOf(data);
  if (h == ropecage::depth_frame_t::getHash()) return "depth_frame_t";
  if (h == ropecage::point_cloud_t::getHash()) return "point_cloud_t";
  return "unknown";
}

std::vector<LogEvent> readLog(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such log file");
  lcm::LogFile log(path, "r");
  if (!log.good()) throw InputError(path + ": cannot open the log for reading");
  std::vector<LogEvent> events;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    LogEvent out;
    out.eventnum = e->eventnum;
    out.timestamp = e->timestamp;
    out.channel = e->channel;
    const auto* bytes = static_cast<const std::uint8_t*>(e->data);
    out.data.assign(bytes, bytes + e->datalen);
    events.push_back(std::move(out));
  }
  if (events.empty()) throw InputError(path + ": not an LCM log, or a log without events");
  return events;
}

DepthFrame decodeDepthFrame(const LogEvent& event, const std::string& what) {
  return fromLcm(decode<ropecage::depth_frame_t>(event, what, "depth_frame_t"));
}

Cloud decodeCloud(const LogEvent& event, const std::string& what) {
  return fromLcm(decode<ropecage::point_cloud_t>(event, what, "point_cloud_t"));
}

void writeLog(const std::string& path, const std::string& channel, const std::vector<DepthFrame>& frames) {
  LogWriter w(path);
  for (const auto& f : frames) w.write(channel, f);
}

void writeLog(const std::string& path, const std::string& channel, const std::vector<Cloud>& clouds) {
  LogWriter w(path);
  for (const auto& c : clouds) w.write(channel, c);
}

}  // namespace ropecage::dataset
