#include "ropecage/transport/transport.hpp"

#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <lcm/lcm-cpp.hpp>

namespace ropecage::transport {

std::int64_t nowUtime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void InMemoryTransport::publish(const std::string& channel, const void* data, int size) {
  RawMessage m;
  m.channel = channel;
  m.data.assign(static_cast<const std::uint8_t*>(data), static_cast<const std::uint8_t*>(data) + size);
  m.recv_utime = nowUtime();
  published_.push_back(m);
  queue_.push_back(std::move(m));
}

void InMemoryTransport::subscribe(const std::string& channel, Handler handler) {
  handlers_.emplace(channel, std::move(handler));
}

int InMemoryTransport::handle(int) {
  int n = 0;
  // Dispatch what is queued now; messages published by handlers wait for the next call.
  std::deque<RawMessage> batch;
  batch.swap(queue_);
  for (const RawMessage& m : batch) {
    auto range = handlers_.equal_range(m.channel);
    for (auto it = range.first; it != range.second; ++it) it->second(m);
    ++n;
  }
  return n;
}

std::vector<RawMessage> InMemoryTransport::publishedOn(const std::string& channel) const {
  std::vector<RawMessage> out;
  for (const auto& m : published_)
    if (m.channel == channel) out.push_back(m);
  return out;
}

void InMemoryTransport::inject(const std::string& channel, std::vector<std::uint8_t> data) {
  queue_.push_back({channel, std::move(data), nowUtime()});
}

namespace {

class LcmTransport final : public Transport {
 public:
  explicit LcmTransport(const std::string& url) : lcm_(url) {
    if (!lcm_.good())
      throw core::InputError("LCM could not start on '" + (url.empty() ? defaultUrl() : url) +
                             "' (is there a multicast route? e.g. ip route add 224.0.0.0/4 dev lo)");
  }
  void publish(const std::string& channel, const void* data, int size) override {
    if (lcm_.publish(channel, data, static_cast<unsigned>(size)) != 0)
      throw std::runtime_error("LCM publish failed on " + channel);
  }
  void subscribe(const std::string& channel, Handler handler) override {
    auto sub = std::make_unique<Sub>();
    sub->handler = std::move(handler);
    lcm_.subscribe(channel, &Sub::onMessage, sub.get());
    subs_.push_back(std::move(sub));
  }
  int handle(int timeout_ms) override {
    const int r = lcm_.handleTimeout(timeout_ms);
    if (r < 0) {
      if (errno == EINTR) return 0;  // a signal (e.g. SIGTERM at shutdown) interrupted the wait
      throw std::runtime_error(std::string("LCM handle failed: ") + std::strerror(errno));
    }
    return r;
  }

 private:
  static std::string defaultUrl() {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    return env ? env : "udpm://239.255.76.67:7667?ttl=0";
  }
  struct Sub {
    Handler handler;
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      RawMessage m;
      m.channel = channel;
      m.data.assign(static_cast<const std::uint8_t*>(rbuf->data),
                    static_cast<const std::uint8_t*>(rbuf->data) + rbuf->data_size);
      m.recv_utime = rbuf->recv_utime;
      handler(m);
    }
  };
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Sub>> subs_;
};

}  // namespace

std::unique_ptr<Transport> makeLcmTransport(const std::string& url) { return std::make_unique<LcmTransport>(url); }

}  // namespace ropecage::transport
