// The message of an expected exception, for tests that check what an error says.
#pragma once

#include <exception>
#include <string>
#include <utility>

namespace rlnav::test {

/// The what() of the `Error` that `f()` throws, or "" if it returns normally.
template <class Error = std::exception, class F>
std::string ErrorOf(F&& f) {
  try {
    std::forward<F>(f)();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace rlnav::test
