// A wall-clock budget for work that must not hang its thread (a frame's integration into the
// map). The work opens a ScopedDeadline; its long loops, and the corefinement's progress
// callbacks, call checkDeadline(), which throws DeadlineExceeded once the innermost deadline of
// this thread has passed. Without a ScopedDeadline, checkDeadline() never throws.
#pragma once

#include <chrono>
#include <stdexcept>
#include <string>

namespace polyhedral_exploration {

struct DeadlineExceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ScopedDeadline {
 public:
  // `seconds` from now (0: no limit); `what` names the budget in the exception's message, e.g.
  // "integration_timeout".
  ScopedDeadline(double seconds, std::string what);
  ~ScopedDeadline();
  ScopedDeadline(const ScopedDeadline&) = delete;
  ScopedDeadline& operator=(const ScopedDeadline&) = delete;

 private:
  friend void checkDeadline();
  std::chrono::steady_clock::time_point end_;
  double seconds_;
  std::string what_;
  ScopedDeadline* outer_;
};

// Throws DeadlineExceeded if the innermost ScopedDeadline of this thread has passed.
void checkDeadline();

}  // namespace polyhedral_exploration
