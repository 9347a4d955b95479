// fuzz/fuzz_depth_png.cpp — 16-bit depth PNGs (sensing::readDepthPng,
// OpenCV's decoder) with 64 x 48 intrinsics.
#include "common.hpp"
#include "ropecage/sensing/depth_png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = ropecage::fuzz::writeInput(data, size, ".png");
  const ropecage::sensing::Intrinsics k{64, 48, 50.0, 50.0, 32.0, 24.0};
  return ropecage::fuzz::expectOnlyInputErrors([&] { ropecage::sensing::readDepthPng(path, k, 0.001); });
}
