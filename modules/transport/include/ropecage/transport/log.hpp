// ropecage/transport/log.hpp — LCM event logs (the format of lcm-logger and
// lcm-logplayer: per event a 0xEDA1DA01 sync word, event number, timestamp,
// channel and data lengths, big-endian, then the channel name and the
// encoded message), and the sensor messages in them.
//
// Reading parses the framing itself and checks every length against the
// bytes left in the file before anything is allocated, so a damaged log is
// an InputError naming the file, the event and the field, never a crash.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/sensing/view.hpp"

namespace lcm {
class LogFile;
}

namespace ropecage::transport {

inline constexpr const char* kDepthChannel = "ROPECAGE_DEPTH";
inline constexpr const char* kCloudChannel = "ROPECAGE_CLOUD";

/// Appends events to a new LCM log file (truncates an existing one).
class LogWriter {
 public:
  explicit LogWriter(const std::string& path);  ///< throws core::InputError when it cannot open the file
  ~LogWriter();
  /// One event per message, timestamp = the message's utime.
  void write(const std::string& channel, const sensing::DepthFrame& frame);
  void write(const std::string& channel, const sensing::View& view);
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

/// Every event of a log file. Throws core::InputError naming the file (and
/// the event and field for a bad frame: wrong sync word, a channel or data
/// length beyond the end of the file) when it cannot be read or holds no event.
std::vector<LogEvent> readLog(const std::string& path);
/// The same, on the bytes of a log (`path` names it in the errors).
std::vector<LogEvent> parseLog(const std::uint8_t* bytes, std::size_t size, const std::string& path);

/// Decodes an event; throws core::InputError (naming `what`, e.g. "log.lcm
/// event 3") when the fingerprint does not match, the payload is truncated
/// or corrupt, or the message's values are bad.
sensing::DepthFrame decodeDepthFrame(const LogEvent& event, const std::string& what = "event");
sensing::View decodeView(const LogEvent& event, const std::string& what = "event");

/// Every view of a log in order: point_cloud_t events as they are,
/// depth_frame_t events through `backProject` (given by the caller, so this
/// module needs no OpenCV); other events skipped. `names` gets
/// "path#event" labels. Throws core::InputError naming the file or event.
std::vector<sensing::View> viewsFromLog(
    const std::string& path,
    const std::function<sensing::View(const sensing::DepthFrame&, const std::string&)>& backProject,
    std::vector<std::string>* names = nullptr);

/// Convenience: writes frames (or views) to `path` on `channel`.
void writeLog(const std::string& path, const std::string& channel, const std::vector<sensing::DepthFrame>& frames);
void writeLog(const std::string& path, const std::string& channel, const std::vector<sensing::View>& views);

}  // namespace ropecage::transport
