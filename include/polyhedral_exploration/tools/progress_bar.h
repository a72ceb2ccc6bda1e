// A progress bar on stderr for long runs: redrawn in place on a terminal, a line per 10% otherwise
// (logs stay short).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <string>

namespace polyhedral_exploration {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total)
      : label_(std::move(label)),
        total_(total > 0 ? total : 1),
        terminal_(::isatty(STDERR_FILENO) != 0) {}

  void update(int done, const std::string& detail) {
    const int percent = 100 * done / total_;
    if (!terminal_ && percent / 10 == last_decile_ && done != total_) return;
    last_decile_ = percent / 10;
    const int width = 30, filled = width * done / total_;
    std::fprintf(stderr, "%s%s [%s%s] %d/%d %s%s", terminal_ ? "\r" : "", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total_, detail.c_str(), terminal_ ? "\033[K" : "\n");
    if (terminal_ && done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  std::string label_;
  int total_;
  bool terminal_;
  int last_decile_ = -1;
};

}  // namespace polyhedral_exploration
