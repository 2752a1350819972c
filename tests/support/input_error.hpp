#pragma once
// The message of the InputError a call throws, for tests of bad input; a test failure when the
// call throws none.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "demix/core/error.hpp"

namespace demix::test_support {

inline std::string input_error_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const demix::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return {};
}

}  // namespace demix::test_support
