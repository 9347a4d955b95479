// ropecage/core/log.hpp — logging and step timing shared by all modules.
#pragma once

#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace ropecage::core {

/// Sets the global log level from a name (trace, debug, info, warn, error, off);
/// throws InputError on an unknown name.
void setLogLevel(const std::string& level);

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

}  // namespace ropecage::core
