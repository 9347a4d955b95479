// fuzz/common.hpp — what the harnesses share. Each harness defines
// LLVMFuzzerTestOneInput; libFuzzer drives it (ROPECAGE_FUZZ=ON, clang), or
// replay_main.cpp replays a corpus through it in every normal build.
//
// The contract every harness checks: a bad input is a core::InputError (exit
// 2 or an error status in the real tools); anything else thrown escapes the
// harness and is a finding (libFuzzer reports the uncaught exception as a
// crash, the replay driver as a failed test), as is any sanitizer report.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::fuzz {

/// Writes the input to a per-process file with the given extension (the
/// readers under test take paths), in /dev/shm when there is one.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  // The pid zero-padded: the path is in every error message, and its length
  // must not change from one process to the next, or the coverage does.
  static const std::string stem = [] {
    char pid[16];
    std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(getpid()));
    return dir + "/ropecage-fuzz-" + pid;
  }();
  const std::string path = stem + ext;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Runs `f`; an InputError is the expected answer to a bad input.
template <class F>
int expectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const core::InputError&) {
  }
  return 0;
}

}  // namespace ropecage::fuzz
