// The valid values of a config field (Range, IntRange) and the spelling of an enumerator (Choice):
// what a schema (rlnav/env/schema.h) states about each field, apart so that the config structs
// (rlnav/env/config.h) can state it next to their fields.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

namespace rlnav {

/// The valid values of a floating-point field. NaN is never valid; +-inf only if a bound allows it.
struct Range {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  bool low_open = true;   ///< low < value (else low <= value)
  bool high_open = true;  ///< value < high (else value <= high)
  bool finite = true;     ///< +-inf refused even where the bounds would allow it
  /// Appended in parentheses to the message, e.g. "the smaller workspace.half_extent".
  std::string why;
  /// The upper bound as docs/scenarios.md names it when it depends on other fields ("the smaller
  /// half extent"); empty: the number.
  std::string high_name;

  static Range Finite() { return Closed(-kInf, kInf); }
  /// finite > 0
  static Range Positive() { return Closed(0.0, kInf).OpenAtLow(); }
  /// finite >= 0
  static Range NonNegative() { return Closed(0.0, kInf); }
  /// low <= value <= high
  static Range Closed(double low, double high, std::string why = {}, std::string high_name = {}) {
    return {low, high, false, false, true, std::move(why), std::move(high_name)};
  }
  /// low < value <= high
  static Range LeftOpen(double low, double high) { return {low, high, true, false, true, {}, {}}; }
  /// low < value < high
  static Range Open(double low, double high, std::string why = {}, std::string high_name = {}) {
    return {low, high, true, true, true, std::move(why), std::move(high_name)};
  }

  Range OpenAtLow() const {
    Range r = *this;
    r.low_open = true;
    return r;
  }

  bool Contains(double v) const {
    if (std::isnan(v) || (finite && !std::isfinite(v))) return false;
    return (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
  }
  /// What the message says is expected: "a finite value > 0", "0 <= value <= 10 (why)".
  std::string Expected() const;
  /// The range as docs/scenarios.md writes it: "finite > 0", "0 < value ≤ 1".
  std::string Doc() const;
};

/// The valid values of an integer field: low <= value <= high.
struct IntRange {
  long low = std::numeric_limits<long>::min();
  long high = std::numeric_limits<long>::max();
  /// The lower bound as docs/scenarios.md names it when it is another field ("`batch_size`");
  /// empty: the number.
  std::string low_name;

  static IntRange AtLeast(long low) { return {low, std::numeric_limits<long>::max(), {}}; }
  static IntRange Between(long low, long high, std::string low_name = {}) {
    return {low, high, std::move(low_name)};
  }
  bool Contains(long v) const { return v >= low && v <= high; }
  /// ">= 1" or "<= 100000", whichever bound `v` breaks.
  std::string Expected(long v) const;
  /// "≥ 1", "1 … 100000".
  std::string Doc() const;
};

/// One enumerator of a VisitChoice field and its spelling in files.
template <class E>
struct Choice {
  E value;
  std::string_view name;
};

/// The spelling of `value` among `choices` (empty if it has none).
template <class E, std::size_t N>
constexpr std::string_view ChoiceName(const std::array<Choice<E>, N>& choices, E value) {
  for (const Choice<E>& c : choices) {
    if (c.value == value) return c.name;
  }
  return {};
}

}  // namespace rlnav
