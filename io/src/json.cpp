#include "rlnav/io/json.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "rlnav/io/text.h"

namespace rlnav {

// --- JsonObjectWriter ---

void JsonObjectWriter::Key(std::string_view key) {
  members_ += members_.empty() ? "  \"" : ",\n  \"";
  members_ += key;
  members_ += "\": ";
}

JsonObjectWriter& JsonObjectWriter::Number(std::string_view key, double value,
                                           int significant_digits) {
  Key(key);
  if (!std::isfinite(value)) {
    members_ += "null";
    return *this;
  }
  char buffer[40];
  const int n = std::snprintf(buffer, sizeof buffer, "%.*g", significant_digits, value);
  members_.append(buffer, static_cast<std::size_t>(n));
  return *this;
}

JsonObjectWriter& JsonObjectWriter::String(std::string_view key, std::string_view value) {
  Key(key);
  members_ += '"';
  for (const char c : value) {
    if (c == '"' || c == '\\') {
      members_ += '\\';
      members_ += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
      members_ += escape;
    } else {
      members_ += c;
    }
  }
  members_ += '"';
  return *this;
}

std::string JsonObjectWriter::Text() const {
  std::string out = "{\n";
  out += members_;
  out += members_.empty() ? "}\n" : "\n}\n";
  return out;
}

// --- JsonObjectReader ---

JsonObjectReader::JsonObjectReader(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  Expect('{', "'{'");
}

void JsonObjectReader::SkipSpace() {
  while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r'))
    Advance();
}

void JsonObjectReader::Advance() {
  if (text_[pos_] == '\n') {
    ++line_;
    column_ = 1;
  } else {
    ++column_;
  }
  ++pos_;
}

void JsonObjectReader::Expect(char c, std::string_view what) {
  SkipSpace();
  if (Peek() != c) Fail({}, "expected " + std::string(what) + ", got " + Found());
  Advance();
}

std::string JsonObjectReader::Found() const {
  if (AtEnd()) return "the end of the file";
  std::size_t end = pos_;
  while (end < text_.size() && end - pos_ < 12 && text_[end] != '\n' && text_[end] != ',')
    ++end;
  return QuoteExcerpt(text_.substr(pos_, end - pos_));
}

void JsonObjectReader::Fail(const std::string& key, const std::string& detail) const {
  throw InputError(Here(), key, detail);
}

bool JsonObjectReader::NextKey() {
  SkipSpace();
  if (Peek() == '}') {
    close_location_ = Here();
    Advance();
    SkipSpace();
    if (!AtEnd()) Fail({}, "expected the end of the file after '}'");
    return false;
  }
  if (!first_) {
    Expect(',', "',' or '}'");
    SkipSpace();
  }
  first_ = false;
  key_location_ = Here();
  if (Peek() != '"') Fail({}, "expected a quoted key, got " + Found());
  Advance();
  key_.clear();
  while (!AtEnd() && Peek() != '"') {
    if (Peek() == '\\' || Peek() == '\n') Fail({}, "escapes and line breaks are not supported");
    key_ += Peek();
    Advance();
  }
  if (AtEnd()) Fail({}, "unterminated string");
  Advance();
  Expect(':', "':'");
  return true;
}

double JsonObjectReader::NumberOrNull() {
  SkipSpace();
  value_location_ = Here();
  if (text_.substr(pos_, 4) == "null") {
    for (int i = 0; i < 4; ++i)
      Advance();
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::size_t end = pos_;
  while (end < text_.size() &&
         std::string_view("+-.0123456789eE").find(text_[end]) != std::string_view::npos) {
    ++end;
  }
  double v = 0.0;
  const char* first = text_.data() + pos_;
  const char* last = text_.data() + end;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (end == pos_ || ec != std::errc() || ptr != last || !std::isfinite(v)) {
    Fail(key_, "expected a number or null, got " + Found());
  }
  while (pos_ < end)
    Advance();
  return v;
}

}  // namespace rlnav
