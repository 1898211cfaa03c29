#include "rlnav/env/schema.h"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "rlnav/io/text.h"

namespace rlnav {
namespace {

std::string WithWhy(std::string text, const std::string& why) {
  if (!why.empty()) text += " (" + why + ")";
  return text;
}

// "1000000" as "1,000,000" (docs), any other text as it is.
std::string Grouped(const std::string& digits) {
  const std::size_t start = !digits.empty() && digits.front() == '-' ? 1 : 0;
  if (digits.size() <= start ||
      digits.find_first_not_of("0123456789", start) != std::string::npos) {
    return digits;
  }
  std::string out = digits.substr(0, start);
  const std::size_t n = digits.size() - start;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && (n - i) % 3 == 0) out.push_back(',');
    out.push_back(digits[start + i]);
  }
  return out;
}

}  // namespace

namespace internal {

std::string FormatRangeNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

void CheckArchive::Fail(std::string_view key, const std::string& expected,
                        const std::string& got) const {
  std::string message = prefix_;
  message += key;
  message += ": expected ";
  message += expected;
  message += ", got ";
  message += got;
  throw std::invalid_argument(message);
}

std::string CheckArchive::QuoteChoice(const std::string& text) {
  return QuoteExcerpt(text);
}

void CheckArchive::VisitName(std::string_view key, std::string* name) const {
  const std::string path = prefix_ + std::string(key);
  if (name->empty()) throw std::invalid_argument(path + ": expected a non-empty name");
  if (FindInvalidUtf8(*name) != std::string::npos) {
    throw std::invalid_argument(path + ": expected UTF-8 text, got " + QuoteExcerpt(*name));
  }
}

void CheckArchive::Visit(std::string_view key, Pose2* pose, const Range& position) const {
  const std::string k(key);
  Visit(k + "[0]", &pose->x, position);
  Visit(k + "[1]", &pose->y, position);
  Visit(k + "[2]", &pose->theta, Range::Finite());
}

void CheckArchive::CheckCount(std::string_view key, std::size_t count,
                              const ListLimits& limits) const {
  const std::string path = prefix_ + std::string(key);
  if (count < static_cast<std::size_t>(limits.min)) {
    throw std::invalid_argument(
        path + ": expected at least " +
        (limits.min == 1 ? "one " + std::string(limits.item)
                         : std::to_string(limits.min) + " " + std::string(limits.items)) +
        ", got " + std::to_string(count));
  }
  if (count > static_cast<std::size_t>(limits.max)) {
    throw std::invalid_argument(path + ": expected at most " + std::to_string(limits.max) + " " +
                                std::string(limits.items) + ", got " + std::to_string(count));
  }
}

void CheckArchive::VisitBody(std::string_view key, RobotBody* body, std::string* name) const {
  if (name != nullptr) VisitName(std::string(key) + ".name", name);
  CheckArchive nested(prefix_ + std::string(key) + ".");
  body->Serialize(&nested);
}

}  // namespace internal

std::string Range::Expected() const {
  const std::string lo = internal::FormatRangeNumber(low);
  const std::string hi = internal::FormatRangeNumber(high);
  const bool has_low = std::isfinite(low);
  const bool has_high = std::isfinite(high);
  std::string text;
  if (has_low && has_high) {
    text = lo + (low_open ? " < value " : " <= value ") + (high_open ? "< " : "<= ") + hi;
  } else if (has_low) {
    text = std::string(finite ? "a finite value " : "a value ") + (low_open ? "> " : ">= ") + lo;
  } else if (has_high) {
    text = std::string(finite ? "a finite value " : "a value ") + (high_open ? "< " : "<= ") + hi;
  } else {
    text = finite ? "a finite value" : "a number";
  }
  return WithWhy(text, why);
}

std::string Range::Doc() const {
  const std::string lo = Grouped(internal::FormatRangeNumber(low));
  const std::string hi = high_name.empty() ? Grouped(internal::FormatRangeNumber(high)) : high_name;
  const bool has_low = std::isfinite(low);
  const bool has_high = std::isfinite(high) || !high_name.empty();
  if (has_low && has_high) {
    return lo + (low_open ? " < value " : " ≤ value ") + (high_open ? "< " : "≤ ") + hi;
  }
  if (has_low) return std::string(finite ? "finite " : "") + (low_open ? "> " : "≥ ") + lo;
  if (has_high) return std::string(finite ? "finite " : "") + (high_open ? "< " : "≤ ") + hi;
  return finite ? "finite" : "any";
}

std::string IntRange::Expected(long v) const {
  if (v < low) return ">= " + std::to_string(low);
  return "<= " + std::to_string(high);
}

std::string IntRange::Doc() const {
  const std::string lo = low_name.empty() ? Grouped(std::to_string(low)) : low_name;
  if (high == std::numeric_limits<long>::max()) return "≥ " + lo;
  return lo + " … " + Grouped(std::to_string(high));
}

}  // namespace rlnav
