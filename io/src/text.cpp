#include "rlnav/io/text.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rlnav {
namespace {

// The length of the valid UTF-8 character at text[i] (1 to 4), or 0 if the bytes there are not one
// (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF).
std::size_t Utf8Length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned char low = 0x80;  // the range of the second byte
  unsigned char high = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) low = 0xA0;   // overlong
    if (b0 == 0xED) high = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) low = 0x90;   // overlong
    if (b0 == 0xF4) high = 0x8F;  // past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  if (byte(i + 1) < low || byte(i + 1) > high) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

void AppendEscaped(std::string* out, unsigned char b) {
  constexpr char kHex[] = "0123456789abcdef";
  switch (b) {
    case '\t':
      *out += "\\t";
      break;
    case '\n':
      *out += "\\n";
      break;
    case '\r':
      *out += "\\r";
      break;
    default:
      *out += "\\x";
      *out += kHex[b >> 4];
      *out += kHex[b & 0xF];
  }
}

// 'text' with its first `max_bytes` bytes at most, escaped as QuoteExcerpt says.
std::string Quoted(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t n = Utf8Length(text, i);
    const std::size_t taken = n == 0 ? 1 : n;
    if (i + taken > max_bytes) break;
    const auto b0 = static_cast<unsigned char>(text[i]);
    // C0 controls and DEL, C1 controls (U+0080 to U+009F, C2 80 to C2 9F), invalid bytes.
    const bool control = b0 < 0x20 || b0 == 0x7F ||
                         (n == 2 && b0 == 0xC2 && static_cast<unsigned char>(text[i + 1]) < 0xA0);
    if (n == 0 || control) {
      for (std::size_t k = 0; k < taken; ++k)
        AppendEscaped(&out, static_cast<unsigned char>(text[i + k]));
    } else {
      out += text.substr(i, n);
    }
    i += taken;
  }
  out += '\'';
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace

std::string Quote(std::string_view text) {
  return Quoted(text, std::string_view::npos);
}

std::string QuoteExcerpt(std::string_view text) {
  return Quoted(text, kMaxExcerptBytes);
}

std::size_t FindInvalidUtf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = Utf8Length(text, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

std::string_view Trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t'))
    text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t'))
    text.remove_suffix(1);
  return text;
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
