// ropecage/transport/transport.hpp — typed publish/subscribe behind a small
// interface (after Drake's DrakeLcmInterface / DrakeMockLcm): LcmTransport
// for the real system, InMemoryTransport for unit tests without sockets.
// Only this module and pipeline/ include LCM headers.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ropecage/core/mesh.hpp"
#include "ropecage/transport/wire.hpp"

namespace ropecage::transport {

/// A received message: raw bytes on a channel.
struct RawMessage {
  std::string channel;
  std::vector<std::uint8_t> data;
  std::int64_t recv_utime = 0;
};

class Transport {
 public:
  using Handler = std::function<void(const RawMessage&)>;
  virtual ~Transport() = default;
  virtual void publish(const std::string& channel, const void* data, int size) = 0;
  /// Registers a handler for a channel (exact name).
  virtual void subscribe(const std::string& channel, Handler handler) = 0;
  /// Dispatches received messages, waiting at most timeout_ms for the first;
  /// returns the number dispatched (0 on timeout).
  virtual int handle(int timeout_ms) = 0;
};

/// LCM over UDP multicast. `url` empty = LCM_DEFAULT_URL or LCM's default.
/// Throws InputError when LCM cannot be initialised (bad URL, no multicast route).
std::unique_ptr<Transport> makeLcmTransport(const std::string& url);

/// Delivers published messages to subscribers of the same channel on the
/// next handle(); keeps a copy of everything published for assertions.
class InMemoryTransport final : public Transport {
 public:
  void publish(const std::string& channel, const void* data, int size) override;
  void subscribe(const std::string& channel, Handler handler) override;
  int handle(int timeout_ms) override;
  /// Every message published so far, in order.
  const std::vector<RawMessage>& published() const { return published_; }
  /// Messages published on `channel`.
  std::vector<RawMessage> publishedOn(const std::string& channel) const;
  /// Queues bytes as if received (e.g. a corrupted buffer).
  void inject(const std::string& channel, std::vector<std::uint8_t> data);

 private:
  std::multimap<std::string, Handler> handlers_;
  std::deque<RawMessage> queue_;
  std::vector<RawMessage> published_;
};

/// Encodes an lcm-gen message and publishes it.
template <class T>
void publish(Transport& t, const std::string& channel, const T& msg) {
  std::vector<std::uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  t.publish(channel, buf.data(), static_cast<int>(buf.size()));
}

/// Decodes an lcm-gen message with the checks of wire.hpp (every count and
/// length against the bytes left before the generated decoder runs, sizes
/// and finite values after); false (and `error`, naming the channel, the
/// type and the field) when the bytes are not a valid T.
template <class T>
bool decode(const RawMessage& m, T* out, std::string* error) {
  const std::string why = decodeChecked(m.data.data(), m.data.size(), out);
  if (!why.empty()) {
    if (error)
      *error = "undecodable message on " + m.channel + ": not a valid " + std::string(T::getTypeName()) + " (" +
               std::to_string(m.data.size()) + " bytes): " + why;
    return false;
  }
  return true;
}

/// Throws core::InputError naming the field when a decoded message's sizes
/// or values are bad (checkDecoded).
template <class T>
void requireValid(const T& msg) {
  const std::string why = checkDecoded(msg);
  if (!why.empty()) throw core::InputError(why);
}

/// Subscribes with decoding: `on_message` gets each T whose bytes are
/// well-formed (wire.hpp's walk and the generated decoder), `on_error` the
/// reason for each undecodable one (no seq can be known for those). With
/// `check_values` false, on_message also gets messages whose values are bad
/// (a NaN vertex, sizes that disagree): a stage then calls requireValid()
/// inside its guard, so such an input's error status carries its seq.
template <class T>
void subscribe(Transport& t, const std::string& channel, std::function<void(const T&, const RawMessage&)> on_message,
               std::function<void(const std::string&, const RawMessage&)> on_error, bool check_values = true) {
  t.subscribe(channel, [on_message, on_error, check_values](const RawMessage& raw) {
    T msg;
    const std::string why = decodeChecked(raw.data.data(), raw.data.size(), &msg, check_values);
    if (why.empty())
      on_message(msg, raw);
    else if (on_error)
      on_error("undecodable message on " + raw.channel + ": not a valid " + std::string(T::getTypeName()) + " (" +
                   std::to_string(raw.data.size()) + " bytes): " + why,
               raw);
  });
}

/// Microseconds since the Unix epoch.
std::int64_t nowUtime();

}  // namespace ropecage::transport
