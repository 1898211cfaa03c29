// The JSON files rlnav writes and reads back: one flat object of numbers, nulls and strings, one
// member a line (metrics.json, the training summary.json):
//
//   {
//     "episodes": 100,
//     "reward_mean": 511.72,
//     "last_eval_score": null
//   }
#pragma once

#include <concepts>
#include <string>
#include <string_view>

#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"

namespace rlnav {

/// The most a JSON file rlnav reads back (metrics.json: `rlnav plot metrics`) may have: 1 MiB, a
/// thousand times the ~1 kB rlnav writes.
inline constexpr FileSizeLimit kJsonFileSizeLimit{std::uintmax_t{1} << 20, "a JSON file"};

/// Builds such an object member by member; Text() closes it.
class JsonObjectWriter {
 public:
  /// `value` with `significant_digits` digits (printf's %.*g; 17 reads back as the same double),
  /// null if it is not finite.
  JsonObjectWriter& Number(std::string_view key, double value, int significant_digits = 17);
  template <std::integral T>
  JsonObjectWriter& Integer(std::string_view key, T value) {
    Key(key);
    members_ += std::to_string(value);
    return *this;
  }
  /// A string value, with '"', '\' and control characters escaped.
  JsonObjectWriter& String(std::string_view key, std::string_view value);
  /// The object: "{\n", one "  \"key\": value" line per member (',' between), "}\n".
  std::string Text() const;

 private:
  void Key(std::string_view key);

  std::string members_;
};

/// Reads a flat object member by member, strictly: keys are plain strings (no escapes), values
/// numbers or null, and nothing may follow the closing brace. Every error is an InputError with
/// the file, line and column ("metrics.json:3:18: reward_std: expected a number or null, got
/// 'x'").
///
///   JsonObjectReader json(text, "metrics.json");
///   while (json.NextKey()) use(json.key(), json.NumberOrNull());
class JsonObjectReader {
 public:
  /// `file` names the text in messages. Throws InputError unless the text starts with '{'.
  JsonObjectReader(std::string_view text, std::string file);

  /// Reads the next member's key and the ':' after it and returns true, or reads the closing '}'
  /// and the end of the text and returns false.
  bool NextKey();
  const std::string& key() const { return key_; }
  /// Where the current key starts.
  const SourceLocation& key_location() const { return key_location_; }
  /// The current member's value: a finite number, or NaN for null. `value_location()` is where it
  /// started.
  double NumberOrNull();
  const SourceLocation& value_location() const { return value_location_; }
  /// Where the closing '}' is, once NextKey returned false.
  const SourceLocation& close_location() const { return close_location_; }

 private:
  SourceLocation Here() const { return {file_, line_, column_}; }
  void SkipSpace();
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  void Advance();
  void Expect(char c, std::string_view what);
  std::string Found() const;
  [[noreturn]] void Fail(const std::string& key, const std::string& detail) const;

  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int column_ = 1;
  bool first_ = true;
  std::string key_;
  SourceLocation key_location_;
  SourceLocation value_location_;
  SourceLocation close_location_;
};

}  // namespace rlnav
