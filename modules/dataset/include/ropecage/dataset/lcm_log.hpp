// ropecage/dataset/lcm_log.hpp — depth frames and clouds as LCM messages
// (ropecage::depth_frame_t / point_cloud_t) and LCM event logs (lcm::LogFile):
// one event per view, event timestamp = message utime, readable by
// lcm-logplayer and lcm-spy.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/dataset/types.hpp"
#include "ropecage/depth_frame_t.hpp"
#include "ropecage/point_cloud_t.hpp"

namespace lcm {
class LogFile;
}

namespace ropecage::dataset {

inline constexpr const char* kDepthChannel = "ROPECAGE_DEPTH";
inline constexpr const char* kCloudChannel = "ROPECAGE_CLOUD";

/// Conversions (exact: every field copied bit for bit). toLcm throws
/// core::InputError when a depth value exceeds 32767 or the arrays are inconsistent.
ropecage::depth_frame_t toLcm(const DepthFrame& frame);
ropecage::point_cloud_t toLcm(const Cloud& cloud);
DepthFrame fromLcm(const ropecage::depth_frame_t& msg);
Cloud fromLcm(const ropecage::point_cloud_t& msg);

/// Appends events to a new LCM log file (truncates an existing one).
class LogWriter {
 public:
  explicit LogWriter(const std::string& path);  ///< throws core::InputError when it cannot open the file
  ~LogWriter();
  void write(const std::string& channel, const DepthFrame& frame);
  void write(const std::string& channel, const Cloud& cloud);
  /// Raw event (already encoded message).
  void writeRaw(const std::string& channel, std::int64_t timestamp, const std::vector<std::uint8_t>& data);
  /// Flushes and closes the file (further writes throw); the destructor closes too.
  void close();
  int events() const { return events_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  int events_ = 0;
};

/// One event of a log.
struct LogEvent {
  std::int64_t eventnum = 0;
  std::int64_t timestamp = 0;
  std::string channel;
  std::vector<std::uint8_t> data;
  /// "depth_frame_t", "point_cloud_t" (by fingerprint) or "unknown".
  std::string type() const;
};

/// Every event of a log file. Throws core::InputError naming the file when it
/// cannot be opened or holds no event.
std::vector<LogEvent> readLog(const std::string& path);

/// Decodes an event; throws core::InputError (naming `what`, e.g. "log.lcm event 3")
/// when the fingerprint does not match or the payload is truncated.
DepthFrame decodeDepthFrame(const LogEvent& event, const std::string& what = "event");
Cloud decodeCloud(const LogEvent& event, const std::string& what = "event");

/// Convenience: writes frames (or clouds) to `path` on `channel`.
void writeLog(const std::string& path, const std::string& channel, const std::vector<DepthFrame>& frames);
void writeLog(const std::string& path, const std::string& channel, const std::vector<Cloud>& clouds);

}  // namespace ropecage::dataset
