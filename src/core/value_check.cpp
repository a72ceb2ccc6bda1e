#include "polyhedral_exploration/core/value_check.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace polyhedral_exploration {
namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

std::string quoted(const std::string& text) {
  constexpr size_t kShown = 40;  // a line, not a dump of the input
  std::string shown = text.size() > kShown ? text.substr(0, kShown) + "..." : text;
  for (char& c : shown) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return "'" + shown + "'";
}

}  // namespace

bool Range::contains(double value) const {
  if (std::isnan(value)) return false;
  const bool above = min_open ? value > min : value >= min;
  const bool below = max_open ? value < max : value <= max;
  return above && below;
}

std::string Range::text(const std::string& unit) const {
  const bool has_min = min > -std::numeric_limits<double>::max();
  const bool has_max = max < std::numeric_limits<double>::max();
  const std::string suffix = unit.empty() ? "" : " " + unit;
  if (has_min && has_max) {
    return std::string(min_open ? "(" : "[") + number(min) + ", " + number(max) +
           (max_open ? ")" : "]") + suffix;
  }
  if (has_min) return std::string(min_open ? "> " : ">= ") + number(min) + suffix;
  if (has_max) return std::string(max_open ? "< " : "<= ") + number(max) + suffix;
  return "any finite number" + suffix;
}

void requireInRange(const std::string& name, double value, const Range& range,
                    const std::string& unit) {
  if (range.contains(value) && std::isfinite(value)) return;
  throw std::invalid_argument(name + " is " + number(value) + (unit.empty() ? "" : " " + unit) +
                              "; allowed: " + range.text(unit));
}

double parseFiniteNumber(const std::string& what, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    throw std::invalid_argument(what + " is " + quoted(text) + ", not a finite number");
  }
  return value;
}

int64_t parseInteger(const std::string& what, const std::string& text, int64_t min, int64_t max) {
  size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
  bool digits = i < text.size();
  for (size_t j = i; j < text.size(); ++j) digits = digits && text[j] >= '0' && text[j] <= '9';
  errno = 0;
  const long long value = digits ? std::strtoll(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE || value < min || value > max) {
    throw std::invalid_argument(what + " is " + quoted(text) + "; allowed: an integer in [" +
                                std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return value;
}

uint64_t checkedProduct(const std::string& what, uint64_t a, uint64_t b, uint64_t max) {
  if (a != 0 && b > max / a) {
    throw std::invalid_argument(what + " (" + std::to_string(a) + " x " + std::to_string(b) +
                                ") exceeds " + std::to_string(max));
  }
  return a * b;
}

}  // namespace polyhedral_exploration
