#include "ropecage/pipeline/stage.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <spdlog/spdlog.h>

#include "ropecage/core/log.hpp"
#include "ropecage/transport/convert.hpp"

namespace ropecage::pipeline {

std::string journalPath(const std::string& stage) {
  const char* dir = std::getenv("ROPECAGE_JOURNAL_DIR");
  if (!dir || !*dir || std::string(dir) == "off") return "";
  return std::string(dir) + "/ropecage-" + stage + ".journal";
}

std::int64_t StageBase::enableJournal(const std::string& path) {
  journal_ = path;
  if (path.empty()) return -1;
  std::ifstream in(path);
  if (!in) return -1;
  std::int64_t seq = -1;
  std::string frame;
  in >> seq;
  in.ignore(1);
  std::getline(in, frame);
  in.close();
  std::remove(path.c_str());
  if (seq < 0) return -1;  // an empty or damaged journal: nothing to report
  const std::string reason = "stage restarted after a crash while working on seq " + std::to_string(seq);
  spdlog::error("{} (journal {})", reason, path);
  status(transport::makeHeader(seq, frame), false, reason, 0);
  return seq;
}

void StageBase::guarded(const ropecage::header_t& input, const std::function<std::string()>& work, int object_id,
                        int num_objects) {
  core::Stopwatch sw;
  std::string error;
  objects_reported_ = false;
  if (!journal_.empty()) {
    std::ofstream j(journal_, std::ios::trunc);
    j << input.seq << ' ' << input.frame_name << '\n';
    if (!j.flush()) spdlog::warn("cannot write the journal {}", journal_);
  }
  // The input has all its statuses (one, or one per object) once this returns: nothing to recover.
  struct Forget {
    const std::string& path;
    ~Forget() {
      if (!path.empty()) std::remove(path.c_str());
    }
  } forget{journal_};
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
