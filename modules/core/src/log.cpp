#include "ropecage/core/log.hpp"

#include "ropecage/core/mesh.hpp"

namespace ropecage::core {

void setLogLevel(const std::string& level) {
  const auto l = spdlog::level::from_str(level);
  if (l == spdlog::level::off && level != "off")
    throw InputError("unknown log level '" + level + "' (known: trace, debug, info, warn, error, off)");
  spdlog::set_level(l);
}

}  // namespace ropecage::core
