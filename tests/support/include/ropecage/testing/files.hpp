// ropecage/testing/files.hpp — temporary files for tests: one directory per
// test process, removed when the tests end; writing and reading whole files.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ropecage::test {

namespace fs = std::filesystem;

/// This process' temporary directory (created on first use).
inline fs::path tempDir() {
  static const fs::path dir = fs::temp_directory_path() / ("ropecage_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

/// A path inside tempDir().
inline std::string tempPath(const std::string& name) { return (tempDir() / name).string(); }

/// Writes `text` to tempPath(name) and returns the path.
inline std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

/// The whole file (empty when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("ropecage_test_" + std::to_string(::getpid())), ec);
  }
};
// One registration for the whole test binary, whichever files include this.
inline ::testing::Environment* const kTempDirCleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

}  // namespace ropecage::test
