// LCM event logs: writing through lcm::LogFile, reading with checked framing.
#include "ropecage/transport/log.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include "ropecage/depth_frame_t.hpp"
#include "ropecage/point_cloud_t.hpp"
#include "ropecage/transport/views.hpp"
#include "ropecage/transport/wire.hpp"

namespace ropecage::transport {

using core::InputError;

namespace {

template <typename Msg>
std::vector<std::uint8_t> encode(const Msg& msg) {
  std::vector<std::uint8_t> data(static_cast<size_t>(msg.getEncodedSize()));
  if (msg.encode(data.data(), 0, static_cast<int>(data.size())) != static_cast<int>(data.size()))
    throw std::runtime_error("LCM encode failed");
  return data;
}

std::uint64_t bigEndian(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

// Every event goes through the checked decoding of wire.hpp: counts and
// lengths against the payload before lcm-gen's decoder allocates anything.
template <typename Msg>
Msg decode(const LogEvent& e, const std::string& what, const char* type) {
  Msg msg;
  if (e.data.size() < 8 || e.type() != type)
    throw InputError(what + ": channel " + e.channel + " does not carry a " + type + " (fingerprint mismatch)");
  const std::string why = decodeChecked(e.data.data(), e.data.size(), &msg);
  if (!why.empty())
    throw InputError(what + ": truncated or corrupt " + std::string(type) + " on channel " + e.channel + ": " + why);
  return msg;
}

}  // namespace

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

void LogWriter::write(const std::string& channel, const sensing::DepthFrame& frame) {
  writeRaw(channel, frame.utime, encode(toLcm(frame)));
}

void LogWriter::write(const std::string& channel, const sensing::View& view) {
  writeRaw(channel, view.utime, encode(toLcm(view)));
}

std::string LogEvent::type() const {
  if (data.size() < 8) return "unknown";
  const auto h = static_cast<std::int64_t>(bigEndian(data.data(), 8));
  if (h == ropecage::depth_frame_t::getHash()) return "depth_frame_t";
  if (h == ropecage::point_cloud_t::getHash()) return "point_cloud_t";
  return "unknown";
}

std::vector<LogEvent> readLog(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such log file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the log for reading");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parseLog(bytes.data(), bytes.size(), path);
}

std::vector<LogEvent> parseLog(const std::uint8_t* bytes, std::size_t size, const std::string& path) {
  constexpr size_t kHeader = 4 + 8 + 8 + 4 + 4;
  std::vector<LogEvent> events;
  size_t pos = 0;
  while (pos < size) {
    const std::string at = path + ": event " + std::to_string(events.size()) + " at byte " + std::to_string(pos);
    // A log whose writer died mid-event ends in a partial event: the complete
    // events before it are kept, and the cut is reported (never silently).
    auto truncated = [&](const std::string& why) {
      if (events.empty()) throw InputError(at + ": " + why);
      spdlog::warn("{}: {}; the {} complete events before it are read", at, why, events.size());
    };
    if (size - pos < kHeader) {
      truncated("truncated event header");
      break;
    }
    const std::uint8_t* p = bytes + pos;
    if (bigEndian(p, 4) != 0xEDA1DA01u) throw InputError(at + ": bad sync word (not an LCM log, or a damaged one)");
    LogEvent e;
    e.eventnum = static_cast<std::int64_t>(bigEndian(p + 4, 8));
    e.timestamp = static_cast<std::int64_t>(bigEndian(p + 12, 8));
    const std::uint64_t channel_len = bigEndian(p + 20, 4), data_len = bigEndian(p + 24, 4);
    const std::uint64_t left = size - pos - kHeader;
    if (channel_len == 0 || channel_len > 1024)
      throw InputError(at + ": channel length " + std::to_string(channel_len) + " (expected 1 to 1024)");
    if (channel_len + data_len > left) {
      truncated("channel length " + std::to_string(channel_len) + " + data length " + std::to_string(data_len) +
                " exceed the " + std::to_string(left) + " bytes left in the file");
      break;
    }
    e.channel.assign(reinterpret_cast<const char*>(p + kHeader), channel_len);
    e.data.assign(p + kHeader + channel_len, p + kHeader + channel_len + data_len);
    pos += kHeader + channel_len + data_len;
    events.push_back(std::move(e));
  }
  if (events.empty()) throw InputError(path + ": not an LCM log, or a log without events");
  return events;
}

sensing::DepthFrame decodeDepthFrame(const LogEvent& event, const std::string& what) {
  return depthFrameFromLcm(decode<ropecage::depth_frame_t>(event, what, "depth_frame_t"));
}

sensing::View decodeView(const LogEvent& event, const std::string& what) {
  return viewFromLcm(decode<ropecage::point_cloud_t>(event, what, "point_cloud_t"));
}

std::vector<sensing::View> viewsFromLog(
    const std::string& path,
    const std::function<sensing::View(const sensing::DepthFrame&, const std::string&)>& backProject,
    std::vector<std::string>* names) {
  std::vector<sensing::View> views;
  for (const LogEvent& e : readLog(path)) {
    const std::string what = path + " event " + std::to_string(e.eventnum);
    const std::string type = e.type();
    if (type == "depth_frame_t")
      views.push_back(backProject(decodeDepthFrame(e, what), what));
    else if (type == "point_cloud_t")
      views.push_back(decodeView(e, what));
    else
      continue;  // other channels (e.g. results) are not views
    if (names) names->push_back(path + "#" + std::to_string(e.eventnum));
  }
  if (views.empty()) throw InputError(path + ": the log holds no depth_frame_t or point_cloud_t event");
  return views;
}

void writeLog(const std::string& path, const std::string& channel, const std::vector<sensing::DepthFrame>& frames) {
  LogWriter w(path);
  for (const auto& f : frames) w.write(channel, f);
}

void writeLog(const std::string& path, const std::string& channel, const std::vector<sensing::View>& views) {
  LogWriter w(path);
  for (const auto& v : views) w.write(channel, v);
}

}  // namespace ropecage::transport
