// Running a command-line tool from a test: its exit status and what it wrote to stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace polyhedral_exploration {
namespace testing {

struct CliRun {
  int status = -1;     // exit status, or -1 if killed by a signal
  std::string output;  // stderr
};

// Runs `program arguments` through the shell (stdout discarded).
inline CliRun runCli(const std::string& program, const std::string& arguments) {
  const std::string command = program + " " + arguments + " 2>&1 >/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  CliRun run;
  if (pipe == nullptr) return run;
  std::array<char, 512> buffer;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) run.output += buffer.data();
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

inline int lineCount(const std::string& text) {
  int count = 0;
  for (char c : text) count += c == '\n';
  return count;
}

}  // namespace testing
}  // namespace polyhedral_exploration
