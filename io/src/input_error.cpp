#include "rlnav/io/input_error.h"

#include <utility>

namespace rlnav {

std::string FormatInputError(const SourceLocation& location, const std::string& key,
                             const std::string& detail) {
  std::string out = location.file;
  if (location.line > 0) {
    out += ':';
    out += std::to_string(location.line);
    if (location.column > 0) {
      out += ':';
      out += std::to_string(location.column);
    }
  }
  if (!out.empty()) out += ": ";
  if (!key.empty()) {
    out += key;
    out += ": ";
  }
  out += detail;
  return out;
}

InputError::InputError(SourceLocation location, std::string key, std::string detail)
    : std::invalid_argument(FormatInputError(location, key, detail)),
      location_(std::move(location)),
      key_(std::move(key)),
      detail_(std::move(detail)) {}

}  // namespace rlnav
