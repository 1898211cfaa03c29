// The error thrown for a malformed input file (YAML scenario, world or CSV): it carries where the
// problem is and what was expected, and derives from std::invalid_argument so that callers that
// treat configuration errors uniformly (the CLI maps them to exit code 2) need not know it.
#pragma once

#include <stdexcept>
#include <string>

namespace rlnav {

/// A position in an input file. Lines and columns count from 1; 0 means unknown.
struct SourceLocation {
  std::string file;  ///< file name as given by the caller (path or a label such as "<string>")
  int line = 0;      ///< 1-based line, 0 if unknown
  int column = 0;    ///< 1-based column, 0 if unknown or not meaningful (CSV rows)
};

/// "file:line:column: key: message", with the parts that are unknown left out, e.g.
/// "world.yaml:12:7: robots[1].mass: expected a finite value > 0, got -1" or
/// "actions.csv:7: a_torque: expected a finite number, got 'nan'".
class InputError : public std::invalid_argument {
 public:
  /// `key` is the key path ("robots[1].mass") or CSV column name; empty if the error concerns the
  /// file as a whole. `detail` says what was expected and what was found.
  InputError(SourceLocation location, std::string key, std::string detail);

  const SourceLocation& location() const { return location_; }
  const std::string& key() const { return key_; }
  /// The message without the location and key prefix.
  const std::string& detail() const { return detail_; }

 private:
  SourceLocation location_;
  std::string key_;
  std::string detail_;
};

/// Formats the "file:line:column: key: detail" message used by InputError.
std::string FormatInputError(const SourceLocation& location, const std::string& key,
                             const std::string& detail);

}  // namespace rlnav
