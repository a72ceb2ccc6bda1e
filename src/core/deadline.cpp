#include "polyhedral_exploration/core/deadline.h"

#include <cstdio>

namespace polyhedral_exploration {
namespace {

thread_local ScopedDeadline* innermost = nullptr;

}  // namespace

ScopedDeadline::ScopedDeadline(double seconds, std::string what)
    : end_(std::chrono::steady_clock::now() +
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(
               std::chrono::duration<double>(seconds > 0.0 ? seconds : 0.0))),
      seconds_(seconds),
      what_(std::move(what)),
      outer_(innermost) {
  innermost = this;
}

ScopedDeadline::~ScopedDeadline() { innermost = outer_; }

void checkDeadline() {
  for (const ScopedDeadline* deadline = innermost; deadline != nullptr;
       deadline = deadline->outer_) {
    if (deadline->seconds_ > 0.0 && std::chrono::steady_clock::now() > deadline->end_) {
      char text[160];
      std::snprintf(text, sizeof(text), "abandoned after %g s (%s)", deadline->seconds_,
                    deadline->what_.c_str());
      throw DeadlineExceeded(text);
    }
  }
}

}  // namespace polyhedral_exploration
