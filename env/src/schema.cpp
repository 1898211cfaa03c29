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

void CheckArchive::Visit(std::string_view key, WorldConfig* world) const {
  const std::string path = prefix_ + std::string(key);
  try {
    Validate(*world);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + "." + e.what());
  }
}

void CheckArchive::VisitBody(std::string_view key, RobotBody* body, std::string* name) const {
  const std::string path = prefix_ + std::string(key);
  if (name != nullptr && name->empty()) {
    throw std::invalid_argument(path + ".name: expected a non-empty name");
  }
  WorldConfig w;
  w.robots.emplace_back();
  static_cast<RobotBody&>(w.robots[0]) = *body;
  try {
    Validate(w);
  } catch (const std::invalid_argument& e) {
    // "robots[0].mass: ..." is the body's "mass: ...".
    constexpr std::string_view kRobot = "robots[0]";
    std::string_view message = e.what();
    if (message.substr(0, kRobot.size()) == kRobot) message.remove_prefix(kRobot.size());
    throw std::invalid_argument(path + std::string(message));
  }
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
