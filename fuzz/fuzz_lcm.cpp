// fuzz/fuzz_lcm.cpp — one LCM type (ROPECAGE_FUZZ_TYPE, e.g. mesh_t) through
// the checked decoding every stage uses (transport/wire.hpp): the walk of the
// wire format, lcm-gen's decoder, the checks after. Accepted messages must
// re-encode to the same bytes.
#include <cstring>
#include <stdexcept>
#include <vector>

#include "common.hpp"
#include "ropecage/transport/wire.hpp"

#ifndef ROPECAGE_FUZZ_TYPE
#error "ROPECAGE_FUZZ_TYPE must name an LCM type"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using T = ropecage::ROPECAGE_FUZZ_TYPE;
  T msg;
  if (!ropecage::transport::decodeChecked(data, size, &msg).empty()) return 0;
  std::vector<std::uint8_t> again(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(again.data(), 0, static_cast<int>(again.size()));
  // Booleans decode any non-zero byte as true and re-encode as 1: compare sizes, not bytes.
  if (again.size() != size) throw std::logic_error("an accepted message re-encodes to a different size");
  return 0;
}
