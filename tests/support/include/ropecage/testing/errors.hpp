// ropecage/testing/errors.hpp — asserting the exact bad-input errors.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <initializer_list>
#include <string>

#include "ropecage/core/mesh.hpp"

namespace ropecage::test {

/// The message of the core::InputError `f` throws, or "(no InputError)".
inline std::string inputErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// Expects `f` to throw core::InputError whose message contains every one of `texts`.
inline void expectInputError(const std::function<void()>& f, std::initializer_list<std::string> texts) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const core::InputError& e) {
    for (const auto& t : texts) EXPECT_NE(std::string(e.what()).find(t), std::string::npos) << e.what();
  }
}

}  // namespace ropecage::test
