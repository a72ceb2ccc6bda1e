// Strict parsing of command-line values: a bad value is a usage error naming the option.
#pragma once

#include <getopt.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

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

// A switch that takes 0 or 1.
inline bool parseFlagOption(const std::string& option, const char* text) {
  const int flag = parseIntOption(option, text);
  if (flag != 0 && flag != 1) throw UsageError(option + " takes 0 or 1");
  return flag == 1;
}

// A switch whose value is `count` numbers separated by spaces ("xmin ymin zmin xmax ymax zmax").
inline std::vector<double> parseNumbersOption(const std::string& option, const char* text,
                                              size_t count) {
  std::istringstream in(text);
  std::vector<double> values;
  for (std::string word; in >> word;) values.push_back(parseDoubleOption(option, word.c_str()));
  if (values.size() != count) {
    throw UsageError(option + " takes " + std::to_string(count) + " numbers");
  }
  return values;
}

// A box switch ("xmin ymin zmin xmax ymax zmax"), every minimum below its maximum.
inline Eigen::AlignedBox3d parseBoxOption(const std::string& option, const char* text) {
  const std::vector<double> v = parseNumbersOption(option, text, 6);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(v[0], v[1], v[2]),
                                Eigen::Vector3d(v[3], v[4], v[5]));
  if (!(box.min().array() < box.max().array()).all()) {
    throw UsageError(option + ": every minimum must lie below its maximum");
  }
  return box;
}

// A point switch ("x y z").
inline Eigen::Vector3d parsePointOption(const std::string& option, const char* text) {
  const std::vector<double> v = parseNumbersOption(option, text, 3);
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// The tools' getopt_long loop. `options` is the tool's long-option table (not terminated; --help is
// added here), `short_options` its short options (without the leading ':' and 'h', added here).
// apply(code, value) handles one option and returns false for a code it does not know. -h and
// --help call print_help() and exit 0; a missing value or an unknown option throws UsageError
// naming it. Returns the index in argv of the first operand.
// The number-valued rows of a switch table (rows with a non-null `double Config::*field`; the
// others are flags or integers) as (switch name, field of `config`) pairs.
template <class Row, size_t N, class Config>
std::vector<std::pair<std::string, double*>> numberFieldsOf(const Row (&table)[N], Config* config) {
  std::vector<std::pair<std::string, double*>> fields;
  for (const Row& row : table) {
    if (row.field != nullptr) fields.emplace_back(row.name, &(config->*row.field));
  }
  return fields;
}

template <class Apply>
int parseCommandLine(int argc, char** argv, std::vector<option> options,
                     const std::string& short_options, void (*print_help)(), Apply&& apply) {
  options.push_back({"help", no_argument, nullptr, 'h'});
  options.push_back({nullptr, 0, nullptr, 0});
  const std::string shorts = ":h" + short_options;
  opterr = 0;
  optind = 1;
  int code;
  while ((code = getopt_long(argc, argv, shorts.c_str(), options.data(), nullptr)) != -1) {
    if (code == 'h') {
      print_help();
      std::exit(0);
    }
    if (code == ':') throw UsageError(std::string("option ") + argv[optind - 1] + " needs a value");
    if (code == '?' || !apply(code, optarg)) {
      throw UsageError(std::string("unknown option ") + argv[optind - 1]);
    }
  }
  return optind;
}

// Runs `check` (a config's validate(), ...) and turns the std::invalid_argument it throws into a
// UsageError: a switch given out of range is a usage mistake.
template <class Check>
void checkAsUsage(Check&& check) {
  try {
    check();
  } catch (const std::invalid_argument& error) {
    throw UsageError(error.what());
  }
}

// Runs a tool's body and turns what it throws into the tools' exit codes, with one line on stderr:
// 2 for a usage error (with a hint to --help), 1 for anything else.
template <class Body>
int runCommandLineTool(const char* program, Body&& body) {
  try {
    return body();
  } catch (const UsageError& error) {
    std::fprintf(stderr, "%s: %s (see --help)\n", program, error.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", program);
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: error: %s\n", program, error.what());
    return 1;
  }
}

}  // namespace polyhedral_exploration
