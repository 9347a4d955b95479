#include "ropecage/pipeline/stage.hpp"

#include <spdlog/spdlog.h>

#include "ropecage/core/log.hpp"
#include "ropecage/transport/convert.hpp"

namespace ropecage::pipeline {

void StageBase::guarded(const ropecage::header_t& input, const std::function<std::string()>& work, int object_id,
                        int num_objects) {
  core::Stopwatch sw;
  std::string error;
  objects_reported_ = false;
  try {
    if (hook_) hook_(input.seq);
    const std::string note = work();
    if (!objects_reported_) status(input, true, note, sw.elapsedMs(), object_id, num_objects);
    return;
  } catch (const core::InputError& e) {
    error = e.what();
    spdlog::warn("seq {}: {}", input.seq, error);
  } catch (const std::exception& e) {
    error = std::string("internal error: ") + e.what();
    spdlog::error("seq {}: {}", input.seq, error);
  } catch (...) {
    error = "internal error: unknown exception";
    spdlog::error("seq {}: {}", input.seq, error);
  }
  status(input, false, error, sw.elapsedMs(), object_id, num_objects);
}

void StageBase::status(const ropecage::header_t& input, bool ok, const std::string& reason, double latency_ms,
                       int object_id, int num_objects) {
  ++handled_;
  transport::publish(t_, ch_.status, transport::makeStatus(name_, input, ok, reason, latency_ms, object_id, num_objects));
}

void StageBase::undecodable(const std::string& reason) {
  spdlog::warn("{}", reason);
  status(transport::makeHeader(-1, ""), false, reason, 0);
}

}  // namespace ropecage::pipeline
