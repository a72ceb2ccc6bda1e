// Checks of the numbers that come from outside (files, messages, parameters, switches): ranges and
// finiteness, and strict parsing of numbers in text. Every failure throws std::invalid_argument
// with one line that names the value, what it was and what is allowed.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace polyhedral_exploration {

// An interval of allowed values, open or closed at either end. NaN is never inside.
struct Range {
  double min = -std::numeric_limits<double>::max();
  double max = std::numeric_limits<double>::max();
  bool min_open = false;
  bool max_open = false;

  bool contains(double value) const;
  // "[0, 100] m", "(0, 1]", ">= 0 s" (a side without a bound is left out).
  std::string text(const std::string& unit = "") const;
};

inline Range closedRange(double min, double max) { return Range{min, max, false, false}; }
// (min, max]: above min, at most max.
inline Range aboveRange(double min, double max) { return Range{min, max, true, false}; }

// Throws std::invalid_argument("NAME is VALUE UNIT; allowed: RANGE") unless `range` holds it.
void requireInRange(const std::string& name, double value, const Range& range,
                    const std::string& unit = "");

// `text` as one finite number, all of it (no trailing characters; "nan", "inf", "1e999" refused).
// Throws std::invalid_argument naming `what`.
double parseFiniteNumber(const std::string& what, const std::string& text);
// `text` as one whole decimal integer in [min, max] (digits only, an optional sign).
int64_t parseInteger(const std::string& what, const std::string& text, int64_t min, int64_t max);

// a * b, or throws std::invalid_argument naming `what` when the product exceeds `max`.
uint64_t checkedProduct(const std::string& what, uint64_t a, uint64_t b,
                        uint64_t max = std::numeric_limits<uint64_t>::max());

}  // namespace polyhedral_exploration
