// fuzz/fuzz_ply_cloud.cpp — PLY clouds (sensing::readPlyCloud: the header and
// data pre-check, then PCL's PLY reader; the views a --views file lists).
#include "common.hpp"
#include "ropecage/sensing/ply_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ropecage::fuzz::writeInput(data, size, ".ply");
  return ropecage::fuzz::expectOnlyInputErrors([&] { ropecage::sensing::readPlyCloud(path); });
}
