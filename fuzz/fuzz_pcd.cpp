// fuzz/fuzz_pcd.cpp — PCD clouds (sensing::readPcd: the header pre-check,
// then PCL's reader).
#include "common.hpp"
#include "ropecage/sensing/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ropecage::fuzz::writeInput(data, size, ".pcd");
  return ropecage::fuzz::expectOnlyInputErrors([&] { ropecage::sensing::readPcd(path); });
}
