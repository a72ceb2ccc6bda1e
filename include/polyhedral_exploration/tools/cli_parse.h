// Strict parsing of command-line values: a bad value is a usage error naming the option.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace polyhedral_exploration {

// Thrown for command-line mistakes; the tools print it with a hint to --help and exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline double parseDoubleOption(const std::string& option, const char* text) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || std::isnan(value)) {
    throw UsageError(option + " expects a number, got '" + text + "'");
  }
  return value;
}

inline int parseIntOption(const std::string& option, const char* text) {
  char* end = nullptr;
  errno = 0;
  const long value = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno == ERANGE || value < -2147483647L ||
      value > 2147483647L) {
    throw UsageError(option + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

}  // namespace polyhedral_exploration
