// Wall-clock milliseconds between laps, for the per-stage times the pipeline reports.
#pragma once

#include <chrono>

namespace polyhedral_exploration {

class StageClock {
 public:
  // Milliseconds since construction or the previous lap.
  double lapMs() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace polyhedral_exploration
