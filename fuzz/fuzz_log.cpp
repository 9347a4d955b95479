// fuzz/fuzz_log.cpp — LCM event-log framing (transport::parseLog) and the
// checked decoding of every depth_frame_t / point_cloud_t event in it, as
// rc-plan --log and rc-dataset read logs.
#include "common.hpp"
#include "ropecage/transport/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ropecage::transport;
  std::vector<LogEvent> events;
  ropecage::fuzz::expectOnlyInputErrors([&] { events = parseLog(data, size, "fuzz.lcmlog"); });
  for (const LogEvent& e : events) {
    ropecage::fuzz::expectOnlyInputErrors([&] {
      if (e.type() == "depth_frame_t") decodeDepthFrame(e, "event");
      else if (e.type() == "point_cloud_t") decodeView(e, "event");
    });
  }
  return 0;
}
