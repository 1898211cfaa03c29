#include "rlnav/io/text.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace rlnav {

std::string Quote(std::string_view text) {
  // Appended rather than "'" + std::string(text): GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string out = "'";
  out += text;
  out += '\'';
  return out;
}

std::string FormatShortestDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string ExpectedGot(std::string_view field, std::string_view expected,
                        std::string_view actual) {
  std::string message(field);
  message += ": expected ";
  message += expected;
  message += ", got ";
  message += actual;
  return message;
}

void FailExpected(std::string_view field, std::string_view expected, double actual) {
  throw std::invalid_argument(ExpectedGot(field, expected, FormatShortestDouble(actual)));
}

void FailExpected(std::string_view owner, std::string_view field, std::string_view expected,
                  double actual) {
  std::string name(owner);
  name += '.';
  name += field;
  FailExpected(name, expected, actual);
}

}  // namespace rlnav
