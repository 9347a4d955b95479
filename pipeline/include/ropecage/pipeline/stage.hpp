// ropecage/pipeline/stage.hpp — what every LCM stage shares: its transport,
// channels and name, and the rule that each input ends in exactly one
// stage_status_t — a result (ok) or an error — whatever goes wrong:
//   core::InputError            → error status with its message (bad input);
//   any other std::exception    → error status "internal error: …";
//   anything else thrown        → error status "internal error: unknown exception".
// The stage then goes on with the next message.
//
// A crash (kill -9, SIGSEGV in a library) cannot publish that status, so a
// stage run by stageMain journals the seq it is working on in a small file
// (journalPath()): written before the work, removed after its last status. A
// stage that starts and finds the file publishes the error status "stage
// restarted after a crash while working on seq N" for it, so even that
// input ends in exactly one status.
#pragma once

#include <functional>
#include <string>

#include "ropecage/header_t.hpp"
#include "ropecage/pipeline/config.hpp"
#include "ropecage/transport/transport.hpp"

namespace ropecage::pipeline {

/// Where a stage journals the seq it works on: $ROPECAGE_JOURNAL_DIR/
/// ropecage-<stage>.journal; "" (off) when the variable is unset or "off".
/// rc-launch gives each pipeline it starts a private directory, so two
/// pipelines on one host (e.g. tests in parallel) never share a journal.
std::string journalPath(const std::string& stage);

class StageBase {
 public:
  virtual ~StageBase() = default;
  /// Inputs that got their status so far.
  int handled() const { return handled_; }
  /// Called with the input's seq at the start of the work on every input,
  /// inside the guard: for tests and fault injection (it may throw).
  void setInputHook(std::function<void(std::int64_t seq)> hook) { hook_ = std::move(hook); }
  /// Journals every input's seq in `path` ("" = off, the default); when the
  /// file is there already (a previous run died mid-input), publishes the
  /// error status for its seq first and removes it. Returns that seq or -1.
  std::int64_t enableJournal(const std::string& path);

 protected:
  StageBase(transport::Transport& t, Channels channels, std::string name)
      : t_(t), ch_(std::move(channels)), name_(std::move(name)) {}
  /// Runs `work` for one input; `work` publishes the result and returns the
  /// status reason of success ("" or a note). Every exception becomes the
  /// input's error status (see the header comment).
  /// `object_id` / `num_objects` go into the status (−1 / 0: the whole input).
  /// When `work` sets objects_reported_ (it published one status per object
  /// itself), no ok status of the whole input follows.
  void guarded(const ropecage::header_t& input, const std::function<std::string()>& work, int object_id = -1,
               int num_objects = 0);
  /// The one status of one input (or of one object of it).
  void status(const ropecage::header_t& input, bool ok, const std::string& reason, double latency_ms,
              int object_id = -1, int num_objects = 0);
  bool objects_reported_ = false;
  /// An undecodable message: an error status with input_seq −1.
  void undecodable(const std::string& reason);
  transport::Transport& t_;
  Channels ch_;
  std::string name_;

 private:
  int handled_ = 0;
  std::function<void(std::int64_t)> hook_;
  std::string journal_;
};

}  // namespace ropecage::pipeline
