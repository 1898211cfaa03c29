#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

#include "rlnav/nn/types.h"

namespace rlnav::nn::internal {

/// "(rows x cols)" for messages.
inline std::string ShapeString(Index rows, Index cols) {
  std::ostringstream out;
  out << "(" << rows << " x " << cols << ")";
  return out.str();
}

/// Throws std::invalid_argument "<what>: expected <expected> rows, got <actual>" (caller error).
[[noreturn]] inline void ThrowRows(const char* what, Index expected, Index actual) {
  std::ostringstream out;
  out << what << ": expected " << expected << " rows, got " << actual;
  throw std::invalid_argument(out.str());
}

}  // namespace rlnav::nn::internal

/// Internal invariant check, on in every build type (STYLE.md error tier 2).
#define RLNAV_NN_ASSERT(cond)                                                               \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      throw std::logic_error(std::string("rlnav::nn internal invariant failed: ") + #cond + \
                             " at " + __FILE__ + ":" + std::to_string(__LINE__));           \
    }                                                                                       \
  } while (false)
