#pragma once

// The message of the lasyn::Error that f() throws, or "no error", for tests that check wording.

#include <string>

#include "core/error.hpp"

namespace lasyn::testing_support {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace lasyn::testing_support
