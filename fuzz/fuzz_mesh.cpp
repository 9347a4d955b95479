// fuzz/fuzz_mesh.cpp — the mesh readers (core::loadMesh: OFF, OBJ, PLY,
// STL). The first byte picks the format, the rest is the file.
#include "common.hpp"
#include "ropecage/core/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExt[] = {".off", ".obj", ".ply", ".stl"};
  const std::string path = ropecage::fuzz::writeInput(data + 1, size - 1, kExt[data[0] % 4]);
  return ropecage::fuzz::expectOnlyInputErrors([&] { ropecage::core::loadMesh(path); });
}
