// The message helpers of validation and building: a failure at a key path, numbers as messages
// print them, and an env's own error re-rooted at the scenario key that holds the value.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

#include "rlnav/io/input_error.h"

namespace rlnav::internal {

[[noreturn]] inline void Fail(const std::string& path, const std::string& detail) {
  std::string message = path;
  message += ": ";
  message += detail;
  throw std::invalid_argument(message);
}

inline std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

// Runs `check` and rethrows its std::invalid_argument with the field path rooted at `prefix`
// ("config.", "config.leader.", "encoder."): the envs name fields relative to their own config
// and start their messages with the env's name ("leader: max_steps: expected >= 1"), which goes.
template <class F>
void Under(std::string_view prefix, std::string_view tag, F&& check) {
  try {
    check();
  } catch (const InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    std::string_view message = e.what();
    if (!tag.empty() && message.substr(0, tag.size()) == tag &&
        message.substr(tag.size(), 2) == ": ") {
      message.remove_prefix(tag.size() + 2);
    }
    const std::size_t colon = message.find(": ");
    const std::string_view field = message.substr(0, colon);
    std::string rooted(prefix);
    if (colon != std::string_view::npos && !field.empty() &&
        field.find_first_of(" \t'\"") == std::string_view::npos) {
      if (field.front() == '[' && !rooted.empty() && rooted.back() == '.') rooted.pop_back();
      rooted += message;
    } else {
      if (!rooted.empty() && rooted.back() == '.') rooted.pop_back();
      rooted += ": ";
      rooted += message;
    }
    throw std::invalid_argument(rooted);
  }
}

}  // namespace rlnav::internal
