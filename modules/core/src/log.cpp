#include "ropecage/core/log.hpp"

#include <algorithm>

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

void setLogLevel(const std::string& level) {
  const auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off")
    throw InputError("unknown log level '" + level + "' (known: trace, debug, info, warn, error, off)");
  spdlog::set_level(l);
}

int runTool(const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", e.what());
    return 1;
  } catch (...) {
    spdlog::critical("internal error: unknown exception");
    return 1;
  }
  spdlog::default_logger()->flush();
  return 2;
}

Progress::Progress(std::string task, double total, double interval_s)
    : task_(std::move(task)), total_(total), interval_s_(interval_s) {}

void Progress::update(double done, const std::string& step) {
  const double t = elapsedS();
  if (finished_ || t - last_log_s_ < interval_s_) return;
  last_log_s_ = t;
  const double f = total_ > 0 ? std::min(1.0, std::max(0.0, done / total_)) : 0.0;
  const std::string what = step.empty() ? "" : step + " ";
  if (f > 0)
    spdlog::info("{}: {}{:.0f}% ({:.0f} of {:.0f}), {:.1f} s elapsed, ETA {:.1f} s", task_, what, 100 * f, done, total_,
                 t, t * (1 - f) / f);
  else
    spdlog::info("{}: {}started, {:.1f} s elapsed", task_, what, t);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  spdlog::info("{}: done in {:.1f} s", task_, elapsedS());
}

}  // namespace ropecage::core
