// ropecage/core/log.hpp — logging and step timing shared by all modules.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace ropecage::core {

/// Sets the global log level from a name (trace, debug, info, warn, error, off);
/// throws InputError on an unknown name.
void setLogLevel(const std::string& level);

/// Runs the body of a command-line tool with the exit codes every ropecage
/// executable uses: the body's own return value; 2 for bad input
/// (core::InputError, logged as an error); 1 for an internal error (any other
/// exception, logged as critical, "internal error: …").
int runTool(const std::function<int()>& body);

/// Wall-clock stopwatch in milliseconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Named step durations in the order they ran.
struct Timings {
  std::vector<std::pair<std::string, double>> steps;  ///< (step, milliseconds)
  void add(const std::string& name, double ms) { steps.emplace_back(name, ms); }
  double total() const {
    double t = 0;
    for (const auto& s : steps) t += s.second;
    return t;
  }
};

/// Progress of long work, logged at info level at most every `interval_s`
/// seconds (and once at the end): "<task>: <step> 40% (12 of 30), 1.2 s
/// elapsed, ETA 1.8 s". The ETA extrapolates the elapsed time linearly.
class Progress {
 public:
  Progress(std::string task, double total, double interval_s = 1.0);
  /// `done` units of `total` finished; `step` names what is running now.
  void update(double done, const std::string& step = "");
  /// Logs the final line ("<task>: done in 3.1 s") once.
  void finish();
  double elapsedS() const { return clock_.elapsedMs() / 1000.0; }

 private:
  std::string task_;
  double total_;
  double interval_s_;
  double last_log_s_ = 0;
  bool finished_ = false;
  Stopwatch clock_;
};

}  // namespace ropecage::core
