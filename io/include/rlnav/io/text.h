// The pieces every module's error messages are made of: a value as it was found ('text'), the
// "<field>: expected <what>, got <value>" of a rejected value, and the name tables of enums that
// appear in files and messages.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace rlnav {

/// `text` in single quotes, as messages show a name or a path: 'text'. Only what a terminal would
/// not print as text is escaped, as QuoteExcerpt does; quotes and backslashes are kept as they are.
std::string Quote(std::string_view text);

/// The most bytes of a text found in a file that QuoteExcerpt shows.
inline constexpr std::size_t kMaxExcerptBytes = 40;

/// Text found in a file (a field, a scalar, a line) as a message shows it: in single quotes, at
/// most its first kMaxExcerptBytes bytes (cut between characters), then "... (N bytes)" if it is
/// longer. Control characters (C0, DEL, C1) and the bytes of invalid UTF-8 are escaped as \t,
/// \n, \r or \xNN; valid UTF-8 characters are shown as they are: 'a\x00b', 'café',
/// '\xff\xfe\x00...'... (4096 bytes). Use it wherever a message echoes what a file holds, so
/// that a binary file puts neither kilobytes nor terminal escapes on the screen.
std::string QuoteExcerpt(std::string_view text);

/// The offset of the first byte of `text` that does not belong to a valid UTF-8 character
/// (overlong forms, UTF-16 surrogates and code points past U+10FFFF are invalid), or npos.
std::size_t FindInvalidUtf8(std::string_view text);

/// `text` without the spaces and tabs at its ends (what a CSV field or a list item is read as).
std::string_view Trim(std::string_view text);

/// The shortest text that reads back as the same double (std::to_chars): "0.1", "1e+06",
/// "0.30000000000000004"; infinities and NaN as inf, -inf and nan.
std::string FormatShortestDouble(double value);

/// "<field>: expected <expected>, got <actual>".
std::string ExpectedGot(std::string_view field, std::string_view expected, std::string_view actual);

/// Throws std::invalid_argument(ExpectedGot(field, expected, FormatShortestDouble(actual))): a
/// number shown so that it reads back as the same double.
[[noreturn]] void FailExpected(std::string_view field, std::string_view expected, double actual);
/// FailExpected("<owner>.<field>", expected, actual): a field of a config struct
/// ("CollisionDatasetConfig.num_samples: expected >= 1, got 0").
[[noreturn]] void FailExpected(std::string_view owner, std::string_view field,
                               std::string_view expected, double actual);

/// The names of an enum's values, in the order they are listed in messages:
///
///   constexpr EnumNames<Color, 2> kColorNames{{{{Color::kRed, "red"}, {Color::kBlue, "blue"}}}};
///   kColorNames.Name(Color::kRed) == "red";  kColorNames.Find("blue") == Color::kBlue;
///   kColorNames.Join(", ", " or ") == "red or blue"
template <class E, std::size_t N>
struct EnumNames {
  std::array<std::pair<E, std::string_view>, N> entries;

  /// The name of `value`; empty for a value not in the table.
  constexpr std::string_view Name(E value) const {
    for (const auto& [e, name] : entries) {
      if (e == value) return name;
    }
    return {};
  }
  /// The value named `name`, or nullopt.
  constexpr std::optional<E> Find(std::string_view name) const {
    for (const auto& [e, n] : entries) {
      if (n == name) return e;
    }
    return std::nullopt;
  }
  /// The value named `name`; throws std::invalid_argument "unknown <what> 'name' (expected a, b
  /// or c)" for another name.
  E Parse(std::string_view name, std::string_view what) const {
    if (const std::optional<E> value = Find(name)) return *value;
    std::string message = "unknown ";
    message += what;
    message += ' ';
    message += Quote(name);
    message += " (expected ";
    message += Join(", ", " or ");
    message += ')';
    throw std::invalid_argument(message);
  }
  /// Every name, `separator` between them and `last` before the last one ("a, b or c").
  std::string Join(std::string_view separator, std::string_view last) const {
    std::string out;
    for (std::size_t k = 0; k < N; ++k) {
      if (k > 0) out += k + 1 == N ? last : separator;
      out += entries[k].second;
    }
    return out;
  }
  std::string Join(std::string_view separator) const { return Join(separator, separator); }
};

}  // namespace rlnav
