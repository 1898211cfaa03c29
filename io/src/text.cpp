#include "rlnav/io/text.h"

#include <stdexcept>

#include "rlnav/io/csv.h"

namespace rlnav {

std::string Quote(std::string_view text) {
  // Appended rather than "'" + std::string(text): GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string out = "'";
  out += text;
  out += '\'';
  return out;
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
  throw std::invalid_argument(ExpectedGot(field, expected, FormatCsvDouble(actual)));
}

void FailExpected(std::string_view owner, std::string_view field, std::string_view expected,
                  double actual) {
  std::string name(owner);
  name += '.';
  name += field;
  FailExpected(name, expected, actual);
}

}  // namespace rlnav
