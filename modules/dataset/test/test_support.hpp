// Temporary files for the dataset tests: one directory per test process,
// removed when the tests end.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ropecage::dataset::testing {

namespace fs = std::filesystem;

inline fs::path tempDir() { return fs::temp_directory_path() / ("ropecage_test_dataset_" + std::to_string(::getpid())); }

inline std::string tempPath(const std::string& name) {
  fs::create_directories(tempDir());
  return (tempDir() / name).string();
}

class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(tempDir(), ec);
  }
};
// One registration for the whole test binary, whichever files include this.
inline ::testing::Environment* const kTempDirCleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace ropecage::dataset::testing
